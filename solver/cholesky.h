// SPDX-License-Identifier: MIT
// Sparse Cholesky for symmetric positive definite systems: CHOLMOD's supernodal LL^T
// (SuiteSparse) when available, Eigen's SimplicialLLT otherwise. The symbolic analysis is
// done once per sparsity pattern and reused by every numeric factorization.
#pragma once
#include <Eigen/Dense>
#include <memory>

#include "solver/qp.h"

namespace rmiq::solver {

class SparseCholesky {
 public:
  SparseCholesky();
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  void analyzePattern(const SparseMatrix& A);  // lower triangle is read
  bool factorize(const SparseMatrix& A);       // false if A is not positive definite
  Vector solve(const Vector& b) const;
  // W = L^-1 P B, the forward half of a solve, for sparse right-hand sides (A = P' L L' P), so
  // that B' A^-1 B = W' W. The rows of W are in the factor's order.
  SparseMatrix forwardSolve(const SparseMatrix& B) const;
  SparseMatrix forwardSolveDense(const SparseMatrix& B) const;  // the same, by dense solves
  static const char* backend();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rmiq::solver
