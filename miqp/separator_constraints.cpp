// SPDX-License-Identifier: MIT
#include "miqp/separator_constraints.h"

#include <chrono>
#include <cmath>
#include <cstdio>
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

std::vector<Separator> separatorConstraints(const GridProblem& g, const solver::Vector& x,
                                            const std::vector<separate::ConePath>& paths) {
  std::vector<Separator> out;
  for (const separate::ConePath& p : paths) {
    const LinearVec2 b = g.pathExpression(p.endCorner, p.crossed);
    const Index wa = g.cornerWedge[p.startCorner];
    const Vec2 delta(param::rowValue(b.u, x) - x[g.u(wa)], param::rowValue(b.v, x) - x[g.v(wa)]);
    const int axis = std::fabs(delta.x()) >= std::fabs(delta.y()) ? 0 : 1;
    const double sign = delta[axis] >= 0 ? 1.0 : -1.0;
    Separator s;
    s.path = p;
    const solver::LinearRow& comp = axis == 0 ? b.u : b.v;
    for (auto [k, a] : comp.terms) s.row.terms.emplace_back(k, sign * a);
    s.row.terms.emplace_back(axis == 0 ? g.u(wa) : g.v(wa), -sign);
    s.row.rhs = 1.0;
    s.key = std::to_string(std::min(p.coneA, p.coneB)) + ":" +
            std::to_string(std::max(p.coneA, p.coneB)) + ":" +
            std::to_string(std::lround(p.length * 1e6));
    out.push_back(std::move(s));
  }
  return out;
}

SeparatorStage computeSeparators(const decimate::DecimatedMap& minus, const GridProblem& g,
                                 const SeparatorStageOptions& opt, const solver::QpOptions& qp) {
  SeparatorStage st;
  std::set<std::string> seen;
  size_t before = 0;  // rows of the earlier rounds
  ActiveFaces active;
  for (int round = 0; round <= opt.maxRounds; ++round) {
    const solver::QpResult r = solveRelaxation(g, st.rows, {}, qp, &active);
    if (r.status != solver::QpStatus::Optimal) {
      st.relaxationFeasible = false;
      st.rows.resize(before);  // the last round's separators made it infeasible: drop them
      st.pairs = static_cast<Index>(before);
      break;
    }
    if (round == opt.maxRounds) break;
    before = st.rows.size();
    st.rounds = round + 1;
    separate::SeparatorStats ss;
    const auto t0 = std::chrono::steady_clock::now();
    const auto paths = separate::closeConePairs(seamlessMesh(minus, g, r.x), opt.search, &ss);
    const double searchSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    bool added = false;
    Index newRows = 0;
    for (Separator& s : separatorConstraints(g, r.x, paths)) {
      if (!seen.insert(s.key).second) continue;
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
