// SPDX-License-Identifier: MIT
#include "solver/normal_matrix.h"

#include <algorithm>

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
  // so a product that happens to cancel keeps its slot), column by column with a marker
  // (Gustavson's symbolic product): no triplet list. Building 15 M pairs as triplets took
  // 2.6 s of a 3.2 s interior point (Input_wheel edge-rel 0.05, separator rows of up to 724
  // terms); the iterations themselves 0.6 s.
  const size_t terms = cols_.size();
  std::vector<int> termRow(terms);
  for (Index r = 0; r < m; ++r)
    std::fill(termRow.begin() + rowStart_[r], termRow.begin() + rowStart_[r + 1],
              static_cast<int>(r));
  // The terms of each column (ascending rows, so slots are written in a cache-friendly order).
  std::vector<int> colStart(static_cast<size_t>(n) + 1, 0), colTerm(terms);
  for (int c : cols_) ++colStart[static_cast<size_t>(c) + 1];
  for (Index j = 0; j < n; ++j) colStart[j + 1] += colStart[j];
  {
    std::vector<int> fill(colStart.begin(), colStart.end() - 1);
    for (size_t t = 0; t < terms; ++t) colTerm[fill[cols_[t]]++] = static_cast<int>(t);
  }
  // Slots are ordered as assemble() reads them: by row, then pairs (b, a >= b) of its terms.
  std::vector<size_t> pairStart(static_cast<size_t>(m) + 1, 0);
  for (Index r = 0; r < m; ++r) {
    const size_t len = static_cast<size_t>(rowStart_[r + 1] - rowStart_[r]);
    pairStart[r + 1] = pairStart[r] + len * (len + 1) / 2;
  }
  slot_.assign(pairStart[m], 0);
  const SparseMatrix lowerH = H.triangularView<Eigen::Lower>();
  std::vector<int> outer(static_cast<size_t>(n) + 1, 0), inner, mark(n, -1), pos(n, 0), column;
  std::vector<double> values;
  for (Index j = 0; j < n; ++j) {
    column.clear();
    auto add = [&](int i) {
      if (mark[i] != j) mark[i] = static_cast<int>(j), column.push_back(i);
    };
    for (SparseMatrix::InnerIterator it(lowerH, j); it; ++it) add(static_cast<int>(it.row()));
    for (int p = colStart[j]; p < colStart[j + 1]; ++p) {
      const int t = colTerm[p], e = rowStart_[termRow[t] + 1];
      for (int a = t; a < e; ++a) add(cols_[a]);  // columns ascend within a row: all >= j
    }
    std::sort(column.begin(), column.end());
    for (size_t q = 0; q < column.size(); ++q) pos[column[q]] = static_cast<int>(inner.size() + q);
    inner.insert(inner.end(), column.begin(), column.end());
    values.resize(inner.size(), 0.0);
    outer[j + 1] = static_cast<int>(inner.size());
    for (SparseMatrix::InnerIterator it(lowerH, j); it; ++it) values[pos[it.row()]] += it.value();
    for (int p = colStart[j]; p < colStart[j + 1]; ++p) {
      const int t = colTerm[p], r = termRow[t], b0 = rowStart_[r], e = rowStart_[r + 1];
      const size_t len = static_cast<size_t>(e - b0), k = static_cast<size_t>(t - b0);
      // pairs (b, a) of row r before b = b0 + k: len + (len - 1) + ... + (len - k + 1)
      int* out = slot_.data() + pairStart[r] + k * (2 * len - k + 1) / 2;
      for (int a = t; a < e; ++a) *out++ = pos[cols_[a]];
    }
  }
  m_.resize(n, n);
  m_.resizeNonZeros(static_cast<Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), m_.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), m_.innerIndexPtr());
  std::copy(values.begin(), values.end(), m_.valuePtr());
  hValues_ = std::move(values);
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
