// SPDX-License-Identifier: MIT
// Dense Cholesky A = L L' of a symmetric positive definite matrix, by LAPACK's dpotrf (the
// system's BLAS: OpenBLAS on Debian, with the CPU's vector kernels) when rmiq is built with
// LAPACK, else by Eigen's blocked LLT. Eigen's own kernels are compiled for the baseline x86-64
// (SSE2): at k = 2000 they took 0.24-0.37 s per factorization, dpotrf 0.07-0.14 s (this
// machine, 2 or 1 threads). The interior point of few inequalities factorizes one such k x k
// system per iteration (solver/qp.cpp), 18 % of the Input_wheel remesh at edge-rel 0.025.
// Below kMinLapackSize Eigen's LLT is as fast (0.002 s both at 300) and is kept: the small
// problems of most meshes keep their results bit for bit.
#pragma once
#include <Eigen/Dense>

namespace rmiq::solver {

class DenseCholesky {
 public:
  // Factorizes the lower triangle of `a` (moved in, overwritten by L); false if `a` is not
  // numerically positive definite.
  bool compute(Eigen::MatrixXd a);
  bool ok() const { return ok_; }
  // A^-1 b (only after a successful compute).
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  static constexpr Eigen::Index kMinLapackSize = 500;
  bool usesLapack() const;  // for the current size (false without LAPACK)

 private:
  Eigen::MatrixXd factor_;  // L in the lower triangle
  bool ok_ = false;
};

}  // namespace rmiq::solver
