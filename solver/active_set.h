// SPDX-License-Identifier: MIT
// Dense dual active-set method for small strictly convex QPs (Goldfarb & Idnani, "A numerically
// stable dual method for solving strictly convex quadratic programs", Math. Programming 27,
// 1983):
//   minimize 1/2 y'Hy + h'y  subject to  C y >= d.
// It starts from the unconstrained minimizer and adds the most violated constraint at a time
// (dropping active ones whose multiplier would turn negative), so every iterate is dual
// feasible and the dual objective never decreases. Infeasibility is decided combinatorially:
// a violated row that is a non-negative combination of active rows is a Farkas certificate.
// It copes with what makes an interior point fail on the branch-and-bound nodes: feasible sets
// without interior, dependent and duplicate rows. Cost O(n^2) per step, with n the unknowns.
#pragma once
#include <Eigen/Dense>

#include "solver/qp.h"

namespace rmiq::solver {

struct ActiveSetResult {
  Vector y;
  QpStatus status = QpStatus::NumericalFailure;
  Vector duals;  // per row: multiplier (Optimal), or Farkas weights of the conflict (Infeasible)
  int iterations = 0;
  std::string message;
};

// `J0` = L^-T for the Cholesky factor of H = L L' (computed once per Hessian); `yFree` = -H^-1 h;
// `C` by rows (non-zero rows). A row
// is violated when (C y - d)_i < -tolerance * (1 + |d_i|) after normalizing it to unit length.
ActiveSetResult solveDenseActiveSet(const Eigen::MatrixXd& J0, const Vector& yFree,
                                    const Eigen::SparseMatrix<double, Eigen::RowMajor>& C,
                                    const Vector& d, double tolerance, int maxIterations);

}  // namespace rmiq::solver
