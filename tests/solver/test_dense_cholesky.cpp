// SPDX-License-Identifier: MIT
// The dense Cholesky of the interior point (LAPACK's dpotrf when built with it, else Eigen):
// the same factor as Eigen's LLT to round-off, solves to round-off, and a clear refusal of
// matrices that are not positive definite.
#include <gtest/gtest.h>

#include <random>

#include "solver/dense_cholesky.h"

namespace rmiq::solver {
namespace {

// B B' + shift I for a random B: symmetric positive definite, condition set by the shift.
Eigen::MatrixXd randomSpd(Eigen::Index n, double shift, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd b(n, n);
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) b(i, j) = normal(rng);
  Eigen::MatrixXd a = b * b.transpose();
  a.diagonal().array() += shift;
  return a;
}

TEST(DenseCholesky, SolvesLikeEigensLltAtEverySize) {
  // 700 is past the blocking sizes of both implementations.
  for (Eigen::Index n : {1, 2, 7, 64, 300, 700}) {
    const Eigen::MatrixXd a = randomSpd(n, 1e-2 * static_cast<double>(n), 7u + n);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    Eigen::VectorXd b(n);
    for (Eigen::Index i = 0; i < n; ++i) b[i] = u(rng);
    DenseCholesky chol;
    ASSERT_TRUE(chol.compute(a)) << n;
    EXPECT_TRUE(chol.ok());
    const Eigen::VectorXd x = chol.solve(b);
    const Eigen::VectorXd reference = Eigen::LLT<Eigen::MatrixXd>(a).solve(b);
    const double scale = reference.lpNorm<Eigen::Infinity>();
    EXPECT_LE((x - reference).lpNorm<Eigen::Infinity>(), 1e-9 * scale) << n;
    EXPECT_LE((a * x - b).lpNorm<Eigen::Infinity>(), 1e-9 * a.lpNorm<Eigen::Infinity>() * scale)
        << n;
  }
}

TEST(DenseCholesky, ReadsOnlyTheLowerTriangle) {
  Eigen::MatrixXd a = randomSpd(50, 1.0, 11);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(50, -1, 1);
  DenseCholesky full;
  ASSERT_TRUE(full.compute(a));
  a.triangularView<Eigen::StrictlyUpper>().setConstant(1e30);  // garbage above the diagonal
  DenseCholesky lower;
  ASSERT_TRUE(lower.compute(a));
  EXPECT_LE((full.solve(b) - lower.solve(b)).lpNorm<Eigen::Infinity>(), 1e-12);
}

TEST(DenseCholesky, RefusesMatricesThatAreNotPositiveDefinite) {
  Eigen::MatrixXd indefinite = randomSpd(40, 1.0, 5);
  indefinite(17, 17) = -1e3;  // a negative diagonal entry: no L L' exists
  DenseCholesky chol;
  EXPECT_FALSE(chol.compute(indefinite));
  EXPECT_FALSE(chol.ok());
  // Rank deficient: a vector v v' of rank one in 3 dimensions.
  // (a dynamic-size v: GCC 12 warns, wrongly, about Eigen's AVX loads from a Vector3d here)
  const Eigen::VectorXd v = (Eigen::VectorXd(3) << 1, 2, 3).finished();
  EXPECT_FALSE(chol.compute(v * v.transpose()));
  // Empty is trivially fine.
  EXPECT_TRUE(chol.compute(Eigen::MatrixXd(0, 0)));
  EXPECT_EQ(chol.solve(Eigen::VectorXd(0)).size(), 0);
}

}  // namespace
}  // namespace rmiq::solver
