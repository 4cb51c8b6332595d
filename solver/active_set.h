// SPDX-License-Identifier: MIT
// Dense dual active-set method for small strictly convex QPs (Goldfarb & Idnani, "A numerically
// stable dual method for solving strictly convex quadratic programs", Math. Programming 27,
// 1983):
//   minimize 1/2 y'Hy + h'y  subject to  a_i'y >= b_i,  a_j'y = b_j.
// It starts from the unconstrained minimizer and adds the most violated constraint at a time
// (dropping active inequalities whose multiplier would turn negative; equalities stay), so
// every iterate is dual feasible and the dual objective never decreases. Infeasibility is
// decided combinatorially: a violated row that is a non-negative combination of active rows
// (equalities with either sign) is a Farkas certificate. It copes with what makes an interior
// point fail on the branch-and-bound nodes: feasible sets without interior, dependent and
// duplicate rows. Cost O(n^2) per step, with n the unknowns.
// Every iterate minimizes over its working set, so a solved state is a valid start after rows
// are added: the branch-and-bound nodes and the rounding of stage 6 differ from a solved
// relaxation by a few fixes (equalities) and orientation rows, and warm-started they cost a
// few updates of the working set instead of a new factorization.
#pragma once
#include <Eigen/Dense>
#include <vector>

#include "solver/qp.h"

namespace rmiq::solver {

struct ActiveSetResult {
  Vector y;
  QpStatus status = QpStatus::NumericalFailure;
  Vector duals;  // per row: multiplier (Optimal), or Farkas weights of the conflict (Infeasible)
  int iterations = 0;
  std::string message;
};

// H = L L' densely: J0 = L^-T and yFree = -H^-1 h; false if H is not numerically positive
// definite.
bool denseStart(const SparseMatrix& H, const Vector& h, Eigen::MatrixXd& J0, Vector& yFree);

class DualActiveSet {
 public:
  // J0 = L^-T for H = L L' and yFree = -H^-1 h: the state without rows.
  DualActiveSet(const Eigen::MatrixXd& J0, const Vector& yFree);

  // Coefficients up to this size are dropped; a row without others is determined, and is
  // violated if it misses its bound by more than kDeterminedSlack (1 + |b|).
  static constexpr double kEmptyCoefficient = 1e-12, kDeterminedSlack = 1e-9;
  // Appends a row in y (terms a, rhs b): a'y >= b, or a'y = b. Rows enter the working set in
  // the next solve if they are violated at the current point.
  void addRow(const LinearRow& row, bool equality);
  Index numRows() const { return static_cast<Index>(rows_.size()); }
  Index numUnknowns() const { return J_.rows(); }
  // Bytes held (the dense factors), for a caller that keeps several states.
  size_t bytes() const;

  // Goldfarb-Idnani from the current working set until every row holds within `tolerance`
  // (relative to the row's norm and rhs); duals per row in the order added.
  ActiveSetResult solve(double tolerance, int maxIterations);
  const Vector& y() const { return y_; }

 private:
  struct Row {
    LinearRow row;
    double norm = 0;
    bool equality = false;
  };
  double slack(Index i) const;  // (a'y - b) / |a|
  Vector project(Index i, double scale) const;
  bool add(Vector& d);
  void drop(Index l);

  // The factorization of the working set (J = L^-T Q, R): the first q columns of J span the
  // active normals through R (J1 R = L^-T N), the others their H-orthogonal complement, so
  // z = J2 J2' n is the primal step direction for a new normal n and R^-1 J1' n its dual one.
  Eigen::MatrixXd J_, R_;
  Index q_ = 0;
  Vector work_;  // workspace of the reflections (J's rows)
  Vector y_;
  std::vector<Row> rows_;
  std::vector<Index> active_;   // rows of the working set, in the order of R's columns
  std::vector<double> sign_;    // +1, or -1 for an equality entered from above
  Vector u_;                    // their multipliers (for the normalized, signed rows)
  std::vector<char> isActive_;  // per row
  Index violatedRow_ = -1;      // the first determined row that is violated
};

// One solve from the state without rows (the rows of C, right-hand sides d, all >=).
ActiveSetResult solveDenseActiveSet(const Eigen::MatrixXd& J0, const Vector& yFree,
                                    const Eigen::SparseMatrix<double, Eigen::RowMajor>& C,
                                    const Vector& d, double tolerance, int maxIterations);

}  // namespace rmiq::solver
