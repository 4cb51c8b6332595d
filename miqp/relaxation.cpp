// SPDX-License-Identifier: MIT
#include "miqp/relaxation.h"

#include <cmath>
#include <map>
#include <optional>

#include "miqp/warm_starts.h"
#include "param/relaxed.h"

namespace rmiq::miqp {
namespace {

solver::QpResult infeasible(const std::string& why) {
  solver::QpResult r;
  r.status = solver::QpStatus::Infeasible;
  r.message = why;
  return r;
}

// The fixes as rows in y; false if a fix contradicts a variable the equalities determine.
bool reducedFixes(const ReducedGrid& red, const Fixes& fixes,
                  std::vector<solver::LinearRow>& rows) {
  for (auto [k, v] : fixes) {
    bool contradicts = false;
    if (std::optional<solver::LinearRow> row = red.fixRow(k, v, contradicts))
      rows.push_back(std::move(*row));
    else if (contradicts)
      return false;
  }
  return true;
}

// After the fixes are eliminated too (y = T2 z + y0, T2 by rows): the value of sum a_j y_j +
// constant if the fixes determine it, else nothing.
std::optional<double> determinedValue(const std::vector<std::pair<Index, double>>& terms,
                                      double constant, const solver::AffineSubstitution& fixed,
                                      const Eigen::SparseMatrix<double, Eigen::RowMajor>& T2) {
  std::map<Index, double> free;
  double value = constant;
  for (auto [j, a] : terms) {
    value += a * fixed.x0[j];
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(T2, j); it; ++it)
      free[it.col()] += a * it.value();
  }
  for (auto [l, a] : free)
    if (std::fabs(a) > 1e-12) return std::nullopt;
  return value;
}

}  // namespace

ReducedGrid::ReducedGrid(const GridProblem& g, const solver::QpOptions& qp) : problem(g) {
  constexpr int kPriority[3] = {3, 2, 1};  // class 0 cones, 1 iso-values, 2 translations
  std::vector<int> priority(g.numVariables(), 0);
  for (size_t i = 0; i < g.integerVariables.size(); ++i)
    priority[g.integerVariables[i]] = kPriority[g.integerClass[i]];
  sub =
      solver::eliminateEqualities(g.numVariables(), g.qp.equalities, qp.pivotTolerance, &priority);
  if (!sub.consistent) return;
  Trows = sub.T;
  std::vector<char> freeInteger(sub.numFree(), 0);
  for (size_t i = 0; i < g.integerVariables.size(); ++i) {
    const Index k = g.integerVariables[i];
    if (sub.freeOf[k] == kInvalid) continue;
    freeInteger[sub.freeOf[k]] = 1;
    branchVariables.push_back(k);
    branchClass.push_back(g.integerClass[i]);
  }
  auto integral = [](double v) {
    return std::fabs(v - std::round(v)) <= 1e-9 * std::max(1.0, std::fabs(v));
  };
  for (Index k : g.integerVariables) {
    if (sub.freeOf[k] != kInvalid) continue;
    bool exact = integral(sub.x0[k]);
    for (decltype(Trows)::InnerIterator it(Trows, k); it && exact; ++it)
      exact = freeInteger[it.col()] && integral(it.value());
    latticeExact &= exact;
  }
  const solver::SparseMatrix Tt = sub.T.transpose();
  Q = (Tt * g.qp.Q * sub.T).pruned();
  const solver::Vector Qx0 = g.qp.Q * sub.x0;
  c = Tt * (g.qp.c + Qx0);
  constant = 0.5 * sub.x0.dot(Qx0) + g.qp.c.dot(sub.x0);
  orientationRows.reserve(g.orientationRows.size());
  for (const solver::LinearRow& row : g.orientationRows) orientationRows.push_back(toReduced(row));
}

std::vector<solver::LinearRow> ReducedGrid::toReduced(
    const std::vector<solver::LinearRow>& rows) const {
  std::vector<solver::LinearRow> out;
  out.reserve(rows.size());
  for (const solver::LinearRow& row : rows) out.push_back(toReduced(row));
  return out;
}

std::optional<solver::LinearRow> ReducedGrid::fixRow(Index k, double v, bool& contradicts) const {
  solver::LinearRow row;
  for (decltype(Trows)::InnerIterator it(Trows, k); it; ++it)
    if (it.value() != 0) row.terms.emplace_back(static_cast<Index>(it.col()), it.value());
  row.rhs = v - sub.x0[k];
  contradicts = false;
  if (!row.terms.empty()) return row;
  contradicts = std::fabs(row.rhs) > 1e-9 * std::max(1.0, std::fabs(v));
  return std::nullopt;
}

solver::LinearRow ReducedGrid::toReduced(const solver::LinearRow& row) const {
  std::map<Index, double> terms;
  double rhs = row.rhs;
  for (auto [k, a] : row.terms) {
    rhs -= a * sub.x0[k];
    for (decltype(Trows)::InnerIterator it(Trows, k); it; ++it)
      terms[static_cast<Index>(it.col())] += a * it.value();
  }
  solver::LinearRow out;
  out.rhs = rhs;
  for (auto [j, a] : terms)
    if (a != 0) out.terms.emplace_back(j, a);
  return out;
}

solver::QpResult solveRelaxation(const ReducedGrid& red,
                                 const std::vector<solver::LinearRow>& separators,
                                 const Fixes& fixes, const solver::QpOptions& qp,
                                 ActiveFaces* active, WarmStarts* warm) {
  const GridProblem& g = red.problem;
  if (!red.sub.consistent) return infeasible("the equalities contradict each other");
  if (warm && !warm->enabled()) warm = nullptr;
  std::vector<solver::LinearRow> fixRows;
  if (!reducedFixes(red, fixes, fixRows)) return infeasible("a fix contradicts the equalities");
  // The cold problem (a copy of the reduced Hessian) only for the cold path: a warm solve does
  // not read it.
  auto coldProblem = [&] {
    solver::QuadraticProblem p;
    p.Q = red.Q;
    p.c = red.c;
    p.equalities = fixRows;
    return p;
  };
  const Index F = static_cast<Index>(g.orientationFaceStart.size()) - 1;
  auto rowsOf = [&](const std::vector<char>& on) {
    std::vector<solver::LinearRow> rows = separators;
    for (Index f = 0; f < F; ++f)
      if (on[f])
        rows.insert(rows.end(), red.orientationRows.begin() + g.orientationFaceStart[f],
                    red.orientationRows.begin() + g.orientationFaceStart[f + 1]);
    return rows;
  };
  auto toFull = [&](solver::QpResult r) {
    if (r.x.size() == red.numReduced()) r.x = red.toFull(r.x);
    r.objective += red.constant;
    return r;
  };
  // A warm start that fails numerically is solved again cold.
  bool fromWarm = false;
  auto warmOr = [&](const std::vector<char>* faces, auto&& cold) {
    if (warm) {
      solver::QpResult r = warm->solve(separators, fixes, faces);
      fromWarm = r.status != solver::QpStatus::NumericalFailure;
      if (fromWarm) return r;
    }
    return cold();
  };
  if (!active)
    return warmOr(nullptr, [&] {
      solver::QuadraticProblem p = coldProblem();
      p.inequalities = rowsOf(std::vector<char>(F, 1));
      return toFull(solver::solveQp(p, qp));
    });
  // Lazy (paper Sec. 3.4): the constraints of the triangles that flipped are added and kept
  // for later solves; a triangle whose constraints hold cannot flip, so this ends with a
  // valid configuration, an infeasible subset (then the full set is infeasible too), or after
  // maxRounds with every triangle constrained.
  if (static_cast<Index>(active->face.size()) != F) active->face.assign(F, 0);
  std::optional<solver::QpSession> session;  // the cold path: built on first use
  solver::QpResult r;
  bool forceAll = false;
  for (int round = 0;; ++round) {
    const bool all = forceAll || round >= active->maxRounds;
    r = warmOr(all ? nullptr : &active->face, [&] {
      if (!session) session.emplace(coldProblem(), qp);
      return toFull(session->solve(rowsOf(all ? std::vector<char>(F, 1) : active->face)));
    });
    if (!(r.status == solver::QpStatus::Optimal ||
          (r.status == solver::QpStatus::IterationLimit && r.minInequalitySlack >= 0))) {
      // A subset of the constraints cannot be infeasible when the whole set is not, but the
      // interior point can misjudge a degenerate subset: the whole set decides. The active
      // set's infeasibility is a Farkas certificate on the subset: it holds for the whole.
      if (all || (fromWarm && r.status == solver::QpStatus::Infeasible)) return r;
      forceAll = true;
      continue;
    }
    const param::FlipCount flips = param::countFlips(g.cornerUV(r.x));
    bool added = false;
    for (Index f : flips.faces)
      if (!active->face[f]) active->face[f] = 1, added = true;
    if (flips.faces.empty() || all) return r;
    if (!added) {  // constrained triangles flipped only by round-off: constrain every triangle
      forceAll = true;
      continue;
    }
  }
}

solver::QpResult solveRelaxation(const GridProblem& g,
                                 const std::vector<solver::LinearRow>& separators,
                                 const Fixes& fixes, const solver::QpOptions& qp,
                                 ActiveFaces* active) {
  const ReducedGrid red(g, qp);
  return solveRelaxation(red, red.toReduced(separators), fixes, qp, active);
}

bool integerConflict(const ReducedGrid& red, const Fixes& fixes) {
  if (!red.sub.consistent) return true;
  if (red.latticeExact) {  // integral fixes of branch variables imply integers everywhere
    bool onBranchVariables = true;
    for (auto [k, v] : fixes)
      onBranchVariables &= red.sub.freeOf[k] != kInvalid && v == std::round(v);
    if (onBranchVariables) return false;
  }
  std::vector<solver::LinearRow> rows;
  if (!reducedFixes(red, fixes, rows)) return true;
  const Index m = red.numReduced();
  const solver::AffineSubstitution sub = solver::eliminateEqualities(m, rows);
  if (!sub.consistent) return true;
  // x_k = T_k y + x0_k
  const Eigen::SparseMatrix<double, Eigen::RowMajor> T2 = sub.T;
  for (Index k : red.problem.integerVariables) {
    std::vector<std::pair<Index, double>> terms;
    for (decltype(red.Trows)::InnerIterator it(red.Trows, k); it; ++it)
      terms.emplace_back(static_cast<Index>(it.col()), it.value());
    const std::optional<double> value = determinedValue(terms, red.sub.x0[k], sub, T2);
    if (value && std::fabs(*value - std::round(*value)) > 1e-6) return true;
  }
  return false;
}

std::vector<Index> violatedDeterminedRows(
    const ReducedGrid& red, const Fixes& fixes,
    const std::vector<const std::vector<solver::LinearRow>*>& rowSets) {
  std::vector<Index> violated(rowSets.size(), -1);
  std::vector<solver::LinearRow> fixRows;
  if (!reducedFixes(red, fixes, fixRows)) return violated;
  const solver::AffineSubstitution sub = solver::eliminateEqualities(red.numReduced(), fixRows);
  if (!sub.consistent) return violated;
  const Eigen::SparseMatrix<double, Eigen::RowMajor> T2 = sub.T;
  for (size_t i = 0; i < rowSets.size(); ++i) {
    violated[i] = 0;
    for (const solver::LinearRow& row : *rowSets[i]) {
      const std::optional<double> value = determinedValue(row.terms, 0.0, sub, T2);
      violated[i] += value && *value < row.rhs - 1e-9;
    }
  }
  return violated;
}

}  // namespace rmiq::miqp
