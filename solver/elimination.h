// SPDX-License-Identifier: MIT
// Exact elimination of linear equality constraints: every solution of E x = e is
// x = T y + x0 for free variables y. Pivots are chosen per row preferring coefficients of
// magnitude 1 (then the largest), so relations such as u_b = u_a + t stay exact in double.
#pragma once
#include "solver/qp.h"

namespace rmiq::solver {

struct AffineSubstitution {
  SparseMatrix T;             // n x m
  Vector x0;                  // n
  std::vector<Index> freeOf;  // per variable: its column in y, or kInvalid if eliminated
  Index numFree() const { return static_cast<Index>(T.cols()); }
  bool consistent = true;   // false: the equalities contradict each other
  Index redundantRows = 0;  // rows that were linear combinations of others
};

// `pivotPriority` (optional, per variable): a row pivots on a variable of the lowest priority
// it has (then by the rules above). Continuous variables before integer ones keep every
// eliminated integer variable an integer combination of free integer variables.
AffineSubstitution eliminateEqualities(Index numVariables, const std::vector<LinearRow>& rows,
                                       double pivotTolerance = 1e-12,
                                       const std::vector<int>* pivotPriority = nullptr);

// Whether `inequalities` can hold together with the equalities `sub` was built from. The rows
// reach only the free variables of their terms (x = T y + x0; `Trows` is T stored by rows) and
// every other free variable is unconstrained, so a QP over those few variables decides:
// microseconds for the rows of one triangle instead of a solve over the whole mesh.
bool feasibleWithEqualities(const AffineSubstitution& sub,
                            const Eigen::SparseMatrix<double, Eigen::RowMajor>& Trows,
                            const std::vector<LinearRow>& inequalities,
                            const QpOptions& options = {});

}  // namespace rmiq::solver
