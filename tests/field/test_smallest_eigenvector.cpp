// SPDX-License-Identifier: MIT
// LOBPCG for the smoothest field's eigenproblem A z = lambda M z against a dense solver.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <random>

#include "field/smallest_eigenvector.h"

using namespace rmiq;
using Complex = std::complex<double>;

namespace {

// A connection Laplacian of a ring of n nodes with random weights and a transport of total
// holonomy 0.97 pi (a discrete vector bundle), plus a small shift: Hermitian positive definite,
// its two lowest modes nearly degenerate (as on a closed surface: a small eigengap), and random
// masses.
struct Problem {
  Eigen::SparseMatrix<Complex> A;
  Eigen::VectorXd mass;
};

Problem ringProblem(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::Triplet<Complex>> t;
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    const double w = 0.5 + unit(rng);
    const Complex r = std::polar(1.0, 0.97 * 3.141592653589793 / n);
    t.emplace_back(i, i, w + 1e-6);
    t.emplace_back(j, j, w);
    t.emplace_back(j, i, -w * r);
    t.emplace_back(i, j, -w * std::conj(r));
  }
  Problem p;
  p.A.resize(n, n);
  p.A.setFromTriplets(t.begin(), t.end());
  p.mass.resize(n);
  for (int i = 0; i < n; ++i) p.mass[i] = 0.5 + unit(rng);
  return p;
}

}  // namespace

TEST(SmallestEigenvector, MatchesDenseSolverWithFewerSolvesThanInverseIteration) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Problem p = ringProblem(300, seed);
    const Eigen::SimplicialLLT<Eigen::SparseMatrix<Complex>> llt(p.A);
    ASSERT_EQ(llt.info(), Eigen::Success);
    auto solve = [&](const Eigen::VectorXcd& r) { return Eigen::VectorXcd(llt.solve(r)); };
    Eigen::VectorXcd start(300);
    std::mt19937 rng(seed + 10);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int i = 0; i < 300; ++i) start[i] = std::polar(1.0, 6.283185307179586 * unit(rng));

    // Dense reference: M^-1/2 A M^-1/2.
    const Eigen::VectorXd s = p.mass.cwiseSqrt().cwiseInverse();
    const Eigen::MatrixXcd D =
        s.asDiagonal() * Eigen::MatrixXcd(p.A) * s.asDiagonal().toDenseMatrix().cast<Complex>();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> dense(D);
    const double lambda1 = dense.eigenvalues()[0], lambda2 = dense.eigenvalues()[1];
    ASSERT_LT(lambda1 / lambda2, 0.99);
    ASSERT_GT(lambda1 / lambda2, 0.7) << "the case should have a small eigengap";

    field::EigenvectorOptions o;
    o.maxIterations = 200;
    o.tolerance = 1e-10;
    const field::Eigenvector ev = field::smallestEigenvector(p.A, p.mass, solve, start, o);
    EXPECT_NEAR(ev.lambda, lambda1, 1e-8 * lambda1) << "seed " << seed;
    // The eigenvector: residual A z - lambda M z small against |A z|, M-normalized.
    const Eigen::VectorXcd res = p.A * ev.z - ev.lambda * p.mass.cast<Complex>().cwiseProduct(ev.z);
    EXPECT_LT(res.norm(), 1e-4 * (p.A * ev.z).norm()) << "seed " << seed;
    double n2 = 0;
    Complex proj = 0;
    for (int i = 0; i < 300; ++i)
      n2 += p.mass[i] * std::norm(ev.z[i]), proj += std::conj(ev.z[i]) * p.mass[i] * start[i];
    EXPECT_NEAR(n2, 1.0, 1e-9);
    // The phase inverse iteration converges to: z^H M start real and positive.
    EXPECT_GT(proj.real(), 0);
    EXPECT_LT(std::abs(proj.imag()), 1e-9 * std::abs(proj));

    // Inverse iteration to the same eigenvalue takes more solves.
    Eigen::VectorXcd y = start;
    int inverse = 0;
    for (; inverse < 5000; ++inverse) {
      y = solve(p.mass.cast<Complex>().cwiseProduct(y));
      double m2 = 0;
      for (int i = 0; i < 300; ++i) m2 += p.mass[i] * std::norm(y[i]);
      y /= std::sqrt(m2);
      if (y.dot(p.A * y).real() <= ev.lambda * (1 + 1e-9)) break;
    }
    EXPECT_LT(ev.iterations, inverse) << "seed " << seed;
    std::printf("[eigen] seed %u: lambda1/lambda2 %.4f, LOBPCG %d solves, inverse iteration %d\n",
                seed, lambda1 / lambda2, ev.iterations, inverse + 1);
  }
}
