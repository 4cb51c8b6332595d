// SPDX-License-Identifier: MIT
#include "solver/cholesky.h"

#include <new>

#ifdef RMIQ_HAVE_CHOLMOD
#include "solver/split_cholesky.h"
#else
#include <Eigen/SparseCholesky>
#endif

namespace rmiq::solver {

struct SparseCholesky::Impl {
#ifdef RMIQ_HAVE_CHOLMOD
  SplitCholesky<double> llt;
#else
  Eigen::SimplicialLLT<SparseMatrix, Eigen::Lower> llt;
#endif
};

SparseCholesky::SparseCholesky() : impl_(std::make_unique<Impl>()) {}
SparseCholesky::~SparseCholesky() = default;

#ifdef RMIQ_HAVE_CHOLMOD
void SparseCholesky::analyzePattern(const SparseMatrix& A) {
  if (!impl_->llt.analyzePattern(A)) throw std::bad_alloc();  // CHOLMOD's only failure here
}

bool SparseCholesky::factorize(const SparseMatrix& A) {
  return impl_->llt.factorize(A);
}

Vector SparseCholesky::solve(const Vector& b) const {
  return impl_->llt.solve(b);
}

SparseMatrix SparseCholesky::forwardSolve(const SparseMatrix& B) const {
  return impl_->llt.forwardSolve(B);
}

SparseMatrix SparseCholesky::forwardSolveDense(const SparseMatrix& B) const {
  return impl_->llt.forwardSolveDense(B);
}

Index SparseCholesky::separatorSize() const {
  return impl_->llt.separatorSize();
}
#else
void SparseCholesky::analyzePattern(const SparseMatrix& A) {
  impl_->llt.analyzePattern(A);
}

bool SparseCholesky::factorize(const SparseMatrix& A) {
  impl_->llt.factorize(A);
  return impl_->llt.info() == Eigen::Success;
}

Vector SparseCholesky::solve(const Vector& b) const {
  return impl_->llt.solve(b);
}

SparseMatrix SparseCholesky::forwardSolve(const SparseMatrix& B) const {
  return forwardSolveDense(B);
}

Index SparseCholesky::separatorSize() const {
  return 0;
}

SparseMatrix SparseCholesky::forwardSolveDense(const SparseMatrix& B) const {
  // Eigen's factor is P A P' = L L'.
  Eigen::MatrixXd pb = impl_->llt.permutationP() * Eigen::MatrixXd(B);
  impl_->llt.matrixL().solveInPlace(pb);
  return pb.sparseView();
}
#endif

Eigen::MatrixXd gramMatrix(const SparseMatrix& W) {
  const Eigen::SparseMatrix<double, Eigen::RowMajor> R = W;
  const Index k = W.cols();
  // A row of m entries costs m^2 / 2 scattered updates, or k^2 / 2 in the dense product (many
  // times faster per entry): dense from a quarter of the columns on.
  std::vector<Index> longRows;
  for (Index r = 0; r < R.rows(); ++r)
    if (4 * R.row(r).nonZeros() > k) longRows.push_back(r);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(k, k);
  if (!longRows.empty()) {
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(static_cast<Index>(longRows.size()), k);
    for (size_t i = 0; i < longRows.size(); ++i)
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(R, longRows[i]); it; ++it)
        D(static_cast<Index>(i), it.col()) = it.value();
    K.selfadjointView<Eigen::Lower>().rankUpdate(D.transpose());
  }
  size_t next = 0;  // the next long row
  for (Index r = 0; r < R.rows(); ++r) {
    if (next < longRows.size() && longRows[next] == r) {
      ++next;
      continue;
    }
    const Index begin = R.outerIndexPtr()[r], end = R.outerIndexPtr()[r + 1];
    const int* col = R.innerIndexPtr();
    const double* val = R.valuePtr();
    for (Index a = begin; a < end; ++a)  // columns ascending: (col[a], col[b]) lies below
      for (Index b = begin; b <= a; ++b) K(col[a], col[b]) += val[a] * val[b];
  }
  for (Index j = 0; j < k; ++j)
    for (Index i = 0; i < j; ++i) K(i, j) = K(j, i);
  return K;
}

const char* SparseCholesky::backend() {
#ifdef RMIQ_HAVE_CHOLMOD
  return "cholmod-supernodal";
#else
  return "eigen-simplicial";
#endif
}

}  // namespace rmiq::solver
