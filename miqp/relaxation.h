// SPDX-License-Identifier: MIT
// The QP relaxation of (P2) that every branch-and-bound node, the rounding heuristic and the
// separator stage solve (paper Sec. 3.1, 3.4: E4, transitions, orientation constraints (4),
// separators, some integer variables fixed).
//
// The equalities of the problem (transitions, features, anchors) are the same for every node,
// so they are eliminated once (ReducedGrid: x = T y + x0, CoMISo-style) and a node only adds
// its fixes x_k = v as rows in y. Eliminating all equalities again at every node was 40 % of
// the search time on botijo.
#pragma once
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "miqp/grid_problem.h"
#include "solver/elimination.h"

namespace rmiq::miqp {

// The orientation constraints in force for the lazy relaxations of one search: the faces
// whose rows are included (grows as triangles flip; shared by all nodes).
struct ActiveFaces {
  std::vector<char> face;
  int maxRounds = 12;  // then every triangle is constrained
};

// A GridProblem with its equalities eliminated once. Holds a reference: `problem` must outlive it.
struct ReducedGrid {
  explicit ReducedGrid(const GridProblem& problem, const solver::QpOptions& qp = {});
  const GridProblem& problem;
  solver::AffineSubstitution sub;                      // x = T y + x0
  Eigen::SparseMatrix<double, Eigen::RowMajor> Trows;  // T by rows
  solver::SparseMatrix Q;                              // T' Q T
  solver::Vector c;                                    // T' (c + Q x0)
  double constant = 0;                                 // 1/2 x0' Q x0 + c' x0
  std::vector<solver::LinearRow> orientationRows;      // g.orientationRows in y
  // The integer variables to branch on and round: those the elimination left free. Pivots
  // are chosen among continuous variables first, then translations, iso-values, cones, so an
  // eliminated integer variable is an integer combination of free integer variables (with
  // unit pivots, integer coefficients): it is integral once they are. latticeExact is false
  // if some definition has a fractional coefficient or constant (a parity condition the
  // search must check with integerConflict).
  std::vector<Index> branchVariables;
  std::vector<int> branchClass;  // GridProblem::integerClass of each
  bool latticeExact = true;
  Index numReduced() const { return sub.numFree(); }
  // a x >= b  ->  (a T) y >= b - a x0
  solver::LinearRow toReduced(const solver::LinearRow& row) const;
  std::vector<solver::LinearRow> toReduced(const std::vector<solver::LinearRow>& rows) const;
  solver::Vector toFull(const solver::Vector& y) const { return sub.T * y + sub.x0; }
  // The fix x_k = v as a row in y; nothing if the equalities determine x_k (then
  // `contradicts` says whether they give another value).
  std::optional<solver::LinearRow> fixRow(Index k, double v, bool& contradicts) const;
};

using Fixes = std::vector<std::pair<Index, double>>;

// The QP relaxation with some variables fixed (x_k = value) at the problem's scale: all
// orientation constraints (active == nullptr) or lazily those of `active`. `separators` are
// rows in the reduced variables (ReducedGrid::toReduced, once per search).
class WarmStarts;

// The relaxation with the fixes: the separators (in the reduced variables) and the orientation
// rows of every triangle, or lazily of those that flip (`active`, kept for later solves).
// With `warm` (enabled), from the closest solved state of the search (miqp/warm_starts.h).
solver::QpResult solveRelaxation(const ReducedGrid& reduced,
                                 const std::vector<solver::LinearRow>& separators,
                                 const Fixes& fixes, const solver::QpOptions& qp,
                                 ActiveFaces* active = nullptr, WarmStarts* warm = nullptr);
// The same for a single solve, separators in the problem's variables (the equalities are
// eliminated for this call).
solver::QpResult solveRelaxation(const GridProblem& problem,
                                 const std::vector<solver::LinearRow>& separators,
                                 const Fixes& fixes, const solver::QpOptions& qp,
                                 ActiveFaces* active = nullptr);

// True if the equalities with `fixes` determine some integer variable at a non-integer value
// (the translations obey relations such as (I + R) t = integer around cones, a parity
// condition): then no integer point exists below this node.
bool integerConflict(const ReducedGrid& reduced, const Fixes& fixes);

// Rows (in the reduced variables, >= form) that the equalities with `fixes` determine
// completely and that fail (a rounding with any is infeasible): one count per set of rows,
// the fixes eliminated once for all of them; -1 if the fixes contradict the equalities.
std::vector<Index> violatedDeterminedRows(
    const ReducedGrid& reduced, const Fixes& fixes,
    const std::vector<const std::vector<solver::LinearRow>*>& rowSets);

}  // namespace rmiq::miqp
