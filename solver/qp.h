// SPDX-License-Identifier: MIT
// Convex quadratic programs, the continuous core of stages 3 and 6:
//   minimize 1/2 x^T Q x + c^T x   s.t.  E x = e (equalities),  G x >= g (inequalities).
// Equalities are eliminated exactly (x = T y + x0, CoMISo-style, preferring unit pivots so
// integer relations stay exact), the reduced problem is symmetric positive definite and is
// solved by one sparse Cholesky factorization, or, with inequalities, by a primal-dual
// interior-point method whose every step is one factorization of the same sparsity pattern.
// With few inequalities (k) the steps are dense k x k systems on the one factorization of the
// Hessian; from QpOptions::minActiveSetInSpanRows rows on, that k x k dual is solved by an
// active set instead (solver/nonnegative_qp.h), warm-started across a lazy loop's rounds.
#pragma once
#include <Eigen/Sparse>
#include <chrono>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "mesh/types.h"

namespace rmiq::solver {

using SparseMatrix = Eigen::SparseMatrix<double>;
using Vector = Eigen::VectorXd;

// sum_k coefficient_k * x[variable_k]  (= or >=)  rhs
struct LinearRow {
  std::vector<std::pair<Index, double>> terms;
  double rhs = 0;
};

struct QuadraticProblem {
  SparseMatrix Q;  // symmetric positive semidefinite, n x n (both triangles stored)
  Vector c;        // n
  std::vector<LinearRow> equalities;
  std::vector<LinearRow> inequalities;
  Index numVariables() const { return static_cast<Index>(c.size()); }
};

struct QpOptions {
  double tolerance = 1e-10;  // relative residual / complementarity target of the IPM
  // When the interior point fails or stops at its limit, its best iterate is still accepted
  // with residuals below this.
  double acceptableTolerance = 1e-7;
  int maxIterations = 200;        // interior-point iterations
  double pivotTolerance = 1e-12;  // elimination: coefficients below this times the row max are zero
  // Interior point with few inequalities: M = H + C^T W C is inverted by the Woodbury identity
  // on the one factorization of H (sparse L^-1 P C^T, at worst variables x rows); above this size
  // the sparse M is factorized at every iteration instead.
  double maxDenseLowRank = 1e8;  // 1.2 GB of L^-1 P C^T at most (if it filled in)
  Index maxLowRankRows = 2000;   // and at most this many inequalities
  // From this many inequalities on, the low-rank k x k problem is solved by a dual active set
  // (solver/nonnegative_qp.h) started from the session's last multipliers, with any number of
  // rows while L^-1 P C^T has at most maxLowRankEntries entries (computed forwardSolveBlock
  // columns at a time; 12 bytes each).
  Index minActiveSetInSpanRows = 1000;
  double maxLowRankEntries = 3e7;  // (Input_wheel --layout: 14M for 15421 rows, peak 680 MB)
  Index forwardSolveBlock = 2048;
  // At most this many unknowns (after eliminating the equalities): the dense dual active-set
  // method instead of the interior point (exact infeasibility, no trouble with feasible sets
  // without interior; the branch-and-bound nodes and small meshes).
  Index maxDenseActiveSet = 600;
  int maxActiveSetIterations = 20000;
  // The interior point stops at this time (IterationLimit; its best iterate is still accepted
  // within acceptableTolerance): a caller out of time (the rounding's fallbacks) does not wait
  // for an infeasible solve's 200 iterations (Input_wheel --layout: 139 s at one scale).
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};

enum class QpStatus { Optimal, Infeasible, IterationLimit, NumericalFailure };
const char* toString(QpStatus s);

struct QpResult {
  Vector x;
  double objective = 0;
  QpStatus status = QpStatus::NumericalFailure;
  int iterations = 0;               // interior-point iterations (0 without inequalities)
  double maxEqualityViolation = 0;  // max |E x - e|
  double minInequalitySlack = 0;    // min (G x - g), +inf without inequalities
  // Last multipliers of the inequalities. When `Infeasible`, the rows with the largest ones
  // are the certificate: the constraints that cannot hold together.
  Vector duals;
  std::string message;
};

QpResult solveQp(const QuadraticProblem& problem, const QpOptions& options = {});

// The same, for many solves that share Q, c and the equalities and differ in their
// inequalities (the lazy orientation loop): elimination and the reduced Hessian are built once.
class QpSession {
 public:
  explicit QpSession(const QuadraticProblem& equalityPart, const QpOptions& options = {});
  ~QpSession();
  QpResult solve(const std::vector<LinearRow>& inequalities) const;
  // Whether `inequalities` can hold together with the equalities (solver::feasibleWithEqualities).
  bool feasibleWithEqualities(const std::vector<LinearRow>& inequalities) const;

 private:
  QpResult solve(const std::vector<LinearRow>& inequalities, bool allowLowRank) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Objective value 1/2 x^T Q x + c^T x.
double objective(const QuadraticProblem& problem, const Vector& x);

// The reduced Hessian T' Q T (Tt = T'), without exact zeros; from `minTwoThreadNonZeros`
// entries of Q on two threads, bit-identical to one.
SparseMatrix reducedHessian(const SparseMatrix& Tt, const SparseMatrix& Q, const SparseMatrix& T,
                            Index minTwoThreadNonZeros = 200000);

}  // namespace rmiq::solver
