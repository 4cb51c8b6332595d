// SPDX-License-Identifier: MIT
// Sparse Cholesky for symmetric positive definite systems: CHOLMOD's supernodal LL^T
// (SuiteSparse) when available, split in two parts on two threads for large systems
// (solver/split_cholesky.h); Eigen's SimplicialLLT otherwise. The symbolic analysis is done
// once per sparsity pattern and reused by every numeric factorization.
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
  Index separatorSize() const;  // of the two-way split (0: one factorization)
  static const char* backend();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// W' W as a dense matrix, for a W from forwardSolve: its rows are either short (the reach of
// one local row) or reached by most columns (the top separators of the elimination tree). The
// long rows go through one dense product, the short ones by their outer products; a generic
// sparse product spent 1-1.9 s per lazy round on Input_wheel (1100-1560 columns, 2M entries).
Eigen::MatrixXd gramMatrix(const SparseMatrix& W);

}  // namespace rmiq::solver
