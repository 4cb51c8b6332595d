// SPDX-License-Identifier: MIT
// The two-way split Cholesky: the same solutions as one factorization, real and complex, and
// its sparse forward solve gives B^H A^-1 B.
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <complex>
#include <random>

#include "solver/split_cholesky.h"

namespace rmiq::solver {
namespace {

using Complex = std::complex<double>;

// A connection Laplacian of a side x side grid (unit phases on the edges; all 1 in the real
// case) plus a small mass term: positive definite, with the pattern of a mesh. Lower triangle.
template <class Scalar>
Eigen::SparseMatrix<Scalar> gridMatrix(Index side, double mass, std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(0, 6.283185307179586);
  std::vector<Eigen::Triplet<Scalar>> t;
  auto id = [&](Index i, Index j) { return i * side + j; };
  for (Index i = 0; i < side; ++i)
    for (Index j = 0; j < side; ++j) {
      t.emplace_back(id(i, j), id(i, j), mass);
      for (auto [di, dj] : {std::pair<Index, Index>{1, 0}, {0, 1}}) {
        if (i + di >= side || j + dj >= side) continue;
        const Index a = id(i, j), b = id(i + di, j + dj);
        Scalar w(1);
        if constexpr (!std::is_same_v<Scalar, double>) w = std::polar(1.0, angle(rng));
        t.emplace_back(a, a, 1), t.emplace_back(b, b, 1);
        t.emplace_back(b, a, -w);  // b > a: lower triangle
      }
    }
  Eigen::SparseMatrix<Scalar> A(side * side, side * side);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

SplitCholeskyOptions splitSmall() {
  SplitCholeskyOptions o;
  o.minSize = 100;                // split the test's small grids
  o.maxSeparatorFraction = 0.05;  // a 60 x 60 grid's separator is about 60 of 3600
  return o;
}

template <class Scalar>
void expectSameSolutionAsOneFactorization() {
  std::mt19937 rng(5);
  const Index side = 60, n = side * side;
  const auto A = gridMatrix<Scalar>(side, 1e-3, rng);
  SplitCholesky<Scalar> split(splitSmall());
  ASSERT_TRUE(split.analyzePattern(A));
  ASSERT_TRUE(split.factorize(A));
  ASSERT_GT(split.separatorSize(), 0);  // the split path, not the fallback
  EXPECT_LT(split.separatorSize(), n / 20);
  EXPECT_LT(split.largestPartFraction(), 0.75);
  Eigen::SimplicialLLT<Eigen::SparseMatrix<Scalar>, Eigen::Lower> reference(A);
  ASSERT_EQ(reference.info(), Eigen::Success);
  using Vec = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  for (int trial = 0; trial < 3; ++trial) {
    const Vec b = Vec::Random(n);
    const Vec x = split.solve(b), expected = reference.solve(b);
    EXPECT_LE((x - expected).norm(), 1e-9 * expected.norm());
    const Eigen::SparseMatrix<Scalar> full = A.template selfadjointView<Eigen::Lower>();
    EXPECT_LE((full * x - b).norm(), 1e-10 * b.norm());
  }
  // A second factorization of new values with the same pattern.
  const auto A2 = gridMatrix<Scalar>(side, 0.5, rng);
  ASSERT_TRUE(split.factorize(A2));
  const Vec b = Vec::Random(n);
  const Eigen::SparseMatrix<Scalar> full2 = A2.template selfadjointView<Eigen::Lower>();
  EXPECT_LE((full2 * split.solve(b) - b).norm(), 1e-10 * b.norm());
}

TEST(SplitCholesky, RealSolvesAsOneFactorization) {
  expectSameSolutionAsOneFactorization<double>();
}

TEST(SplitCholesky, ComplexHermitianSolvesAsOneFactorization) {
  expectSameSolutionAsOneFactorization<Complex>();
}

TEST(SplitCholesky, ForwardSolveGivesTheInverseQuadraticForm) {
  std::mt19937 rng(9);
  const Index side = 50, n = side * side;
  const auto A = gridMatrix<double>(side, 0.01, rng);
  SplitCholesky<double> split(splitSmall());
  ASSERT_TRUE(split.analyzePattern(A));
  ASSERT_TRUE(split.factorize(A));
  ASSERT_GT(split.separatorSize(), 0);
  // Local columns (three neighbouring entries), one column on separator-crossing rows of the
  // whole grid, one empty column.
  std::uniform_int_distribution<Index> cell(0, side - 2);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Triplet<double>> t;
  const Index local = 30;
  for (Index c = 0; c < local; ++c) {
    const Index i = cell(rng), j = cell(rng);
    for (Index v : {i * side + j, i * side + j + 1, (i + 1) * side + j})
      t.emplace_back(v, c, u(rng));
  }
  for (Index v = 0; v < n; v += 7) t.emplace_back(v, local, u(rng));
  Eigen::SparseMatrix<double> B(n, local + 2);
  B.setFromTriplets(t.begin(), t.end());
  const Eigen::SparseMatrix<double> W = split.forwardSolve(B);
  ASSERT_EQ(W.rows(), n);
  ASSERT_EQ(W.cols(), B.cols());
  const Eigen::MatrixXd K = Eigen::MatrixXd(Eigen::SparseMatrix<double>(W.transpose()) * W);
  Eigen::MatrixXd AinvB(n, B.cols());
  for (Index j = 0; j < B.cols(); ++j) AinvB.col(j) = split.solve(Eigen::VectorXd(B.col(j)));
  const Eigen::MatrixXd expected = Eigen::MatrixXd(B.transpose()) * AinvB;
  EXPECT_LE((K - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff());
  const Eigen::MatrixXd dense = Eigen::MatrixXd(split.forwardSolveDense(B));
  EXPECT_LE((Eigen::MatrixXd(W) - dense).cwiseAbs().maxCoeff(),
            1e-12 * dense.cwiseAbs().maxCoeff());
  EXPECT_EQ(W.col(local + 1).nonZeros(), 0);
  // The parts' columns are shared between the threads by the parts' sizes: the rows of the
  // parts of a column solved alone (another share) are the same bit for bit. (The separator's
  // rows come from one dense solve of all columns, whose blocking depends on their number.)
  const Index interiorRows = n - split.separatorSize();
  for (Index j = 0; j < B.cols(); ++j) {
    const Eigen::SparseMatrix<double> one = split.forwardSolve(B.middleCols(j, 1));
    Eigen::SparseMatrix<double>::InnerIterator a(W, j), b(one, 0);
    for (; a && a.row() < interiorRows; ++a, ++b) {
      ASSERT_TRUE(b) << "column " << j;
      EXPECT_EQ(a.row(), b.row());
      EXPECT_EQ(a.value(), b.value()) << "column " << j << " row " << a.row();
    }
    if (b) {
      EXPECT_GE(b.row(), interiorRows) << "column " << j;
    }
  }
}

TEST(SplitCholesky, IndefiniteMatrixIsReportedAfterTheFallback) {
  std::mt19937 rng(3);
  const Index side = 40;
  auto A = gridMatrix<double>(side, 0.0, rng);
  for (Index i = 0; i < A.rows(); ++i) A.coeffRef(i, i) -= 1.0;  // eigenvalues from -1 on
  SplitCholesky<double> split(splitSmall());
  ASSERT_TRUE(split.analyzePattern(A));
  EXPECT_FALSE(split.factorize(A));
  EXPECT_THROW(split.solve(Eigen::VectorXd::Ones(A.rows())), std::logic_error);
  // The failed split was redone as one factorization, which serves the same pattern after.
  EXPECT_EQ(split.separatorSize(), 0);
  for (Index i = 0; i < A.rows(); ++i) A.coeffRef(i, i) += 1.5;
  ASSERT_TRUE(split.factorize(A));
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(A.rows());
  const Eigen::SparseMatrix<double> full = A.selfadjointView<Eigen::Lower>();
  EXPECT_LE((full * split.solve(b) - b).norm(), 1e-10 * b.norm());
}

TEST(SplitCholesky, SmallSystemsAreOneFactorization) {
  std::mt19937 rng(4);
  const auto A = gridMatrix<double>(20, 0.1, rng);
  SplitCholesky<double> chol;  // default minSize: far above 400
  ASSERT_TRUE(chol.analyzePattern(A));
  ASSERT_TRUE(chol.factorize(A));
  EXPECT_EQ(chol.separatorSize(), 0);
  EXPECT_EQ(chol.largestPartFraction(), 1.0);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(A.rows());
  const Eigen::SparseMatrix<double> full = A.selfadjointView<Eigen::Lower>();
  EXPECT_LE((full * chol.solve(b) - b).norm(), 1e-10 * b.norm());
}

}  // namespace
}  // namespace rmiq::solver
