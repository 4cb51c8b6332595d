// SPDX-License-Identifier: MIT
#include "solver/dense_cholesky.h"

#include <climits>
#include <utility>

#ifdef RMIQ_HAVE_LAPACK
extern "C" {  // LAPACK's Fortran interface (liblapack.so, reference or OpenBLAS)
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info);
void dpotrs_(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda,
             double* b, const int* ldb, int* info);
}
#endif

namespace rmiq::solver {

bool DenseCholesky::usesLapack() const {
#ifdef RMIQ_HAVE_LAPACK
  return factor_.rows() >= kMinLapackSize && factor_.rows() <= INT_MAX;
#else
  return false;
#endif
}

bool DenseCholesky::compute(Eigen::MatrixXd a) {
  factor_ = std::move(a);
  const Eigen::Index n = factor_.rows();
  ok_ = false;
  if (n != factor_.cols()) return false;
  if (n == 0) return ok_ = true;
#ifdef RMIQ_HAVE_LAPACK
  if (usesLapack()) {
    const char lower = 'L';
    const int size = static_cast<int>(n);
    int info = 0;
    dpotrf_(&lower, &size, factor_.data(), &size, &info);
    return ok_ = info == 0;
  }
#endif
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(factor_);  // in place
  return ok_ = llt.info() == Eigen::Success;
}

Eigen::VectorXd DenseCholesky::solve(const Eigen::VectorXd& b) const {
  Eigen::VectorXd x = b;
  const Eigen::Index n = factor_.rows();
  if (n == 0) return x;
#ifdef RMIQ_HAVE_LAPACK
  if (usesLapack()) {
    const char lower = 'L';
    const int size = static_cast<int>(n), one = 1;
    int info = 0;
    dpotrs_(&lower, &size, &one, factor_.data(), &size, x.data(), &size, &info);
    return x;
  }
#endif
  const auto L = factor_.triangularView<Eigen::Lower>();
  L.solveInPlace(x);
  L.transpose().solveInPlace(x);
  return x;
}

}  // namespace rmiq::solver
