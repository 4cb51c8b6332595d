// SPDX-License-Identifier: MIT
#include "miqp/branch_and_bound.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <tuple>

#include "param/relaxed.h"
#include "solver/elimination.h"

namespace rmiq::miqp {
namespace {

using Clock = std::chrono::steady_clock;
using Fixes = std::vector<std::pair<Index, double>>;
constexpr double kIntegral = 1e-7;  // a value this close to an integer counts as integral

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

bool feasible(const solver::QpResult& r) {
  return r.status == solver::QpStatus::Optimal ||
         (r.status == solver::QpStatus::IterationLimit && r.minInequalitySlack >= 0 && r.maxEqualityViolation < 1e-7);
}

// The candidate map of a solution whose integer variables are all integral: fix them exactly
// and solve once more (so cones and translations are exact integers), then the exact check.
struct Candidate {
  bool valid = false;
  solver::Vector x;
  double objective = 0;
};

Candidate finalize(const GridProblem& g, const std::vector<solver::LinearRow>& sep, Fixes fixes,
                   const solver::Vector& x, const solver::QpOptions& qp) {
  Candidate c;
  std::vector<char> fixed(g.numVariables(), 0);
  for (auto& [k, v] : fixes) fixed[k] = 1;
  for (size_t i = 0; i < g.integerVariables.size(); ++i) {
    const Index k = g.integerVariables[i];
    if (!fixed[k]) {
      fixes.emplace_back(k, std::round(x[k]));
    }
  }
  const solver::QpResult r = solveRelaxation(g, sep, fixes, qp);
  if (!feasible(r)) return c;
  c.x = r.x;
  for (Index k : g.integerVariables) c.x[k] = std::round(c.x[k]);  // exact (already within round-off)
  // Wedge values of cones follow exactly from the fixes through the elimination; the check
  // below decides validity on the corner coordinates actually written.
  const param::FlipCount flips = param::countFlips(g.cornerUV(c.x));
  c.valid = flips.faces.empty();
  c.objective = g.energy(c.x);
  return c;
}

// The equalities with `fixes` may determine an integer variable at a non-integer value (the
// translations obey relations such as (I + R) t = integer around cones, a parity condition):
// then no integer point exists below this node. Found exactly by the elimination.
bool integerConflict(const GridProblem& g, const Fixes& fixes) {
  std::vector<solver::LinearRow> rows = g.qp.equalities;
  for (auto [k, v] : fixes) rows.push_back({{{k, 1.0}}, v});
  const solver::AffineSubstitution sub = solver::eliminateEqualities(g.numVariables(), rows);
  if (!sub.consistent) return true;
  std::vector<char> free(g.numVariables(), 0);
  for (int c = 0; c < sub.T.outerSize(); ++c)
    for (solver::SparseMatrix::InnerIterator it(sub.T, c); it; ++it)
      if (it.value() != 0) free[it.row()] = 1;
  for (Index k : g.integerVariables)
    if (!free[k] && std::fabs(sub.x0[k] - std::round(sub.x0[k])) > 1e-6) return true;
  return false;
}

// Rounds the integer variables of x class by class (cones and feature vertices, iso-values,
// translations), closest to an integer first, each to the nearest integer that keeps the
// equalities free of non-integer implied values (else the next nearest), re-solving the
// relaxation with the inequalities after each class.
Candidate roundSequential(const GridProblem& g, const std::vector<solver::LinearRow>& sep, solver::Vector x,
                          const solver::QpOptions& qp) {
  Fixes fixes;
  std::vector<char> fixed(g.numVariables(), 0);
  for (int cls = 0; cls < 3; ++cls) {
    std::vector<std::pair<double, Index>> order;
    for (size_t i = 0; i < g.integerVariables.size(); ++i) {
      if (g.integerClass[i] != cls) continue;
      const double v = x[g.integerVariables[i]];
      order.emplace_back(std::fabs(v - std::round(v)), g.integerVariables[i]);
    }
    std::sort(order.begin(), order.end());
    // Fix the whole class at its rounded values; only where that implies a non-integer value
    // go variable by variable with the alternatives.
    Fixes trial = fixes;
    for (auto [d, k] : order) trial.emplace_back(k, std::round(x[k]));
    if (!integerConflict(g, trial)) {
      fixes = std::move(trial);
    } else {
      for (auto [d, k] : order) {
        const double v = x[k], nearV = std::round(v), farV = nearV > v ? nearV - 1 : nearV + 1;
        bool done = false;
        for (double c : {nearV, farV, 2 * nearV - farV, 2 * farV - nearV}) {
          fixes.emplace_back(k, c);
          if (!integerConflict(g, fixes)) {
            done = true;
            break;
          }
          fixes.pop_back();
        }
        if (!done) return {};
      }
    }
    const solver::QpResult r = solveRelaxation(g, sep, fixes, qp);
    if (!feasible(r)) return {};
    x = r.x;
  }
  return finalize(g, sep, fixes, x, qp);
}

struct Node {
  Fixes fixes;
  double parentBound = 0;
};

}  // namespace

solver::QpResult solveRelaxation(const GridProblem& g, const std::vector<solver::LinearRow>& separators,
                                 const Fixes& fixes, const solver::QpOptions& qp) {
  solver::QuadraticProblem p = g.qp;
  for (auto [k, v] : fixes) {
    solver::LinearRow row;
    row.terms = {{k, 1.0}};
    row.rhs = v;
    p.equalities.push_back(std::move(row));
  }
  p.inequalities = g.orientationRows;
  p.inequalities.insert(p.inequalities.end(), separators.begin(), separators.end());
  return solver::solveQp(p, qp);
}

namespace {

struct SearchResult {
  Candidate best;
  double bound = 0;       // lower bound on E4 at this scale
  double rootBound = 0;
  std::string stop = "optimal";
  bool rootFeasible = false;
  std::string message;
};

// Root relaxation, sequential rounding, then depth-first branch and bound within the budget.
SearchResult search(const GridProblem& g, const std::vector<solver::LinearRow>& sep, const MiqpOptions& opt,
                    Index nodeBudget, double timeBudget, MiqpStats& st, Clock::time_point tStart) {
  const Clock::time_point t0 = Clock::now();
  SearchResult out;
  const Index n = g.numVariables();
  const solver::QpResult root = solveRelaxation(g, sep, {}, opt.qp);
  ++st.nodes;
  if (!feasible(root)) {
    out.message = std::string("relaxation ") + solver::toString(root.status) + " " + root.message;
    out.stop = "infeasible";
    return out;
  }
  out.rootFeasible = true;
  out.rootBound = g.energy(root.x);
  Candidate& best = out.best;
  best = roundSequential(g, sep, root.x, opt.qp);
  if (best.valid) ++st.incumbents, st.firstIncumbentSeconds = secondsSince(tStart);
  std::vector<Node> stack{{{}, out.rootBound}};
  bool firstNode = true;
  const Index nodes0 = st.nodes;
  while (opt.search && !stack.empty()) {
    if (st.nodes - nodes0 >= nodeBudget) {
      out.stop = "node_limit";
      break;
    }
    if (secondsSince(t0) > timeBudget) {
      out.stop = "time_limit";
      break;
    }
    Node node = std::move(stack.back());
    stack.pop_back();
    const double cutoff = best.valid ? best.objective * (1 - opt.relativeGap) : std::numeric_limits<double>::infinity();
    if (node.parentBound >= cutoff) {
      ++st.prunedNodes;
      continue;
    }
    solver::QpResult r;
    if (firstNode) {
      r = root;
      firstNode = false;
    } else {
      if (integerConflict(g, node.fixes)) {
        ++st.infeasibleNodes;
        continue;
      }
      r = solveRelaxation(g, sep, node.fixes, opt.qp);
      ++st.nodes;
    }
    if (!feasible(r)) {
      ++st.infeasibleNodes;
      continue;
    }
    const double value = g.energy(r.x);
    if (value >= cutoff) {
      ++st.prunedNodes;
      continue;
    }
    // Branching variable: lowest class first, then the one closest to an integer; variables
    // that are integral already are fixed along with it (they stay where they are).
    std::vector<char> fixed(n, 0);
    for (auto& [k, v] : node.fixes) fixed[k] = 1;
    Fixes integral;
    std::vector<std::tuple<int, double, Index>> open;  // (class, distance to an integer, variable)
    for (size_t i = 0; i < g.integerVariables.size(); ++i) {
      const Index k = g.integerVariables[i];
      if (fixed[k]) continue;
      const double d = std::fabs(r.x[k] - std::round(r.x[k]));
      if (d <= kIntegral)
        integral.emplace_back(k, std::round(r.x[k]));
      else
        open.emplace_back(g.integerClass[i], d, k);
    }
    std::sort(open.begin(), open.end());
    if (open.empty()) {
      const Candidate cand = finalize(g, sep, node.fixes, r.x, opt.qp);
      ++st.nodes;
      if (cand.valid && (!best.valid || cand.objective < best.objective)) {
        best = cand;
        ++st.incumbents;
        if (st.firstIncumbentSeconds < 0) st.firstIncumbentSeconds = secondsSince(tStart);
      }
      continue;
    }
    // Children: the branching variable on its far and its near side, and first (a dive that
    // reaches the leaves in few solves) a batch of the closest variables of its class rounded
    // together; the batch child is a subset of the near child, so nothing is lost when it fails.
    const Index pick = std::get<2>(open.front());
    const double v = r.x[pick], nearV = std::round(v), farV = nearV > v ? nearV - 1 : nearV + 1;
    Node child{node.fixes, value};
    child.fixes.insert(child.fixes.end(), integral.begin(), integral.end());
    Node farChild = child, batchChild = child;
    farChild.fixes.emplace_back(pick, farV);
    child.fixes.emplace_back(pick, nearV);
    const size_t batch = std::max<size_t>(1, static_cast<size_t>(opt.batchFraction * open.size()));
    for (size_t i = 0; i < open.size() && i < batch; ++i) {
      const auto [c, d, k] = open[i];
      if (c != std::get<0>(open.front()) || d > opt.batchMaxDistance) break;
      batchChild.fixes.emplace_back(k, std::round(r.x[k]));
    }
    const bool useBatch = batchChild.fixes.size() > child.fixes.size();
    stack.push_back(std::move(farChild));
    stack.push_back(std::move(child));
    if (useBatch) stack.push_back(std::move(batchChild));
  }
  if (!opt.search) out.stop = "heuristic";
  double openBound = std::numeric_limits<double>::infinity();
  for (const Node& node : stack) openBound = std::min(openBound, node.parentBound);
  if (best.valid) {
    out.bound = std::max(out.rootBound, std::min(openBound, best.objective * (stack.empty() ? 1 - opt.relativeGap : 1)));
    out.bound = std::min(out.bound, best.objective);
  }
  return out;
}

}  // namespace

IntegerGridMap solveIntegerGridMap(const decimate::DecimatedMap& minus, const std::vector<solver::LinearRow>& sep,
                                   const MiqpOptions& opt) {
  const Clock::time_point t0 = Clock::now();
  IntegerGridMap out;
  MiqpStats& st = out.stats;
  st.separatorRows = static_cast<Index>(sep.size());
  // Scale 1 is the requested size; when it has no valid integer point within the budget,
  // the primal heuristic goes to s = 2^(k/2) (twice the quads per step) with a smaller budget.
  for (int k = 0; k <= 2 * opt.maxScaleDoublings; ++k) {
    GridProblemOptions po = opt.problem;
    po.scale = opt.problem.scale * std::pow(2.0, 0.5 * k);
    GridProblem g = buildGridProblem(minus, po);
    if (k == 0) {
      st.integerVariables = static_cast<Index>(g.integerVariables.size());
      st.orientationRows = static_cast<Index>(g.orientationRows.size());
    }
    const Index nodes = k == 0 ? opt.nodeLimit : opt.scaledNodeLimit;
    const double time = k == 0 ? opt.timeLimit : std::max(1.0, 0.25 * opt.timeLimit);
    SearchResult r = search(g, sep, opt, nodes, time, st, t0);
    if (k == 0) st.rootBound = r.rootBound;
    if (!r.best.valid) {
      if (k == 0) out.message = r.message;
      continue;
    }
    st.scaleSteps = k;
    st.stop = k == 0 ? r.stop : "heuristic";
    out.objective = r.best.objective;
    out.bound = r.bound;
    out.x = r.best.x;
    out.problem = std::move(g);
    out.valid = true;
    break;
  }
  if (out.valid) {
    out.cornerUV = out.problem.cornerUV(out.x);
    out.gap = out.objective > 0 ? std::max(0.0, (out.objective - out.bound) / out.objective) : 0;
  } else {
    out.message += (out.message.empty() ? "" : "; ") + std::string("no valid integer map up to scale 2^") +
                   std::to_string(opt.maxScaleDoublings);
  }
  st.seconds = secondsSince(t0);
  return out;
}

}  // namespace rmiq::miqp
