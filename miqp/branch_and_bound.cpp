// SPDX-License-Identifier: MIT
#include "miqp/branch_and_bound.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <limits>
#include <optional>
#include <tuple>

#include "miqp/warm_starts.h"
#include "param/relaxed.h"
#include "solver/elimination.h"

namespace rmiq::miqp {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kIntegral = 1e-7;  // a value this close to an integer counts as integral

// The flags that stop a search early (its result is then never used): the caller's
// (MiqpOptions::cancel) and the ladder's for a scale run ahead on the second thread.
struct CancelFlags {
  const std::atomic<bool>* caller = nullptr;
  const std::atomic<bool>* ladder = nullptr;
  bool operator()() const { return (caller && caller->load()) || (ladder && ladder->load()); }
};

// Signed area of a per-corner parametrization (corners 3f, 3f+1, 3f+2 of face f).
double parametricArea(const std::vector<Vec2>& cornerUV) {
  double a = 0;
  for (size_t c = 0; c + 2 < cornerUV.size(); c += 3) {
    const Vec2 e1 = cornerUV[c + 1] - cornerUV[c], e2 = cornerUV[c + 2] - cornerUV[c];
    a += 0.5 * (e1.x() * e2.y() - e1.y() * e2.x());
  }
  return a;
}

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Round-off decides nothing: an integer variable within 1e-9 (relative) of a multiple of 1/4
// is that multiple, so ties (half-integers are common: (I - R90)^-1 = (I + R90) / 2) round and
// order the same way however the relaxation was solved. Warm and cold solves differ by about
// 1e-13, and without this face edge-rel 0.05 gave 322 quads one way and 598 the other.
void snapIntegers(const GridProblem& g, solver::Vector& x) {
  if (x.size() != g.numVariables()) return;
  for (Index k : g.integerVariables) {
    const double q = std::round(4 * x[k]) / 4;
    if (std::fabs(x[k] - q) <= 1e-9 * std::max(1.0, std::fabs(x[k]))) x[k] = q;
  }
}

// The distance of v to its rounding r, in steps of 1e-9: variables nearly as far from the
// lattice (symmetric parts of a mesh) are ties, ordered by index, not by round-off. The order
// of ties still decides much: by descending index fandisk edge-rel 0.1 gives 1672 quads
// (ascending: 112) and rolling_stage --layout 571 (ascending: 1812); drawing both and keeping
// the map of lower E4 was no better over the corpus (quads geometric mean 1.052 either way).
double roundingDistance(double v, double r) {
  return std::round(std::fabs(v - r) * 1e9) * 1e-9;
}

bool feasible(const solver::QpResult& r) {
  return r.status == solver::QpStatus::Optimal ||
         (r.status == solver::QpStatus::IterationLimit && r.minInequalitySlack >= 0 &&
          r.maxEqualityViolation < 1e-7);
}

// The candidate map of a solution whose integer variables are all integral: fix them exactly
// and solve once more (so cones and translations are exact integers), then the exact check.
struct Candidate {
  bool valid = false;
  solver::Vector x;
  double objective = 0;
};

Candidate finalize(const ReducedGrid& red, const std::vector<solver::LinearRow>& sep, Fixes fixes,
                   const solver::Vector& x, const solver::QpOptions& qp, ActiveFaces* active,
                   WarmStarts* warm) {
  const GridProblem& g = red.problem;
  Candidate c;
  std::vector<char> fixed(g.numVariables(), 0);
  for (auto& [k, v] : fixes) fixed[k] = 1;
  for (size_t i = 0; i < g.integerVariables.size(); ++i) {
    const Index k = g.integerVariables[i];
    if (!fixed[k]) {
      fixes.emplace_back(k, std::round(x[k]));
    }
  }
  const solver::QpResult r = solveRelaxation(red, sep, fixes, qp, active, warm);
  if (!feasible(r)) return c;
  c.x = r.x;
  for (Index k : g.integerVariables)
    c.x[k] = std::round(c.x[k]);  // exact (already within round-off)
  // Wedge values of cones follow exactly from the fixes through the elimination; the check
  // below decides validity on the corner coordinates actually written.
  const std::vector<Vec2> uv = g.cornerUV(c.x);
  c.valid = param::countFlips(uv).faces.empty() && g.keepsVertexAngles(uv);
  c.objective = g.energy(c.x);
  return c;
}

// When the rounding's fallbacks stop. Past `soft` (half the search's time budget) they go on
// while fewer than `minSolves` relaxations have been solved, but never past `hard`: where one
// relaxation costs more than the budget (Input_wheel edge-rel 0.025: a 7-15 s root for a 10 s
// limit, about 1 s per scale of the ladder), the fallbacks were out of time before their first
// solve, every scale failed on a few separators, and the result was 1.9M quads at scale 32.
// A count, unlike a time, does not shrink on a slower or busier machine.
struct RoundingBudget {
  Clock::time_point soft, hard;
  int minSolves = 0;
  int solves = 0;  // relaxations solved by the rounding so far
  CancelFlags cancel;
  bool late() const {
    if (cancel()) return true;
    const Clock::time_point now = Clock::now();
    return now > hard || (now > soft && solves >= minSolves);
  }
};

// Rounds the integer variables of x class by class (cones and feature vertices, iso-values,
// translations), closest to an integer first, each to the nearest multiple of `step` that keeps
// the equalities free of non-integer implied values (else the next nearest), re-solving the
// relaxation with the inequalities after each class. The cone positions and translations obey
// relations with coefficients such as (I - R90)^-1 = (I + R90) / 2, so rounding one at a time
// can leave a later variable implied at a half-integer; on the lattice 2Z (step 2) such
// relations only imply integers, at the price of moving the cones further. `sep`: the
// separators in the reduced variables (as everywhere in the search).
Candidate roundSequential(const ReducedGrid& red, const std::vector<solver::LinearRow>& sep,
                          solver::Vector x, const solver::QpOptions& qp, ActiveFaces* active,
                          const std::function<void(const std::string&)>& log, double step,
                          RoundingBudget& budget, WarmStarts* warm) {
  const GridProblem& g = red.problem;
  auto late = [&] { return budget.late(); };
  solver::QpOptions bounded = qp;  // no solve of the rounding runs past its hard deadline
  bounded.deadline = budget.hard;
  auto solve = [&](const std::vector<solver::LinearRow>& rows, const Fixes& f) {
    ++budget.solves;
    solver::QpResult r = solveRelaxation(red, rows, f, bounded, active, warm);
    snapIntegers(g, r.x);
    return r;
  };
  Fixes fixes;
  auto roundTo = [step](double v) { return step * std::round(v / step); };
  // Separators |delta| >= 1 are tight in the relaxation; rounding the integers in a row moves
  // it by up to step/2 times their coefficients, so a relaxation with that much more (a
  // margin) on the integers not fixed yet keeps every separator through the rounding. The
  // coefficients are those of the branch variables (the row in the reduced variables): the
  // implied integers move with them. A class is rounded all at once from the plain relaxation
  // first, then progressively, then both from the relaxation with margins (each a fallback): a
  // path across a few cut arcs has several such terms, and the margins can stretch the whole
  // map so far that rounding then breaks the orientation constraints of slivers (bunny
  // edge-rel 0.1: 4257 quads for about 93 asked with margins first, 141 plain first), while
  // elsewhere only the margins round at the requested size (fandisk 0.2: 66 quads at scale 1
  // with margins, 995 at scale 4 without).
  std::vector<char> isFixed(g.numVariables(), 0), isBranchY(red.numReduced(), 0);
  for (Index k : red.branchVariables) isBranchY[red.sub.freeOf[k]] = 1;
  auto withMargin = [&] {
    std::vector<char> fixedY(red.numReduced(), 0);
    for (Index k : red.branchVariables)
      if (isFixed[k]) fixedY[red.sub.freeOf[k]] = 1;
    std::vector<solver::LinearRow> rows = sep;
    for (solver::LinearRow& row : rows)
      for (auto [j, b] : row.terms)
        if (isBranchY[j] && !fixedY[j]) row.rhs += 0.5 * step * std::fabs(b);
    return rows;
  };
  for (int cls = 0; cls < 3; ++cls) {
    const Fixes beforeClass = fixes;
    const solver::Vector xBeforeClass = x;
    // The variables of the class, closest to the lattice first (at the point xs).
    auto orderAt = [&](const solver::Vector& xs) {
      std::vector<std::pair<double, Index>> order;
      for (size_t i = 0; i < red.branchVariables.size(); ++i) {
        if (red.branchClass[i] != cls) continue;
        const double v = xs[red.branchVariables[i]];
        order.emplace_back(roundingDistance(v, roundTo(v)), red.branchVariables[i]);
      }
      std::sort(order.begin(), order.end());  // ties by index
      return order;
    };
    const std::vector<std::pair<double, Index>> order = orderAt(x);
    auto restartClass = [&] {  // back to the fixes before this class
      fixes = beforeClass;
      for (const auto& [d, k] : order) isFixed[k] = 0;
    };
    // fixes = beforeClass + the class rounded at xs. Chunks are fixed at once; a chunk that
    // implies a non-integer value is redone variable by variable (one elimination per trial).
    // False if some variable has no nearby value that implies only integers.
    auto roundClassAt = [&](const solver::Vector& xs) {
      restartClass();
      const std::vector<std::pair<double, Index>> ord = orderAt(xs);
      for (size_t begin = 0; begin < ord.size(); begin += 32) {
        const size_t end = std::min(ord.size(), begin + 32);
        Fixes trial = fixes;
        for (size_t i = begin; i < end; ++i)
          trial.emplace_back(ord[i].second, roundTo(xs[ord[i].second]));
        if (!integerConflict(red, trial)) {
          fixes = std::move(trial);
          continue;
        }
        for (size_t i = begin; i < end; ++i) {
          const Index k = ord[i].second;
          const double v = xs[k], nearV = roundTo(v),
                       farV = nearV > v ? nearV - step : nearV + step;
          bool done = false;
          for (double c : {nearV, farV, 2 * nearV - farV, 2 * farV - nearV}) {
            fixes.emplace_back(k, c);
            if (!integerConflict(red, fixes)) {
              done = true;
              break;
            }
            fixes.pop_back();
          }
          if (!done) {
            if (log)
              log("round: class " + std::to_string(cls) + " variable " + std::to_string(k) +
                  ": every nearby value implies a non-integer (step " +
                  std::to_string(static_cast<int>(step)) + ")");
            return false;
          }
        }
      }
      for (auto [k, v] : fixes) isFixed[k] = 1;
      return true;
    };
    auto allAtOnce = [&](const solver::Vector& xs, bool margins) {
      if (!roundClassAt(xs)) return false;
      const std::vector<solver::LinearRow> rows = margins ? withMargin() : sep;
      // Rows the rounding determines completely and violates (a triangle of three rounded
      // singular vertices turned over, two of them on one grid point) make the relaxation
      // infeasible: no solve then (Input_wheel: hundreds of them, 10 s per solve).
      const std::vector<Index> bad =
          violatedDeterminedRows(red, fixes, {&red.orientationRows, &rows});
      const Index badOrientation = bad[0], badSeparators = bad[1];
      const bool determinedBad = badOrientation != 0 || badSeparators != 0;
      const solver::QpResult r = determinedBad ? solver::QpResult{} : solve(rows, fixes);
      if (log) {
        const std::string why = ": " + std::to_string(badOrientation) + " orientation rows and " +
                                std::to_string(badSeparators) +
                                " separators fixed by the rounding are violated";
        log("round: class " + std::to_string(cls) + " fixed (step " + std::to_string(step) +
            (margins ? ", with margins" : "") + "), relaxation " +
            (determinedBad ? "not solved" : solver::toString(r.status)) + (feasible(r) ? "" : why));
      }
      if (determinedBad || !feasible(r)) return false;
      x = r.x;
      return true;
    };
    if (allAtOnce(x, false)) continue;
    if (late()) {  // the fallbacks cost several relaxations each
      if (log) log("round: class " + std::to_string(cls) + ": out of time for the fallbacks");
      return {};
    }
    // The relaxation with margins for every integer not fixed yet (before this class).
    std::optional<solver::Vector> xMargin;
    auto solveWithMargins = [&] {
      if (sep.empty()) return false;
      restartClass();
      const solver::QpResult rm = solve(withMargin(), fixes);
      if (log)
        log("round: class " + std::to_string(cls) + ": separators with rounding margin, " +
            "relaxation " + solver::toString(rm.status));
      if (feasible(rm)) xMargin = rm.x;
      return xMargin.has_value();
    };
    // All at once failed: fix the class progressively, a chunk of the variables closest to the
    // lattice at a time with a re-solve after each, so the rest can make room. A chunk that
    // makes the relaxation infeasible is retried at a quarter of its size; a single variable
    // that cannot take its nearest value takes the other side, or the attempt fails. First
    // with the plain separators (every re-solve keeps them), then with rounding margins.
    auto progressive = [&](bool margins) {
      restartClass();
      x = margins ? *xMargin : xBeforeClass;
      std::vector<Index> open;
      for (const auto& [d, k] : order) open.push_back(k);
      double fraction = 0.25;
      int solves = 0;
      constexpr int kMaxSolves = 200;
      while (!open.empty()) {
        if (++solves > kMaxSolves || late()) return false;
        std::sort(open.begin(), open.end(), [&](Index a, Index b) {
          const double da = roundingDistance(x[a], roundTo(x[a])),
                       db = roundingDistance(x[b], roundTo(x[b]));
          return da < db || (da == db && a < b);
        });
        const size_t chunk =
            std::max<size_t>(1, static_cast<size_t>(std::ceil(fraction * open.size())));
        Fixes trial = fixes;
        for (size_t i = 0; i < chunk; ++i) trial.emplace_back(open[i], roundTo(x[open[i]]));
        auto attempt = [&](const Fixes& t) {
          if (integerConflict(red, t)) return false;
          for (size_t i = 0; i < chunk; ++i) isFixed[open[i]] = 1;
          const solver::QpResult rr = solve(margins ? withMargin() : sep, t);
          if (feasible(rr)) {
            x = rr.x;
            return true;
          }
          for (size_t i = 0; i < chunk; ++i) isFixed[open[i]] = 0;
          return false;
        };
        bool ok = attempt(trial);
        if (!ok && chunk == 1) {
          const double v = x[open[0]], nearV = trial.back().second;
          trial.back().second = nearV > v ? nearV - step : nearV + step;
          ++solves;
          if (!attempt(trial)) return false;
          ok = true;
        }
        if (!ok) {
          fraction /= 4;
          continue;
        }
        fixes = std::move(trial);
        open.erase(open.begin(), open.begin() + static_cast<std::ptrdiff_t>(chunk));
        fraction = std::min(0.25, 2 * fraction);
      }
      if (log)
        log("round: class " + std::to_string(cls) + " fixed progressively (" +
            (margins ? "with" : "without") + " margins, " + std::to_string(solves) +
            " relaxations)");
      return true;
    };
    // Progressive only on the unit lattice: the coarser lattices are the cheap fallbacks.
    const bool unit = step == 1.0 && !late();
    if (unit && progressive(false)) continue;
    if (late()) return {};  // progressive used the time up
    if (solveWithMargins() && allAtOnce(*xMargin, true)) continue;
    if (!unit || !xMargin || !progressive(true)) {
      if (log) log("round: class " + std::to_string(cls) + ": progressive rounding failed too");
      return {};
    }
  }
  return finalize(red, sep, fixes, x, qp, active, warm);
}

struct Node {
  Fixes fixes;
  double parentBound = 0;
};

}  // namespace

namespace {

struct SearchResult {
  Candidate best;
  double bound = 0;  // lower bound on E4 at this scale
  double rootBound = 0;
  std::string stop = "optimal";
  bool rootFeasible = false;
  std::string message;
};

// Root relaxation, sequential rounding, then depth-first branch and bound within the budget.
SearchResult search(const GridProblem& g, const std::vector<solver::LinearRow>& separators,
                    const MiqpOptions& opt, Index nodeBudget, double timeBudget, MiqpStats& st,
                    Clock::time_point tStart, CancelFlags cancel) {
  const Clock::time_point t0 = Clock::now();
  SearchResult out;
  const Index n = g.numVariables();
  ActiveFaces active;
  const ReducedGrid red(g, opt.qp);
  if (cancel()) {  // (its set-up is the longest step that cannot be stopped)
    out.stop = "cancelled";
    return out;
  }
  const std::vector<solver::LinearRow> sep = red.toReduced(separators);
  std::optional<WarmStarts> warmStarts;
  if (opt.maxWarmStartUnknowns > 0) warmStarts.emplace(red, opt.qp, opt.maxWarmStartUnknowns);
  WarmStarts* warm = warmStarts ? &*warmStarts : nullptr;
  struct CountWarmStarts {  // on every return
    const WarmStarts* warm;
    MiqpStats& st;
    ~CountWarmStarts() {
      if (!warm) return;
      st.warmStartRelaxations += warm->solves();
      st.warmStarted += warm->warmSolves();
    }
  } countWarmStarts{warm, st};
  if (opt.log)
    opt.log(std::to_string(red.branchVariables.size()) + " of " +
            std::to_string(g.integerVariables.size()) + " integer variables to branch on, " +
            (red.latticeExact ? "the others follow as integers" : "with parity conditions"));
  solver::QpResult root = solveRelaxation(red, sep, {}, opt.qp, &active, warm);
  snapIntegers(g, root.x);
  ++st.nodes;
  if (cancel()) {  // before the rounding, whose first steps do not look at it
    out.stop = "cancelled";
    return out;
  }
  if (!feasible(root)) {
    out.message = std::string("relaxation ") + solver::toString(root.status) + " " + root.message;
    out.stop = "infeasible";
    return out;
  }
  out.rootFeasible = true;
  out.rootBound = g.energy(root.x);
  Candidate& best = out.best;
  // The rounding's time: see RoundingBudget (at most timeLimit after the root).
  RoundingBudget budget;
  budget.soft = t0 + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(0.5 * timeBudget));
  budget.hard =
      std::max(budget.soft, Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                               std::chrono::duration<double>(opt.timeLimit)));
  budget.minSolves = opt.roundingMinRelaxations;
  budget.cancel = cancel;
  for (double step : {1.0, 2.0, 4.0}) {
    best = roundSequential(red, sep, root.x, opt.qp, &active, opt.log, step, budget, warm);
    if (best.valid) break;
  }
  if (opt.log) opt.log(std::string("rounding: ") + (best.valid ? "valid" : "no valid map"));
  if (best.valid) ++st.incumbents, st.firstIncumbentSeconds = secondsSince(tStart);
  std::vector<Node> stack{{{}, out.rootBound}};
  const Clock::time_point tSearch = Clock::now();  // after the rounding
  bool firstNode = true;
  const Index nodes0 = st.nodes;
  Index nodesAtIncumbent = st.nodes;
  while (opt.search && !stack.empty()) {
    if (st.nodes - nodes0 >= nodeBudget) {
      out.stop = "node_limit";
      break;
    }
    if (best.valid && st.nodes - nodesAtIncumbent >= opt.stallNodes) {
      out.stop = "stall";
      break;
    }
    if (!best.valid && (st.nodes - nodes0 >= opt.firstIncumbentNodes ||
                        secondsSince(tSearch) > opt.firstIncumbentTimeFraction * opt.timeLimit)) {
      out.stop = "no_incumbent";
      break;
    }
    if (secondsSince(t0) > timeBudget) {
      out.stop = "time_limit";
      break;
    }
    if (cancel()) {
      out.stop = "cancelled";
      break;
    }
    Node node = std::move(stack.back());
    stack.pop_back();
    const double cutoff = best.valid ? best.objective * (1 - opt.relativeGap)
                                     : std::numeric_limits<double>::infinity();
    if (node.parentBound >= cutoff) {
      ++st.prunedNodes;
      continue;
    }
    solver::QpResult r;
    if (firstNode) {
      r = root;
      firstNode = false;
    } else {
      if (integerConflict(red, node.fixes)) {
        ++st.infeasibleNodes;
        continue;
      }
      r = solveRelaxation(red, sep, node.fixes, opt.qp, &active, warm);
      snapIntegers(g, r.x);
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
    for (size_t i = 0; i < red.branchVariables.size(); ++i) {
      const Index k = red.branchVariables[i];
      if (fixed[k]) continue;
      const double d = roundingDistance(r.x[k], std::round(r.x[k]));
      if (d <= kIntegral)
        integral.emplace_back(k, std::round(r.x[k]));
      else
        open.emplace_back(red.branchClass[i], d, k);
    }
    std::sort(open.begin(), open.end());
    if (open.empty()) {
      const Candidate cand = finalize(red, sep, node.fixes, r.x, opt.qp, &active, warm);
      ++st.nodes;
      if (cand.valid && (!best.valid || cand.objective < best.objective)) {
        best = cand;
        ++st.incumbents;
        nodesAtIncumbent = st.nodes;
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
    out.bound =
        std::max(out.rootBound,
                 std::min(openBound, best.objective * (stack.empty() ? 1 - opt.relativeGap : 1)));
    out.bound =
        std::max(0.0, std::min(out.bound, best.objective));  // E4 >= 0; round-off can dip below
  }
  return out;
}

}  // namespace

IntegerGridMap solveIntegerGridMap(const decimate::DecimatedMap& minus,
                                   const std::vector<solver::LinearRow>& sep,
                                   const MiqpOptions& opt) {
  const Clock::time_point t0 = Clock::now();
  IntegerGridMap out;
  MiqpStats& st = out.stats;
  st.separatorRows = static_cast<Index>(sep.size());
  // Scale 1 is the requested size; when it has no valid integer point within the budget,
  // the primal heuristic goes to s = 2^(k/2) (twice the quads per step) with a smaller budget.
  const double area = parametricArea(minus.mesh.uv);  // of M_- at scale 1: about the quads
  // The ladder: s = 2^(k/2). After scale 1 it doubles (k += 2) until a valid map, then tries
  // the half step below that (k - 1) once: at most two more attempts than a sqrt 2 ladder
  // that would stop at the same scale, and half the attempts on the way up. Past 3 x the time
  // limit the attempts are rounding only (no search, no progressive rounding): the heuristic
  // keeps climbing instead of giving up, since for s large enough rounding is valid.
  struct Found {
    GridProblem problem;
    SearchResult result;
    int k = 0;
    double area = 0;       // parametric area of the map: its number of quads
    bool ownRows = false;  // found with the scale's own separators (MiqpOptions::separatorsAt)
  };
  auto scaleOf = [&](int k) { return opt.problem.scale * std::pow(2.0, 0.5 * k); };
  // One attempt at scale 2^(k/2), without touching shared state (it may run on the second
  // thread): its statistics and log lines are merged when the ladder takes its result.
  struct Attempt {
    std::optional<Found> found;  // the problem and its search (a valid map or not)
    bool valid() const { return found && found->result.best.valid; }
    MiqpStats stats;
    std::vector<std::string> log;
    std::string message;
    double rootBound = 0;
    std::string stop;
    Index integerVariables = 0, orientationRows = 0;
    bool cheap = false;
    bool complete = true;  // false: cancelled on the second thread (its result is not used)
  };
  auto logTo = [&](Attempt& a) {
    MiqpOptions o = opt;
    if (opt.log) o.log = [&a](const std::string& line) { a.log.push_back(line); };
    return o;
  };
  auto areaOf = [](const GridProblem& g, const SearchResult& r) {
    return r.best.valid ? parametricArea(g.cornerUV(r.best.x))
                        : std::numeric_limits<double>::infinity();
  };
  auto settle = [](Attempt& a) {
    a.rootBound = a.found->result.rootBound;
    a.message = a.found->result.message;
    a.stop = a.found->result.stop;
  };
  auto budgetOf = [&](int k, bool cheap) {
    const Index nodes = k == 0 ? opt.nodeLimit : cheap ? 0 : opt.scaledNodeLimit;
    const double time = k == 0 ? opt.timeLimit : cheap ? 0.0 : std::max(1.0, 0.1 * opt.timeLimit);
    return std::pair(nodes, time);
  };
  const CancelFlags cancelled{opt.cancel};  // the caller's flag alone
  // Its first part, with the separators of the starting scale.
  auto run = [&](int k, bool cheap, CancelFlags cancel) {
    Attempt a;
    a.cheap = cheap;
    const MiqpOptions o = logTo(a);
    GridProblemOptions po = opt.problem;
    po.scale = scaleOf(k);
    a.found = Found{buildGridProblem(minus, po), {}, k};
    Found& f = *a.found;
    a.integerVariables = static_cast<Index>(f.problem.integerVariables.size());
    a.orientationRows = static_cast<Index>(f.problem.orientationRows.size());
    const auto [nodes, time] = budgetOf(k, cheap);
    f.result = search(f.problem, sep, o, nodes, time, a.stats, t0, cancel);
    f.area = areaOf(f.problem, f.result);
    settle(a);
    return a;
  };
  // Its second part: no valid map, or a poor one (see poorAreaRatio), with them: again with the
  // scale's own separators (MiqpOptions::separatorsAt), the rounding and its fallbacks, and
  // after a poor map a search with the scale's node budget (the rounding alone can be poor
  // where the search is not: face edge-rel 0.2 at scale 2, 1876 quads by the rounding, 148
  // after the search); the map of less area is kept.
  // The ladder runs it when it takes the attempt (not ahead on the second thread, where a
  // separator stage could not be cancelled once scale 1 succeeds).
  auto ownSeparators = [&](Attempt& a) {
    Found& f = *a.found;
    const double s = f.problem.scale;
    if (!opt.separatorsAt || !(f.area > opt.poorAreaRatio * s * s * area)) return;
    if (cancelled()) return;  // (its separator stage cannot be stopped)
    const std::optional<std::vector<solver::LinearRow>> own = opt.separatorsAt(s);
    if (!own) return;
    // Its fallbacks stop at half the budget, without a minimum number of relaxations (with
    // 64, plane_holes edge-rel 0.05 at 0.1-0.3 s per relaxation: 13 -> 30 s, the same map).
    MiqpOptions o = logTo(a);
    o.roundingMinRelaxations = 0;
    if (o.log)
      o.log(std::string(f.result.best.valid ? "a poor" : "no valid") +
            " map with the starting scale's separators: " +
            (f.result.best.valid ? "searching" : "rounding") + " again with the " +
            std::to_string(own->size()) + " of this scale");
    ++a.stats.ownSeparatorRetries;
    // Nodes only after a poor map: without any map the search rarely finds a first one that
    // the rounding and its fallbacks did not, and takes the scale's time (plane_holes 0.1:
    // 20.7 s with nodes there, 19.0 s without, the same 27793 quads).
    const auto [nodes, time] = budgetOf(f.k, a.cheap);
    SearchResult again =
        search(f.problem, *own, o, f.result.best.valid ? nodes : 0, time, a.stats, t0, cancelled);
    const double againArea = areaOf(f.problem, again);
    if (againArea < f.area || (!f.result.best.valid && !f.result.rootFeasible)) {
      f.result = std::move(again);
      f.area = againArea;
      f.ownRows = true;
      settle(a);
    }
  };
  // The ladder's next steps after scale 1 are scale 2 and then 1.41 (when scale 1 has no valid
  // map or a poor one): on a small M_- the second core runs them while scale 1 searches. The
  // attempts end on their node budgets on such small problems (searches that stop on time are
  // machine-dependent either way), so the result is the sequential ladder's. Once the ladder moves
  // past them, what is left of them is cancelled; a cancelled attempt is never used.
  std::atomic<bool> cancelAhead{false};
  std::promise<Attempt> promise2;
  std::promise<std::optional<Attempt>> promise1;  // nothing when scale 2 had no valid map
  std::future<Attempt> ahead2;
  std::future<std::optional<Attempt>> ahead1;
  std::future<void> worker;
  auto merge = [&](int k, Attempt a) -> std::optional<Found> {
    if (opt.log)
      for (const std::string& line : a.log) opt.log(line);
    st.nodes += a.stats.nodes;
    st.infeasibleNodes += a.stats.infeasibleNodes;
    st.prunedNodes += a.stats.prunedNodes;
    st.incumbents += a.stats.incumbents;
    st.ownSeparatorRetries += a.stats.ownSeparatorRetries;
    st.warmStartRelaxations += a.stats.warmStartRelaxations;
    st.warmStarted += a.stats.warmStarted;
    if (st.firstIncumbentSeconds < 0) st.firstIncumbentSeconds = a.stats.firstIncumbentSeconds;
    if (opt.log) {
      char line[200];
      std::snprintf(line, sizeof line, "scale %.3g: %s, %s, %.2f s, %d nodes so far%s", scaleOf(k),
                    a.stop.c_str(), a.valid() ? "valid" : "no valid map", secondsSince(t0),
                    static_cast<int>(st.nodes), a.cheap ? " (rounding only)" : "");
      opt.log(line);
    }
    if (k == 0) {
      st.integerVariables = a.integerVariables;
      st.orientationRows = a.orientationRows;
      st.rootBound = a.rootBound;
      if (!a.valid()) out.message = a.message;
    }
    if (!a.valid()) return std::nullopt;
    return std::move(a.found);
  };
  auto attempt = [&](int k, bool cheap) -> std::optional<Found> {
    std::optional<Attempt> a;
    if (k == 2 && ahead2.valid()) a = ahead2.get();
    if (k == 1 && ahead1.valid()) a = ahead1.get();
    if (k > 2) cancelAhead = true;  // the ladder never comes back to 1 or 2
    Attempt taken = a && a->complete && !cheap ? std::move(*a) : run(k, cheap, cancelled);
    ownSeparators(taken);
    return merge(k, std::move(taken));
  };
  auto overLimit = [&](int k) { return scaleOf(k) > opt.maxScale * (1 + 1e-9); };
  auto tooLarge = [&](int k) {
    return area * scaleOf(k) * scaleOf(k) > opt.maxQuads || overLimit(k);
  };
  // Set before `worker` is destroyed (which waits for its thread): a result no longer needed
  // stops its search early.
  struct CancelOnExit {
    std::atomic<bool>& flag;
    ~CancelOnExit() { flag = true; }
  } cancelOnExit{cancelAhead};
  if (opt.parallelLadder && minus.numVertices() <= opt.parallelLadderMaxVertices && !tooLarge(2)) {
    ahead2 = promise2.get_future();
    ahead1 = promise1.get_future();
    worker = std::async(std::launch::async, [&] {
      bool second = false;
      try {
        Attempt a2 = run(2, false, {opt.cancel, &cancelAhead});
        a2.complete = !cancelAhead;
        const bool need1 = a2.valid() && a2.complete;
        promise2.set_value(std::move(a2));
        second = true;
        std::optional<Attempt> a1;
        if (need1) {
          a1 = run(1, false, {opt.cancel, &cancelAhead});
          a1->complete = !cancelAhead;
        }
        promise1.set_value(std::move(a1));
      } catch (...) {  // the ladder rethrows it if it asks for that attempt
        if (second) {
          promise1.set_exception(std::current_exception());
        } else {
          promise2.set_exception(std::current_exception());
          promise1.set_value(std::nullopt);
        }
      }
    });
  }
  auto poor = [&](const Found& f) {
    return f.area > opt.poorAreaRatio * scaleOf(f.k) * scaleOf(f.k) * area;
  };
  std::optional<Found> found;
  int top = 0;  // the largest k attempted
  for (int k = 0; k <= 2 * opt.maxScaleDoublings && !found && !cancelled(); k += 2) {
    if (tooLarge(k)) {
      // The half step below may still be inside the limit (start 2.83, limit 4: k = 1).
      if (k - 1 > top && !tooLarge(k - 1)) {
        found = attempt(k - 1, false);
        top = k - 1;
        if (found) break;
      }
      out.message +=
          (out.message.empty() ? "" : "; ") +
          (overLimit(k) ? "no valid map up to the scale limit " + std::to_string(opt.maxScale)
                        : std::string("a valid map would need more than ") +
                              std::to_string(static_cast<long>(opt.maxQuads)) + " quads (scale " +
                              std::to_string(scaleOf(k)) + ")");
      out.stats.scaleLimitReached = overLimit(k);
      break;
    }
    found = attempt(k, k > 0 && secondsSince(t0) > 3 * opt.timeLimit);
    top = k;
    // One half step back down (k - 2 failed), while time is left; a poor map there is kept
    // only if it still has less area (rolling_stage --layout: 136000 at 2 against 571 quads
    // at 2.83, from where the poor map's ladder climbed to 1357 at 5.66).
    if (found && k > 0 && secondsSince(t0) <= 3 * opt.timeLimit && !cancelled())
      if (std::optional<Found> lower = attempt(k - 1, false))
        if (!poor(*lower) || lower->area < found->area) found = std::move(lower);
  }
  // A poor incumbent (far more quads than its scale asks for): larger scales, while time is
  // left, until one is not poor; the least area is kept.
  for (int step = 0; found && !cancelled() && poor(*found) && step < opt.poorIncumbentSteps &&
                     secondsSince(t0) <= 3 * opt.timeLimit && !tooLarge(top + 2);
       ++step) {
    top += 2;
    std::optional<Found> next = attempt(top, false);
    if (!next) continue;
    if (opt.log) {
      char line[160];
      std::snprintf(line, sizeof line, "poor incumbent: area %.4g at k=%d, %.4g at k=%d",
                    found->area, found->k, next->area, next->k);
      opt.log(line);
    }
    if (next->area >= found->area) continue;
    const int below = found->k;
    found = std::move(next);
    // The half step below, as on the way up (hand_lowres edge-rel 0.05: poor at scale 1,
    // nothing at 2, 3307 quads at 4 and 1750 at 2.83).
    if (top - 1 > below && secondsSince(t0) <= 3 * opt.timeLimit)
      if (std::optional<Found> lower = attempt(top - 1, false))
        if (lower->area < found->area) found = std::move(lower);
  }
  if (found) {
    st.scaleSteps = found->k;
    st.ownSeparators = found->ownRows;
    st.stop = found->k == 0 ? found->result.stop : "heuristic";
    out.objective = found->result.best.objective;
    out.bound = found->result.bound;
    out.x = found->result.best.x;
    out.problem = std::move(found->problem);
    out.valid = true;
  }
  if (out.valid) {
    out.cornerUV = out.problem.cornerUV(out.x);
    out.gap = out.objective > 0 ? std::max(0.0, (out.objective - out.bound) / out.objective) : 0;
  } else if (out.message.empty()) {
    out.message = "no valid integer map up to scale 2^" + std::to_string(opt.maxScaleDoublings);
  }
  st.seconds = secondsSince(t0);
  return out;
}

}  // namespace rmiq::miqp
