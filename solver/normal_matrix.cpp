// SPDX-License-Identifier: MIT
#include "solver/normal_matrix.h"

#include <algorithm>
#include <stdexcept>

namespace rmiq::solver {
namespace {
constexpr double kMaxPairs = 4e7;  // 160 MB of slots
}  // namespace

NormalMatrix::NormalMatrix(const SparseMatrix& H, const SparseMatrix& C) {
  const Eigen::SparseMatrix<double, Eigen::RowMajor> rows = C;
  const Index m = rows.rows();
  // Memory: one slot per pair; past the cap (rows of hundreds of terms) the generic product.
  double pairs = 0;
  for (Index r = 0; r < m; ++r) {
    const double k = static_cast<double>(rows.outerIndexPtr()[r + 1] - rows.outerIndexPtr()[r]);
    pairs += 0.5 * k * (k + 1);
  }
  if (pairs > kMaxPairs) {
    generic_ = true;
    h_ = H;
    c_ = C;
    return;
  }
  rowStart_.assign(static_cast<size_t>(m) + 1, 0);
  for (Index r = 0; r < m; ++r) {
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(rows, r); it; ++it) {
      cols_.push_back(static_cast<int>(it.col()));
      vals_.push_back(it.value());
    }
    rowStart_[static_cast<size_t>(r) + 1] = static_cast<int>(cols_.size());
  }
  // Pattern: H's lower triangle and every pair of columns that share a row of C (structural,
  // so a product that happens to cancel keeps its slot).
  std::vector<Eigen::Triplet<double>> t;
  for (Index j = 0; j < H.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(H, j); it; ++it)
      if (it.row() >= it.col()) t.emplace_back(it.row(), it.col(), it.value());
  for (Index r = 0; r < m; ++r) {
    const int b0 = rowStart_[r], e = rowStart_[r + 1];
    for (int b = b0; b < e; ++b)
      for (int a = b; a < e; ++a) t.emplace_back(cols_[a], cols_[b], 0.0);
  }
  m_.resize(H.rows(), H.cols());
  m_.setFromTriplets(t.begin(), t.end());  // sums duplicates: the values are H's lower part
  m_.makeCompressed();
  hValues_.assign(m_.valuePtr(), m_.valuePtr() + m_.nonZeros());
  // The slot of each pair: in column cols_[b], the row cols_[a] (rows ascending in a column,
  // and a walks ascending columns, so one forward scan per b).
  const int* outer = m_.outerIndexPtr();
  const int* inner = m_.innerIndexPtr();
  for (Index r = 0; r < m; ++r) {
    const int b0 = rowStart_[r], e = rowStart_[r + 1];
    for (int b = b0; b < e; ++b) {
      int p = outer[cols_[b]];
      const int pEnd = outer[cols_[b] + 1];
      for (int a = b; a < e; ++a) {
        while (p < pEnd && inner[p] < cols_[a]) ++p;
        if (p == pEnd || inner[p] != cols_[a]) throw std::logic_error("NormalMatrix: pattern");
        slot_.push_back(p);
      }
    }
  }
}

const SparseMatrix& NormalMatrix::assemble(const Vector& w) {
  if (generic_) {
    m_ = SparseMatrix(h_ + SparseMatrix(c_.transpose()) * w.asDiagonal() * c_)
             .triangularView<Eigen::Lower>();
    return m_;
  }
  double* v = m_.valuePtr();
  std::copy(hValues_.begin(), hValues_.end(), v);
  const int* slot = slot_.data();
  const Index m = static_cast<Index>(rowStart_.size()) - 1;
  for (Index r = 0; r < m; ++r) {
    const int b0 = rowStart_[r], e = rowStart_[r + 1];
    const double wr = w[r];
    for (int b = b0; b < e; ++b) {
      const double wb = wr * vals_[b];
      for (int a = b; a < e; ++a) v[*slot++] += wb * vals_[a];
    }
  }
  return m_;
}

}  // namespace rmiq::solver
