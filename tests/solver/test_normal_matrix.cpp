// SPDX-License-Identifier: MIT
// The interior point's Newton matrix on a fixed pattern equals the generic product.
#include <gtest/gtest.h>

#include <random>

#include "solver/normal_matrix.h"

namespace rmiq::solver {
namespace {

SparseMatrix randomSparse(Index rows, Index cols, double density, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1), p(0, 1);
  std::vector<Eigen::Triplet<double>> t;
  for (Index i = 0; i < rows; ++i)
    for (Index j = 0; j < cols; ++j)
      if (p(rng) < density) t.emplace_back(i, j, u(rng));
  SparseMatrix m(rows, cols);
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

TEST(NormalMatrix, EqualsHPlusCtWCOnEveryWeightVector) {
  std::mt19937 rng(7);
  const Index n = 40, m = 90;
  const SparseMatrix B = randomSparse(n, n, 0.05, rng);
  SparseMatrix H = SparseMatrix(B * SparseMatrix(B.transpose()));
  for (Index i = 0; i < n; ++i) H.coeffRef(i, i) += 1;  // SPD, full pattern on both sides
  SparseMatrix C = randomSparse(m, n, 0.1, rng);
  C.coeffRef(3, 5) = 0.0;  // a stored zero keeps its slot and contributes nothing
  // Columns (default limits), the dense accumulator (no columns allowed), the generic product.
  for (const auto& [maxPairs, maxDense] :
       {std::pair<double, Index>{4e7, 8000}, {0.0, 8000}, {0.0, 0}}) {
    NormalMatrix normal(H, C, maxPairs, maxDense);
    std::uniform_real_distribution<double> pw(1e-6, 1e6);
    for (int trial = 0; trial < 3; ++trial) {
      Vector w(m);
      for (Index i = 0; i < m; ++i) w[i] = pw(rng);
      const Eigen::MatrixXd expected =
          Eigen::MatrixXd(H + SparseMatrix(C.transpose()) * w.asDiagonal() * C);
      const Eigen::MatrixXd lower = Eigen::MatrixXd(normal.assemble(w));
      for (Index j = 0; j < n; ++j)
        for (Index i = 0; i < n; ++i) {
          const double want = i >= j ? expected(i, j) : 0.0;  // only the lower triangle is formed
          EXPECT_NEAR(lower(i, j), want, 1e-9 * (1 + std::fabs(want)))
              << i << "," << j << " limits " << maxPairs << " " << maxDense;
        }
    }
  }
}

// Enough products (about 1.5e6) for the columns to be split between two threads: the split
// changes no bit against one thread's columns, and both equal the product.
TEST(NormalMatrix, TwoThreadColumnsEqualOneThreadBitForBit) {
  std::mt19937 rng(11);
  const Index n = 300, m = 1500;
  SparseMatrix H = randomSparse(n, n, 0.01, rng);
  H = SparseMatrix(SparseMatrix(H.transpose()) * H);
  for (Index i = 0; i < n; ++i) H.coeffRef(i, i) += 1;
  const SparseMatrix C = randomSparse(m, n, 0.15, rng);
  Vector w(m);
  std::uniform_real_distribution<double> pw(1e-3, 1e3);
  for (Index i = 0; i < m; ++i) w[i] = pw(rng);
  NormalMatrix split(H, C), dense(H, C, 0.0, 8000);
  const Eigen::MatrixXd a = Eigen::MatrixXd(split.assemble(w));
  const Eigen::MatrixXd b = Eigen::MatrixXd(dense.assemble(w));
  const Eigen::MatrixXd expected =
      Eigen::MatrixXd(H + SparseMatrix(C.transpose()) * w.asDiagonal() * C);
  // The same products in the same order as a scatter in row order: the dense accumulator.
  EXPECT_EQ(a, b);
  for (Index j = 0; j < n; ++j)
    for (Index i = j; i < n; ++i)
      ASSERT_NEAR(a(i, j), expected(i, j), 1e-9 * (1 + std::fabs(expected(i, j))));
}

TEST(NormalMatrix, DenseRowsAndAHessianStoredAsItsLowerTriangle) {
  // Separator rows in the reduced variables reach most columns (Input_wheel: up to 724 terms
  // of 2120); slots of dense and short rows interleave in every column.
  std::mt19937 rng(11);
  const Index n = 30, m = 25;
  const SparseMatrix B = randomSparse(n, n, 0.1, rng);
  SparseMatrix full = SparseMatrix(B * SparseMatrix(B.transpose()));
  for (Index i = 0; i < n; ++i) full.coeffRef(i, i) += 1;
  const SparseMatrix lowerOnly = full.triangularView<Eigen::Lower>();
  SparseMatrix C = randomSparse(m, n, 0.08, rng);
  std::uniform_real_distribution<double> u(-1, 1);
  for (Index r : {0, 7, 24})
    for (Index j = 0; j < n; ++j) C.coeffRef(r, j) = u(rng);  // dense rows
  NormalMatrix normal(lowerOnly, C);
  Vector w(m);
  for (Index i = 0; i < m; ++i) w[i] = 0.5 + i;
  const Eigen::MatrixXd expected =
      Eigen::MatrixXd(full + SparseMatrix(C.transpose()) * w.asDiagonal() * C);
  const Eigen::MatrixXd lower = Eigen::MatrixXd(normal.assemble(w));
  for (Index j = 0; j < n; ++j)
    for (Index i = j; i < n; ++i)
      EXPECT_NEAR(lower(i, j), expected(i, j), 1e-9 * (1 + std::fabs(expected(i, j))))
          << i << "," << j;
}

TEST(NormalMatrix, RowsWithoutTermsAndEmptyHKeepTheDiagonalPattern) {
  SparseMatrix H(3, 3);
  H.insert(0, 0) = 2;
  H.insert(1, 1) = 3;
  H.insert(2, 2) = 4;
  SparseMatrix C(2, 3);  // row 0 empty, row 1 couples 0 and 2
  C.insert(1, 0) = 1;
  C.insert(1, 2) = -2;
  for (double maxPairs : {4e7, 0.0}) {
    NormalMatrix normal(H, C, maxPairs);
    Vector w(2);
    w << 5, 0.5;
    const Eigen::MatrixXd M = Eigen::MatrixXd(normal.assemble(w));
    EXPECT_DOUBLE_EQ(M(0, 0), 2.5);
    EXPECT_DOUBLE_EQ(M(2, 0), -1.0);
    EXPECT_DOUBLE_EQ(M(0, 2), 0.0);
    EXPECT_DOUBLE_EQ(M(1, 1), 3.0);
    EXPECT_DOUBLE_EQ(M(2, 2), 6.0);
  }
}

}  // namespace
}  // namespace rmiq::solver
