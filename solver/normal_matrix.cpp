// SPDX-License-Identifier: MIT
#include "solver/normal_matrix.h"

#include <algorithm>

#include "mesh/two_threads.h"

namespace rmiq::solver {
namespace {
// Products and entries of one assembly above which its columns are split between two threads
// (a thread costs some tens of microseconds; this is about a millisecond of work).
constexpr double kTwoThreadWork = 5e5;
}  // namespace

// Defaults: 4e7 pairs is about a second of symbolic product, n = 8000 a dense accumulator of
// 512 MB.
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
  mode_ = pairs <= maxPairs ? Mode::Columns : n <= maxDense ? Mode::Dense : Mode::Generic;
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
  // so a product that happens to cancel keeps its place), column by column with a marker
  // (Gustavson's symbolic product): no triplet list. Building 15 M pairs as triplets took
  // 2.6 s of a 3.2 s interior point (Input_wheel edge-rel 0.05, separator rows of up to 724
  // terms); the iterations themselves 0.6 s.
  const size_t terms = cols_.size();
  termRow_.resize(terms);
  for (Index r = 0; r < m; ++r)
    std::fill(termRow_.begin() + rowStart_[r], termRow_.begin() + rowStart_[r + 1],
              static_cast<int>(r));
  // The terms of each column, in ascending rows: assemble() adds the rows' products in that
  // order.
  colStart_.assign(static_cast<size_t>(n) + 1, 0);
  colTerm_.resize(terms);
  for (int c : cols_) ++colStart_[static_cast<size_t>(c) + 1];
  for (Index j = 0; j < n; ++j) colStart_[j + 1] += colStart_[j];
  {
    std::vector<int> fill(colStart_.begin(), colStart_.end() - 1);
    for (size_t t = 0; t < terms; ++t) colTerm_[fill[cols_[t]]++] = static_cast<int>(t);
  }
  const SparseMatrix lowerH = H.triangularView<Eigen::Lower>();
  std::vector<int> outer(static_cast<size_t>(n) + 1, 0), inner, mark(n, -1), column;
  std::vector<double> values;
  acc_.assign(static_cast<size_t>(n), 0.0);
  for (Index j = 0; j < n; ++j) {
    column.clear();
    auto add = [&](int i) {
      if (mark[i] != j) mark[i] = static_cast<int>(j), column.push_back(i);
    };
    for (SparseMatrix::InnerIterator it(lowerH, j); it; ++it) add(static_cast<int>(it.row()));
    for (int p = colStart_[j]; p < colStart_[j + 1]; ++p) {
      const int t = colTerm_[p], e = rowStart_[termRow_[t] + 1];
      for (int a = t; a < e; ++a) add(cols_[a]);  // columns ascend within a row: all >= j
    }
    std::sort(column.begin(), column.end());
    for (SparseMatrix::InnerIterator it(lowerH, j); it; ++it) acc_[it.row()] += it.value();
    for (int i : column) values.push_back(acc_[i]), acc_[i] = 0.0;
    inner.insert(inner.end(), column.begin(), column.end());
    outer[j + 1] = static_cast<int>(inner.size());
  }
  m_.resize(n, n);
  m_.resizeNonZeros(static_cast<Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), m_.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), m_.innerIndexPtr());
  std::copy(values.begin(), values.end(), m_.valuePtr());
  hValues_ = std::move(values);
  // Two column ranges of equal work (the products of each column plus its entries) for two
  // threads, when there is enough of it to pay for a thread.
  double work = 0;
  std::vector<double> upTo(static_cast<size_t>(n) + 1, 0.0);
  for (Index j = 0; j < n; ++j) {
    work += outer[j + 1] - outer[j];
    for (int p = colStart_[j]; p < colStart_[j + 1]; ++p)
      work += rowStart_[termRow_[colTerm_[p]] + 1] - colTerm_[p];
    upTo[j + 1] = work;
  }
  if (work >= kTwoThreadWork) {
    split_ =
        static_cast<Index>(std::lower_bound(upTo.begin(), upTo.end(), 0.5 * work) - upTo.begin());
    acc2_.assign(static_cast<size_t>(n), 0.0);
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
  // Column by column (see the header): the same products, added in the same order (H, then
  // the rows in ascending order) as a scatter in row order would add them. Every column is
  // computed alone, so splitting the columns between two threads changes no bit.
  double* v = m_.valuePtr();
  const int* outer = m_.outerIndexPtr();
  const int* inner = m_.innerIndexPtr();
  auto columns = [&](Index first, Index last, double* acc) {
    for (Index j = first; j < last; ++j) {
      for (int p = outer[j]; p < outer[j + 1]; ++p) acc[inner[p]] = hValues_[p];
      for (int p = colStart_[j]; p < colStart_[j + 1]; ++p) {
        const int t = colTerm_[p], r = termRow_[t], e = rowStart_[r + 1];
        const double wb = w[r] * vals_[t];
        for (int a = t; a < e; ++a) acc[cols_[a]] += wb * vals_[a];
      }
      for (int p = outer[j]; p < outer[j + 1]; ++p) v[p] = acc[inner[p]];
    }
  };
  const Index n = m_.outerSize();
  if (split_ > 0 && split_ < n)
    onTwoThreads([&] { columns(0, split_, acc_.data()); },
                 [&] { columns(split_, n, acc2_.data()); });
  else
    columns(0, n, acc_.data());
  return m_;
}

}  // namespace rmiq::solver
