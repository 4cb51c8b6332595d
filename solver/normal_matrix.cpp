// SPDX-License-Identifier: MIT
#include "solver/normal_matrix.h"

#include <algorithm>
#include <stdexcept>

namespace rmiq::solver {
// Defaults: 4e7 pairs are 160 MB of slots, n = 8000 a dense accumulator of 512 MB.
NormalMatrix::NormalMatrix(const SparseMatrix& H, const SparseMatrix& C, double maxPairs,
                           Index maxDense) {
  const Eigen::SparseMatrix<double, Eigen::RowMajor> rows = C;
  const Index m = rows.rows(), n = H.rows();
  // Memory: one slot per pair; past the cap (rows of hundreds of terms) a dense accumulator
  // if n is small enough, else the generic product.
  double pairs = 0;
  for (Index r = 0; r < m; ++r) {
    const double k = static_cast<double>(rows.outerIndexPtr()[r + 1] - rows.outerIndexPtr()[r]);
    pairs += 0.5 * k * (k + 1);
  }
  mode_ = pairs <= maxPairs ? Mode::Slots : n <= maxDense ? Mode::Dense : Mode::Generic;
  if (mode_ == Mode::Generic) {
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
  if (mode_ == Mode::Dense) {
    // The pattern once (structural product), H scattered into the accumulator each time.
    const SparseMatrix ones = C.cwiseAbs(), onesT = ones.transpose();
    m_ = SparseMatrix(SparseMatrix(H.cwiseAbs()) + onesT * ones).triangularView<Eigen::Lower>();
    m_.makeCompressed();
    h_ = SparseMatrix(H.triangularView<Eigen::Lower>());
    dense_.resize(n, n);
    return;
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
  std::vector<Eigen::Triplet<double>>().swap(t);  // up to 640 MB: freed before the slots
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
  const Index m = static_cast<Index>(rowStart_.size()) - 1;
  if (mode_ == Mode::Generic) {
    m_ = SparseMatrix(h_ + SparseMatrix(c_.transpose()) * w.asDiagonal() * c_)
             .triangularView<Eigen::Lower>();
    return m_;
  }
  if (mode_ == Mode::Dense) {
    const Index n = dense_.rows();
    for (Index j = 0; j < n; ++j) dense_.col(j).tail(n - j).setZero();  // lower triangle
    for (Index j = 0; j < h_.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(h_, j); it; ++it) dense_(it.row(), j) += it.value();
    for (Index r = 0; r < m; ++r) {
      const int b0 = rowStart_[r], e = rowStart_[r + 1];
      const double wr = w[r];
      for (int b = b0; b < e; ++b) {
        double* col = dense_.col(cols_[b]).data();
        const double wb = wr * vals_[b];
        for (int a = b; a < e; ++a) col[cols_[a]] += wb * vals_[a];
      }
    }
    double* v = m_.valuePtr();
    for (Index j = 0; j < m_.outerSize(); ++j)
      for (int p = m_.outerIndexPtr()[j]; p < m_.outerIndexPtr()[j + 1]; ++p)
        v[p] = dense_(m_.innerIndexPtr()[p], j);
    return m_;
  }
  double* v = m_.valuePtr();
  std::copy(hValues_.begin(), hValues_.end(), v);
  const int* slot = slot_.data();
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
