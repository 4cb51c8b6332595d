// SPDX-License-Identifier: MIT
#include "miqp/separator_constraints.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "param/orientation.h"

namespace rmiq::miqp {

separate::SeamlessMesh seamlessMesh(const decimate::DecimatedMap& minus, const GridProblem& g,
                                    const solver::Vector& x) {
  separate::SeamlessMesh s;
  s.faces = minus.mesh.mesh.faces;
  s.uv = g.cornerUV(x);
  s.opposite = minus.opposite;
  s.transition.resize(s.opposite.size());
  for (size_t h = 0; h < s.opposite.size(); ++h)
    s.transition[h] = g.transition(static_cast<Index>(h), x);
  s.cone =
      minus.singular;  // feature corners are snapped to integer points like cones (paper Sec. 3.4)
  return s;
}

namespace {

// One component of the difference b - a (a: the start wedge's variable) as a canonical
// string: terms sorted by variable, the sign chosen so that the first coefficient is positive
// (returned too).
std::pair<std::string, double> canonical(const solver::LinearRow& difference) {
  std::map<Index, double> terms;
  for (auto [k, a] : difference.terms) terms[k] += a;
  double sign = 0;
  std::string out;
  char buf[64];
  for (auto [k, a] : terms) {
    if (a == 0) continue;
    if (sign == 0) sign = a > 0 ? 1 : -1;
    std::snprintf(buf, sizeof buf, "%lld:%.12g,", static_cast<long long>(k), sign * a);
    out += buf;
  }
  std::snprintf(buf, sizeof buf, "=%.12g", sign * difference.rhs + 0.0);  // no "-0"
  return {out + buf, sign};
}

// A separator is identified by its pair and the homotopy class of its path, i.e. the
// difference vector as an expression in the variables (the same from either end up to a
// quarter turn and sign, hence the unordered pair of sign-normalised components, and
// unchanged when the map moves between rounds), and by the component it separates with its
// sign. A pair whose larger component changes between rounds so gets a row on both axes:
// diagonal neighbours then keep their order, which rounding needs (hand_lowres edge-rel 0.025
// is valid at scale 1 only so). A key with the path's length made the same pair "new" in
// every round instead (Input_wheel added 164-639 rows per round and never converged).
std::string separatorKey(const std::pair<std::string, double> (&component)[2], int axis,
                         double rowSign) {
  const std::string &ku = component[0].first, &kv = component[1].first;
  const double sign = rowSign * component[axis].second;
  return std::min(ku, kv) + "|" + std::max(ku, kv) + "#" + component[axis].first +
         (sign > 0 ? "+" : "-");
}

}  // namespace

std::vector<Separator> separatorConstraints(const GridProblem& g, const solver::Vector& x,
                                            const std::vector<separate::ConePath>& paths,
                                            double diagonalThreshold) {
  std::vector<Separator> out;
  for (const separate::ConePath& p : paths) {
    const LinearVec2 b = g.pathExpression(p.endCorner, p.crossed);
    const Index wa = g.cornerWedge[p.startCorner];
    // b - a per component: the terms of b, then a's variable
    solver::LinearRow difference[2] = {b.u, b.v};
    difference[0].terms.emplace_back(g.u(wa), -1.0);
    difference[1].terms.emplace_back(g.v(wa), -1.0);
    const Vec2 delta(param::rowValue(difference[0], x), param::rowValue(difference[1], x));
    const std::pair<std::string, double> component[2] = {canonical(difference[0]),
                                                         canonical(difference[1])};
    const int major = std::fabs(delta.x()) >= std::fabs(delta.y()) ? 0 : 1;
    for (int axis : {major, 1 - major}) {
      if (axis != major && !(std::fabs(delta[axis]) >= diagonalThreshold)) continue;
      const double sign = delta[axis] >= 0 ? 1.0 : -1.0;
      Separator s;
      s.path = p;
      for (auto [k, a] : difference[axis].terms) s.row.terms.emplace_back(k, sign * a);
      s.row.rhs = 1.0;
      s.key = separatorKey(component, axis, sign);
      out.push_back(std::move(s));
    }
  }
  return out;
}

std::optional<solver::LinearRow> gridLoopRow(const GridProblem& g, const solver::Vector& x,
                                             Index corner, const std::vector<Index>& crossed,
                                             double minUnits, std::string* key) {
  const LinearVec2 around = g.pathExpression(corner, crossed);
  const Index w = g.cornerWedge[corner];
  // The position after the loop minus before: a translation when the corner's own variables
  // cancel (no rotation along the loop).
  solver::LinearRow period[2] = {around.u, around.v};
  period[0].terms.emplace_back(g.u(w), -1.0);
  period[1].terms.emplace_back(g.v(w), -1.0);
  for (solver::LinearRow& row : period) {
    std::map<Index, double> sum;
    for (auto [k, a] : row.terms) sum[k] += a;
    row.terms.clear();
    for (auto [k, a] : sum)
      if (a != 0) {
        if (k < 2 * g.numWedges) return std::nullopt;  // a position variable: the loop rotates
        row.terms.emplace_back(k, a);
      }
  }
  const Vec2 value(param::rowValue(period[0], x), param::rowValue(period[1], x));
  const int axis = std::fabs(value.x()) >= std::fabs(value.y()) ? 0 : 1;
  if (!(std::fabs(value[axis]) >= 1)) return std::nullopt;
  const double sign = value[axis] > 0 ? 1.0 : -1.0;
  solver::LinearRow row;
  for (auto [k, a] : period[axis].terms) row.terms.emplace_back(k, sign * a);
  row.rhs = minUnits + sign * period[axis].rhs;
  if (key) *key = "loop:" + canonical(period[axis]).first;
  return row;
}

namespace {

Index singularCount(const decimate::DecimatedMap& minus) {
  Index n = 0;
  for (char c : minus.singular) n += c != 0;
  return n;
}

// The pairs round 0 may have: maxPairsPerSingular per singular vertex, at most maxPairs.
size_t pairBudget(const decimate::DecimatedMap& minus, const SeparatorStageOptions& opt) {
  return static_cast<size_t>(
      std::max(1.0, std::min(static_cast<double>(opt.maxPairs),
                             std::floor(opt.maxPairsPerSingular * singularCount(minus)))));
}

// The smallest s = 2^(k/2) at which at most maxPairsPerSingular * (singular vertices) (and at
// most maxPairs) of the
// paths stay shorter than the radius: the relaxation scales linearly with the problem's scale
// (the orientation epsilon too), so a path of length l at scale 1 has length s l at scale s.
double densityScale(const decimate::DecimatedMap& minus,
                    const std::vector<separate::ConePath>& paths,
                    const SeparatorStageOptions& opt) {
  const size_t budget = pairBudget(minus, opt);
  if (paths.size() <= budget) return 1;
  std::vector<double> length;
  for (const separate::ConePath& p : paths) length.push_back(p.length);
  std::nth_element(length.begin(), length.begin() + budget, length.end());
  // paths with s * length < radius must be at most `budget`: s >= radius / length[budget]
  const double need = opt.search.radius / std::max(length[budget], 1e-12);
  double s = 1;
  while (s < need * (1 - 1e-12) && s < 1e6) s *= std::sqrt(2.0);
  return s;
}

}  // namespace

SeparatorStage computeSeparators(const decimate::DecimatedMap& minus, const GridProblem& g,
                                 const SeparatorStageOptions& opt, const solver::QpOptions& qp) {
  SeparatorStage st;
  std::set<std::string> seen;
  size_t before = 0;  // rows of the earlier rounds
  ActiveFaces active;
  // The equalities are eliminated once for all rounds (Input_wheel edge-rel 0.05: the
  // elimination of its 6638 integer and 2 x 3888 free variables was part of every round).
  const ReducedGrid red(g, qp);
  std::vector<solver::LinearRow> reducedRows;  // st.rows in the reduced variables
  for (int round = 0; round <= opt.maxRounds; ++round) {
    // Without separators the minimum of E4 is M_- itself (E4 = 0 there, and it is
    // feasible; the anchors only translate components, which moves no difference the search
    // measures): no solve (Input_wheel edge-rel 0.05: two relaxations of about 15 s each, at
    // the requested scale and again at the start scale).
    solver::QpResult r;
    if (reducedRows.empty() && !g.e3) {
      r.status = solver::QpStatus::Optimal;
      r.x = g.domainX;
    } else {
      r = solveRelaxation(red, reducedRows, {}, qp, &active);
    }
    if (r.status != solver::QpStatus::Optimal) {
      st.relaxationFeasible = false;
      st.rows.resize(before);  // the last round's separators made it infeasible: drop them
      reducedRows.resize(before);
      st.pairs = static_cast<Index>(before);
      break;
    }
    if (round == opt.maxRounds) break;
    before = st.rows.size();
    st.rounds = round + 1;
    separate::SeparatorStats ss;
    const auto t0 = std::chrono::steady_clock::now();
    const separate::SeamlessMesh mesh = seamlessMesh(minus, g, r.x);
    std::vector<separate::ConePath> paths;
    bool quarterRadius = false;
    if (round == 0 && opt.quarterRadiusFirst) {
      // Too many pairs for the requested size show at a quarter of the radius already (all
      // pairs of Input_wheel edge-rel 0.1 with its sharp edges: 100310, 1.8 s). Then the
      // budget's shortest paths are all among them, so the scale is the same.
      separate::SeparatorOptions quarter = opt.search;
      quarter.radius /= 4;
      paths = separate::closeConePairs(mesh, quarter, &ss);
      quarterRadius = paths.size() > pairBudget(minus, opt);
      if (!quarterRadius) {
        ss = {};
        paths = separate::closeConePairs(mesh, opt.search, &ss);
      }
    } else {
      paths = separate::closeConePairs(mesh, opt.search, &ss);
    }
    const double searchSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (round == 0) {
      st.scale = densityScale(minus, paths, opt);
      if (st.scale > 1) {
        if (opt.log)
          opt.log("separators: " + std::to_string(paths.size()) + " close pairs" +
                  (quarterRadius ? " within a quarter of the radius" : "") + " for " +
                  std::to_string(singularCount(minus)) +
                  " singular vertices, too many for the requested size: scale " +
                  std::to_string(st.scale));
        return st;
      }
    }
    bool added = false;
    Index newRows = 0;
    for (Separator& s : separatorConstraints(g, r.x, paths, opt.diagonalThreshold)) {
      if (!seen.insert(s.key).second) continue;
      reducedRows.push_back(red.toReduced(s.row));
      st.rows.push_back(std::move(s.row));
      ++st.pairs, ++newRows;
      added = true;
    }
    if (opt.log) {
      Index coneCone = 0, featureFeature = 0;
      for (const separate::ConePath& p : paths) {
        const int cones = minus.cone[p.coneA] + minus.cone[p.coneB];
        coneCone += cones == 2, featureFeature += cones == 0;
      }
      opt.log("separators round " + std::to_string(round) + ": " + std::to_string(coneCone) +
              " paths between cones, " + std::to_string(featureFeature) +
              " between feature vertices, the rest mixed");
      char line[256];
      std::snprintf(line, sizeof line,
                    "separators round %d: %lld paths (%lld new), %lld faces unfolded, %lld cones "
                    "out of budget, %lld candidates, search %.2f s",
                    round, (long long)ss.paths, (long long)newRows, (long long)ss.facesUnfolded,
                    (long long)ss.budgetExhausted, (long long)ss.candidates, searchSeconds);
      opt.log(line);
    }
    if (!added) break;
  }
  return st;
}

}  // namespace rmiq::miqp
