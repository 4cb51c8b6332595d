// SPDX-License-Identifier: MIT
// The sparse forward solve of the Cholesky factor: W = L^-1 P B with W'W = B' A^-1 B.
#include <gtest/gtest.h>

#include <random>

#include "solver/cholesky.h"

namespace rmiq::solver {
namespace {

// The Laplacian of a side x side grid plus a small mass term: positive definite, mesh-like.
SparseMatrix gridMatrix(Index side) {
  std::vector<Eigen::Triplet<double>> t;
  auto id = [&](Index i, Index j) { return i * side + j; };
  for (Index i = 0; i < side; ++i)
    for (Index j = 0; j < side; ++j) {
      t.emplace_back(id(i, j), id(i, j), 0.01);
      for (auto [di, dj] : {std::pair<Index, Index>{1, 0}, {0, 1}}) {
        if (i + di >= side || j + dj >= side) continue;
        const Index a = id(i, j), b = id(i + di, j + dj);
        t.emplace_back(a, a, 1), t.emplace_back(b, b, 1);
        t.emplace_back(a, b, -1), t.emplace_back(b, a, -1);
      }
    }
  SparseMatrix A(side * side, side * side);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

// Columns with a few entries in one neighbourhood (like an orientation row), one empty column
// and one dense column.
SparseMatrix rightHandSides(Index side, std::mt19937& rng) {
  std::uniform_int_distribution<Index> cell(0, side - 2);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Triplet<double>> t;
  const Index local = 40;  // with the two below, enough for forwardSolve's two threads
  for (Index c = 0; c < local; ++c) {
    const Index i = cell(rng), j = cell(rng);
    for (Index v : {i * side + j, i * side + j + 1, (i + 1) * side + j})
      t.emplace_back(v, c, u(rng));
  }
  for (Index v = 0; v < side * side; ++v) t.emplace_back(v, local + 1, u(rng));
  SparseMatrix B(side * side, local + 2);
  B.setFromTriplets(t.begin(), t.end());
  return B;
}

TEST(SparseCholesky, ForwardSolveGivesTheInverseQuadraticForm) {
  const Index side = 60, n = side * side;
  const SparseMatrix A = gridMatrix(side);
  SparseCholesky chol;
  chol.analyzePattern(A);
  ASSERT_TRUE(chol.factorize(A));
  std::mt19937 rng(7);
  const SparseMatrix B = rightHandSides(side, rng);
  const SparseMatrix W = chol.forwardSolve(B);
  ASSERT_EQ(W.rows(), n);
  ASSERT_EQ(W.cols(), B.cols());
  const Eigen::MatrixXd K = Eigen::MatrixXd(SparseMatrix(W.transpose()) * W);
  Eigen::MatrixXd AinvB(n, B.cols());
  for (Index j = 0; j < B.cols(); ++j) AinvB.col(j) = chol.solve(Vector(B.col(j)));
  const Eigen::MatrixXd expected = Eigen::MatrixXd(B.transpose()) * AinvB;
  EXPECT_LE((K - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff());
  // The same factor solved densely.
  const Eigen::MatrixXd dense = Eigen::MatrixXd(chol.forwardSolveDense(B));
  EXPECT_LE((Eigen::MatrixXd(W) - dense).cwiseAbs().maxCoeff(),
            1e-12 * dense.cwiseAbs().maxCoeff());
  EXPECT_EQ(W.col(40).nonZeros(), 0);  // the empty column stays empty
  // A local column reaches only part of the factor (the point of solving it sparsely).
  Index localMax = 0;
  for (Index j = 0; j < 40; ++j) localMax = std::max<Index>(localMax, W.col(j).nonZeros());
  if (std::string(SparseCholesky::backend()) == "cholmod-supernodal") {
    EXPECT_LT(localMax, n / 2);
  }
}

// Rows of every length: the long ones (a quarter of the columns and more) go through the dense
// product, the others through their outer products; both give W'W.
TEST(SparseCholesky, GramMatrixOfShortAndLongRows) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<Index> col(0, 39);
  const Index n = 500, k = 40;
  std::vector<Eigen::Triplet<double>> t;
  for (Index r = 0; r < n; ++r) {
    const Index len = r % 50 == 0 ? k : r % 7;  // every 50th row full, the others short or empty
    for (Index e = 0; e < len; ++e) t.emplace_back(r, len == k ? e : col(rng), u(rng));
  }
  SparseMatrix W(n, k);
  W.setFromTriplets(t.begin(), t.end());
  const Eigen::MatrixXd expected = Eigen::MatrixXd(W).transpose() * Eigen::MatrixXd(W);
  const Eigen::MatrixXd K = gramMatrix(W);
  EXPECT_LE((K - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff());
  EXPECT_EQ(K, K.transpose());
  EXPECT_EQ(gramMatrix(SparseMatrix(n, 0)).size(), 0);
}

TEST(SparseCholesky, ForwardSolveOfNoColumns) {
  const SparseMatrix A = gridMatrix(5);
  SparseCholesky chol;
  chol.analyzePattern(A);
  ASSERT_TRUE(chol.factorize(A));
  const SparseMatrix W = chol.forwardSolve(SparseMatrix(25, 0));
  EXPECT_EQ(W.rows(), 25);
  EXPECT_EQ(W.cols(), 0);
}

}  // namespace
}  // namespace rmiq::solver
