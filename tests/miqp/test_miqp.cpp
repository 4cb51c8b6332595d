// SPDX-License-Identifier: MIT
// Stage 6: the integer problem (P2) on the decimated map M_- (paper Sec. 3.1, 3.4).
//  - buildGridProblem: M_- itself (domainX) satisfies every equality except the rounded
//    anchors, has E4 = 0, strictly satisfies every orientation row (4) and does not flip.
//  - solveIntegerGridMap: the result is an integer-grid map: integer variables integral, cones
//    and feature vertices on integer points, every transition a grid automorphism that carries
//    the edge of one face onto the edge of the other, no flipped or degenerate triangle, and
//    the independent check of stage 9 agrees; gap and bound are consistent.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>

#include "mesh/examples.h"
#include "miqp/branch_and_bound.h"
#include "miqp/grid_problem.h"
#include "miqp/separator_constraints.h"
#include "param/orientation.h"
#include "param/relaxed.h"
#include "tests/support/front.h"
#include "verify/map_check.h"

using namespace rmiq;

namespace {

struct Minus {
  dtest::Front f;
  param::RelaxedMap r;
  decimate::DecimatedMap d;
};

Minus decimated(TriMesh mesh, double edgeRel) {
  Minus m{dtest::front(std::move(mesh)), {}, {}};
  m.r = dtest::relax(m.f, edgeRel);
  m.d = decimate::decimate(m.r, m.f.conn, m.f.features, m.f.sing);
  return m;
}

TriMesh meshByName(const std::string& name) {
  if (name == "genus2") return examples::genus(2);
  return examples::byName(name);
}

double distanceToInteger(double x) {
  return std::fabs(x - std::round(x));
}

Index cornerTo(Index h) {
  return 3 * (h / 3) + (h % 3 + 1) % 3;
}

double rowResidual(const solver::LinearRow& row, const solver::Vector& x) {
  double s = -row.rhs;
  for (const auto& [k, a] : row.terms) s += a * x[k];
  return s;
}

bool isAnchor(const solver::LinearRow& row) {
  return row.terms.size() == 1 && row.terms[0].second == 1.0;
}

// ---- buildGridProblem ----

class GridProblemTest : public ::testing::TestWithParam<const char*> {};

TEST_P(GridProblemTest, DomainIsAFeasibleZeroEnergyPointOfTheRelaxation) {
  const std::string name = GetParam();
  const Minus m = decimated(meshByName(name), 0.1);
  ASSERT_GT(m.d.numFaces(), 0);
  const miqp::GridProblem g = miqp::buildGridProblem(m.d);
  const solver::Vector& x = g.domainX;
  ASSERT_EQ(x.size(), g.numVariables());
  ASSERT_EQ(g.qp.c.size(), g.numVariables());
  ASSERT_EQ(static_cast<Index>(g.cornerWedge.size()), 3 * m.d.numFaces());
  EXPECT_FALSE(g.integerVariables.empty()) << name;

  // Equalities: transitions and feature lines hold exactly at M_-; anchors are rounded.
  const double scale = std::max(1.0, x.lpNorm<Eigen::Infinity>());
  Index anchors = 0;
  double maxResidual = 0;
  for (const auto& row : g.qp.equalities) {
    const double res = std::fabs(rowResidual(row, x));
    if (isAnchor(row)) {
      ++anchors;
      // An anchor either keeps the domain value or puts an integer variable on an integer (a
      // nearby one: the nearest integer, or the nearest multiple of 4 to be consistent with
      // rounding on coarser lattices), which only translates the whole component.
      const Index k = row.terms[0].first;
      const bool keeps = res <= 1e-9 * scale;
      EXPECT_TRUE(keeps || distanceToInteger(row.rhs) == 0) << name << " anchor of variable " << k;
      EXPECT_LE(res, 2 + 1e-9) << name << " anchor of variable " << k;
      continue;
    }
    maxResidual = std::max(maxResidual, res);
    EXPECT_LE(res, 1e-9 * scale) << name << " equality row with " << row.terms.size() << " terms";
  }
  EXPECT_GE(anchors, 1) << name << ": one anchor per component (translations are a symmetry of E4)";

  // E4 = 0 at M_- (it is the reference shape), small against a perturbed map.
  const double e0 = g.energy(x);
  std::mt19937 rng(3);
  std::normal_distribution<double> N(0.0, 0.1);
  solver::Vector y = x;
  for (Index k = 0; k < 2 * g.numWedges; ++k) y[k] += N(rng);
  const double e1 = g.energy(y);
  EXPECT_GT(e1, 0) << name;
  EXPECT_LE(std::fabs(e0), 1e-9 * e1) << name << " E4(domain) " << e0 << " E4(perturbed) " << e1;
  // The energy is also what decimate::energyE4 computes for the same corner positions (scale 1).
  EXPECT_NEAR(decimate::energyE4(m.d, m.d.mesh.uv), 0.0, 1e-9 * e1);

  // Every orientation row strictly satisfied at the reference shape.
  ASSERT_FALSE(g.orientationRows.empty());
  EXPECT_GE(g.orientationRows.size(), 6 * static_cast<size_t>(m.d.numFaces()));
  double minRow = 1e300;
  for (const auto& row : g.orientationRows) {
    const double v = param::rowValue(row, x);
    minRow = std::min(minRow, v);
    EXPECT_GT(v, 0) << name;
  }

  // No flipped or degenerate triangle in the consistent charts.
  const param::FlipCount flips = param::countFlips(g.cornerUV(x));
  EXPECT_TRUE(flips.faces.empty())
      << name << ": " << flips.flipped << " flipped, " << flips.degenerate << " degenerate";
  std::printf(
      "[grid problem] %s: %d faces, %d wedges, %d arcs, %zu integer variables, %zu equalities (%d "
      "anchors), "
      "max residual %.2g, E4(domain) %.3g vs perturbed %.3g, min orientation row %.3f\n",
      name.c_str(), static_cast<int>(m.d.numFaces()), static_cast<int>(g.numWedges),
      static_cast<int>(g.numArcs), g.integerVariables.size(), g.qp.equalities.size(),
      static_cast<int>(anchors), maxResidual, e0, e1, minRow);
}

INSTANTIATE_TEST_SUITE_P(Meshes, GridProblemTest, ::testing::Values("sphere", "torus", "cube"));

TEST(GridProblem, ScaleMultipliesTheDomain) {
  const Minus m = decimated(examples::sphere(), 0.2);
  miqp::GridProblemOptions o;
  const miqp::GridProblem g1 = miqp::buildGridProblem(m.d, o);
  o.scale = 2;
  const miqp::GridProblem g2 = miqp::buildGridProblem(m.d, o);
  ASSERT_EQ(g1.domainUV.size(), g2.domainUV.size());
  for (size_t c = 0; c < g1.domainUV.size(); ++c)
    EXPECT_LT((2 * g1.domainUV[c] - g2.domainUV[c]).norm(), 1e-12 * (1 + g2.domainUV[c].norm()));
  EXPECT_EQ(g2.scale, 2);
  EXPECT_EQ(g1.integerVariables, g2.integerVariables);
}

// ---- solveIntegerGridMap ----

struct Solved {
  Minus m;
  miqp::SeparatorStage sep;
  miqp::IntegerGridMap igm;
  double seconds = 0;
};

miqp::MiqpOptions fastOptions() {
  miqp::MiqpOptions o;
  o.timeLimit = 3;
  o.nodeLimit = 200;
  return o;
}

Solved solve(const std::string& name, double edgeRel, const miqp::MiqpOptions& o = fastOptions()) {
  Solved s{decimated(meshByName(name), edgeRel), {}, {}, 0};
  const auto t0 = std::chrono::steady_clock::now();
  const miqp::GridProblem g = miqp::buildGridProblem(s.m.d, o.problem);
  s.sep = miqp::computeSeparators(s.m.d, g, {}, o.qp);
  s.igm = miqp::solveIntegerGridMap(s.m.d, s.sep.rows, o);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

// Everything that makes the result an integer-grid map of M_-.
void expectIntegerGridMap(const Solved& s, const std::string& label) {
  const auto& d = s.m.d;
  const auto& r = s.igm;
  ASSERT_TRUE(r.valid) << label << ": " << r.message;
  const miqp::GridProblem& g = r.problem;
  ASSERT_EQ(r.x.size(), g.numVariables()) << label;
  ASSERT_EQ(static_cast<Index>(r.cornerUV.size()), 3 * d.numFaces()) << label;

  // The problem is the one of the reported scale: 2^(k/2).
  EXPECT_NEAR(g.scale, std::pow(2.0, 0.5 * r.stats.scaleSteps), 1e-12) << label;

  // No flipped or degenerate triangle (exact).
  const param::FlipCount flips = param::countFlips(r.cornerUV);
  EXPECT_TRUE(flips.faces.empty())
      << label << ": " << flips.flipped << " flipped, " << flips.degenerate << " degenerate";

  // Integer variables integral.
  for (Index k : g.integerVariables)
    EXPECT_LT(distanceToInteger(r.x[k]), 1e-9) << label << " variable " << k;

  // Cones (and feature vertices, which (P2) snaps as well) on integer points, in every corner.
  Index coneCorners = 0;
  for (Index f = 0; f < d.numFaces(); ++f)
    for (int i = 0; i < 3; ++i) {
      const Index v = d.mesh.mesh.faces[f][i];
      if (!d.cone[v] && !d.feature[v]) continue;
      coneCorners += d.cone[v];
      const Vec2 p = r.cornerUV[3 * f + i];
      EXPECT_LT(distanceToInteger(p.x()), 1e-9)
          << label << " vertex " << v << (d.cone[v] ? " (cone)" : " (feature)");
      EXPECT_LT(distanceToInteger(p.y()), 1e-9)
          << label << " vertex " << v << (d.cone[v] ? " (cone)" : " (feature)");
    }

  // Transitions: integer translation, and the edge of face(h) maps onto the edge of face(opp h).
  for (Index h = 0; h < 3 * d.numFaces(); ++h) {
    const Index o = d.opposite[h];
    if (o == kInvalid) continue;
    const decimate::Rigid t = g.transition(h, r.x);
    EXPECT_LT(distanceToInteger(t.t.x()), 1e-9) << label << " halfedge " << h;
    EXPECT_LT(distanceToInteger(t.t.y()), 1e-9) << label << " halfedge " << h;
    const Vec2 a = r.cornerUV[h], b = r.cornerUV[cornerTo(h)];    // from(h), to(h) in face(h)
    const Vec2 a2 = r.cornerUV[cornerTo(o)], b2 = r.cornerUV[o];  // the same vertices in face(o)
    const double tol = 1e-9 * (1 + a.norm() + b.norm());
    EXPECT_LT((t(a) - a2).norm(), tol) << label << " halfedge " << h;
    EXPECT_LT((t(b) - b2).norm(), tol) << label << " halfedge " << h;
  }

  // The independent checker of stage 9.
  const verify::MapCheckReport check = verify::checkMap(ParamMesh{d.mesh.mesh, r.cornerUV});
  EXPECT_TRUE(check.valid) << label << ": " << (check.reasons.empty() ? "" : check.reasons.front());
  EXPECT_EQ(check.flippedTriangles + check.degenerateTriangles, 0) << label;
  EXPECT_EQ(check.nonIntegerTranslations, 0) << label;
  EXPECT_EQ(check.nonIntegerCones, 0) << label;
  EXPECT_TRUE(check.gaussBonnetOk) << label;

  // Objective, bound and gap are consistent.
  EXPECT_NEAR(r.objective, g.energy(r.x), 1e-9 * std::max(1.0, std::fabs(r.objective))) << label;
  EXPECT_GE(r.gap, 0) << label;
  EXPECT_LE(r.gap, 1) << label;
  EXPECT_LE(r.bound, r.objective + 1e-9 * std::max(1.0, std::fabs(r.objective))) << label;
  EXPECT_GE(r.objective, -1e-9) << label;
  if (r.stats.scaleSteps == 0) {
    EXPECT_GE(r.objective, r.stats.rootBound - 1e-7 * std::max(1.0, r.objective)) << label;
  }
  EXPECT_GE(r.stats.nodes, 1) << label;
  EXPECT_GE(r.stats.incumbents, 1) << label;

  std::printf(
      "[miqp] %s: M_- %d faces, %d cone corners, %d integer variables, %d separators; scale "
      "2^(%d/2), "
      "stop %s, %d nodes, E4 %.4g bound %.4g gap %.3g; %.2f s\n",
      label.c_str(), static_cast<int>(d.numFaces()), static_cast<int>(coneCorners),
      static_cast<int>(r.stats.integerVariables), static_cast<int>(s.sep.rows.size()),
      r.stats.scaleSteps, r.stats.stop.c_str(), static_cast<int>(r.stats.nodes), r.objective,
      r.bound, r.gap, s.seconds);
}

struct SolveCase {
  const char* mesh;
  double edgeRel;
};
std::string caseName(const ::testing::TestParamInfo<SolveCase>& info) {
  return std::string(info.param.mesh) + "_" +
         std::to_string(static_cast<int>(std::round(info.param.edgeRel * 100)));
}

class SolveTest : public ::testing::TestWithParam<SolveCase> {};

TEST_P(SolveTest, ResultIsAValidIntegerGridMap) {
  const SolveCase c = GetParam();
  const Solved s = solve(c.mesh, c.edgeRel);
  expectIntegerGridMap(s, std::string(c.mesh) + " edge-rel " + std::to_string(c.edgeRel));
}

INSTANTIATE_TEST_SUITE_P(Meshes, SolveTest,
                         ::testing::Values(SolveCase{"sphere", 0.2}, SolveCase{"sphere", 0.05},
                                           SolveCase{"torus", 0.2}, SolveCase{"torus", 0.05},
                                           SolveCase{"genus2", 0.2}, SolveCase{"genus2", 0.05},
                                           SolveCase{"cube", 0.2}, SolveCase{"cube", 0.05}),
                         caseName);

TEST(Miqp, HeuristicOnlyStillGivesAValidMap) {
  miqp::MiqpOptions o = fastOptions();
  o.search = false;
  for (const char* name : {"sphere", "genus2", "cube"}) {
    const Solved s = solve(name, 0.2, o);
    expectIntegerGridMap(s, std::string(name) + " heuristic only");
    EXPECT_EQ(s.igm.stats.stop, "heuristic") << name;
  }
}

TEST(Miqp, NoSearchWithoutAnIncumbentStillGivesAValidMap) {
  // firstIncumbentNodes = 0: a scale where the rounding fails gets no search at all and the
  // ladder goes on to the next scale; the result is still a valid integer-grid map.
  miqp::MiqpOptions o = fastOptions();
  o.firstIncumbentNodes = 0;
  for (const char* name : {"sphere", "genus2", "cube"}) {
    const Solved s = solve(name, 0.2, o);
    expectIntegerGridMap(s, std::string(name) + " no first-incumbent search");
  }
}

TEST(Miqp, SearchIsNoWorseThanTheHeuristicAtTheSameScale) {
  // The search starts from the heuristic's incumbent (the first dive) and only replaces it by a
  // better one, so at the same scale its E4 can only be lower.
  miqp::MiqpOptions h = fastOptions();
  h.search = false;
  const Solved a = solve("sphere", 0.2, h), b = solve("sphere", 0.2);
  ASSERT_TRUE(a.igm.valid && b.igm.valid);
  if (a.igm.stats.scaleSteps == b.igm.stats.scaleSteps) {
    EXPECT_LE(b.igm.objective, a.igm.objective + 1e-9 * std::max(1.0, a.igm.objective));
  }
  EXPECT_LE(b.igm.stats.scaleSteps, a.igm.stats.scaleSteps);
}

TEST(Miqp, SolveRelaxationHonoursTheFixes) {
  const Minus m = decimated(examples::sphere(), 0.2);
  const miqp::GridProblem g = miqp::buildGridProblem(m.d);
  ASSERT_FALSE(g.integerVariables.empty());
  const miqp::MiqpOptions o;
  const solver::QpResult root = miqp::solveRelaxation(g, {}, {}, o.qp);
  ASSERT_EQ(root.status, solver::QpStatus::Optimal) << root.message;
  // The root relaxation is a lower bound on every fixed problem, and M_- itself is feasible for
  // it with E4 = 0, so the root optimum is (numerically) 0.
  EXPECT_LE(g.energy(root.x), 1e-6 * std::max(1.0, g.energy(g.domainX) + 1));
  // Fix the cone / feature-vertex variable farthest from an integer at its nearest integer.
  Index k = kInvalid;
  for (size_t i = 0; i < g.integerVariables.size(); ++i)
    if (g.integerClass[i] == 0 &&
        (k == kInvalid ||
         distanceToInteger(root.x[g.integerVariables[i]]) > distanceToInteger(root.x[k])))
      k = g.integerVariables[i];
  ASSERT_NE(k, kInvalid);
  const double value = std::round(root.x[k]);
  const solver::QpResult fixed = miqp::solveRelaxation(g, {}, {{k, value}}, o.qp);
  ASSERT_EQ(fixed.status, solver::QpStatus::Optimal) << fixed.message;
  EXPECT_NEAR(fixed.x[k], value, 1e-9);
  EXPECT_GE(g.energy(fixed.x), g.energy(root.x) - 1e-9);
  for (const auto& row : g.orientationRows) EXPECT_GE(param::rowValue(row, fixed.x), -1e-7);
}

// The same straight path seen from its other end (coneB -> coneA): the halfedges crossed in
// reverse order, each as the halfedge of the face being left, i.e. the opposite halfedge.
separate::ConePath reversed(const separate::ConePath& p, const std::vector<Index>& opposite) {
  separate::ConePath q = p;
  std::swap(q.coneA, q.coneB);
  std::swap(q.startCorner, q.endCorner);
  q.crossed.assign(p.crossed.rbegin(), p.crossed.rend());
  for (Index& h : q.crossed) h = opposite[h];
  return q;
}

TEST(Separators, APairHasOneKeyFromBothEndsAndItsRowAgrees) {
  // The key identifies a separator across rounds and ends (a key with the path's length made
  // the same pair new in every round). Its row is the same condition from either end.
  size_t tested = 0;
  for (auto [name, edgeRel] : {std::pair{"genus2", 0.05}, {"genus2", 0.2}, {"sphere", 0.2}}) {
    const Minus m = decimated(meshByName(name), edgeRel);
    const miqp::GridProblem g = miqp::buildGridProblem(m.d);
    const solver::QpResult r = miqp::solveRelaxation(g, {}, {}, miqp::MiqpOptions().qp);
    ASSERT_EQ(r.status, solver::QpStatus::Optimal) << name;
    const auto paths = separate::closeConePairs(miqp::seamlessMesh(m.d, g, r.x));
    tested += paths.size();
    std::vector<separate::ConePath> back;
    for (const auto& p : paths) back.push_back(reversed(p, m.d.opposite));
    const auto a = miqp::separatorConstraints(g, r.x, paths);
    const auto b = miqp::separatorConstraints(g, r.x, back);
    ASSERT_EQ(a.size(), b.size());
    std::set<std::string> keys;
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].key, b[i].key) << name << " path " << i;
      EXPECT_NEAR(param::rowValue(a[i].row, r.x), param::rowValue(b[i].row, r.x), 1e-7)
          << name << " path " << i;
      keys.insert(a[i].key);
    }
    // Diagonal separators (threshold 0): a second row per path, on the other component,
    // with its sign: its value at x is |smaller component| - 1.
    const auto both = miqp::separatorConstraints(g, r.x, paths, 0.0);
    ASSERT_EQ(both.size(), 2 * a.size()) << name;
    for (size_t i = 0; i < a.size(); ++i) {
      const double major = param::rowValue(both[2 * i].row, r.x) + 1;
      const double minor = param::rowValue(both[2 * i + 1].row, r.x) + 1;
      EXPECT_NEAR(param::rowValue(a[i].row, r.x) + 1, major, 1e-12) << name;
      EXPECT_GE(minor, -1e-12) << name;
      EXPECT_LE(minor, major + 1e-12) << name;
      EXPECT_NE(both[2 * i].key, both[2 * i + 1].key) << name;
    }
    // Distinct cone pairs never share a key.
    std::set<std::pair<Index, Index>> pairs;
    for (const auto& p : paths) pairs.insert(std::minmax(p.coneA, p.coneB));
    EXPECT_GE(keys.size(), pairs.size()) << name;
  }
  EXPECT_GT(tested, 0u) << "no close pair to test with";
}

TEST(Separators, TooManyClosePairsNameALargerScale) {
  // With a budget of (almost) no pair per singular vertex the stage stops at round 0 and names
  // a scale; at that scale the same budget holds (the relaxation scales linearly).
  const Minus m = decimated(meshByName("genus2"), 0.2);
  miqp::GridProblemOptions po;
  miqp::SeparatorStageOptions so;
  so.maxPairsPerSingular = 0.01;
  const miqp::SeparatorStage st =
      miqp::computeSeparators(m.d, miqp::buildGridProblem(m.d, po), so, miqp::MiqpOptions().qp);
  ASSERT_GT(st.scale, 1.0);
  EXPECT_TRUE(st.rows.empty());
  EXPECT_EQ(st.rounds, 1);
  po.scale = st.scale * 1.0001;  // past round-off at the threshold
  const miqp::SeparatorStage at =
      miqp::computeSeparators(m.d, miqp::buildGridProblem(m.d, po), so, miqp::MiqpOptions().qp);
  EXPECT_EQ(at.scale, 1.0);
  // The search at a quarter of the radius first names the scale that all pairs name, for
  // budgets it decides (a few pairs) and budgets it leaves to the full search.
  int decidedByQuarter = 0;
  for (double perSingular : {0.01, 0.05, 0.2, 1.0, 4.0}) {
    miqp::SeparatorStageOptions first = so, all = so;
    first.maxPairsPerSingular = all.maxPairsPerSingular = perSingular;
    all.quarterRadiusFirst = false;
    std::string log;
    first.log = [&](const std::string& line) { log += line; };
    const miqp::GridProblem g = miqp::buildGridProblem(m.d);
    const miqp::SeparatorStage a = miqp::computeSeparators(m.d, g, first, miqp::MiqpOptions().qp);
    const miqp::SeparatorStage b = miqp::computeSeparators(m.d, g, all, miqp::MiqpOptions().qp);
    EXPECT_EQ(a.scale, b.scale) << perSingular;
    EXPECT_EQ(a.rows.size(), b.rows.size()) << perSingular;
    decidedByQuarter += log.find("within a quarter of the radius") != std::string::npos;
  }
  EXPECT_GT(decidedByQuarter, 0);
  EXPECT_LT(decidedByQuarter, 5);
  // The default budget keeps the requested scale on this mesh.
  const miqp::SeparatorStage normal =
      miqp::computeSeparators(m.d, miqp::buildGridProblem(m.d), {}, miqp::MiqpOptions().qp);
  EXPECT_EQ(normal.scale, 1.0);
}

TEST(Miqp, ALargerScaleSearchesAgainWithItsOwnSeparators) {
  // Rows that no map satisfies (x_k >= 1 and x_k <= 0) stand for separators that leave no
  // valid rounding at any scale: alone they give no map. With MiqpOptions::separatorsAt each
  // larger scale of the ladder is rounded again with the rows of its own relaxation, and the
  // result is a valid map that keeps those rows.
  Solved s{decimated(examples::sphere(), 0.2), {}, {}, 0};
  const Minus& m = s.m;
  miqp::MiqpOptions o = fastOptions();
  o.maxScaleDoublings = 3;
  const miqp::GridProblem g = miqp::buildGridProblem(m.d, o.problem);
  ASSERT_FALSE(g.integerVariables.empty());
  const Index k = g.integerVariables.front();
  std::vector<solver::LinearRow> contradictory(2);
  contradictory[0].terms = {{k, 1.0}}, contradictory[0].rhs = 1;
  contradictory[1].terms = {{k, -1.0}}, contradictory[1].rhs = 0;
  const miqp::IntegerGridMap none = miqp::solveIntegerGridMap(m.d, contradictory, o);
  EXPECT_FALSE(none.valid);

  std::map<double, std::vector<solver::LinearRow>> own;  // scale -> rows handed out
  o.separatorsAt = [&](double scale) -> std::optional<std::vector<solver::LinearRow>> {
    if (std::fabs(scale - 1) < 1e-9) return std::nullopt;  // the rows given are this scale's
    miqp::GridProblemOptions po = o.problem;
    po.scale = scale;
    const miqp::SeparatorStage st =
        miqp::computeSeparators(m.d, miqp::buildGridProblem(m.d, po), {}, o.qp);
    own[scale] = st.rows;
    return st.rows;
  };
  s.igm = miqp::solveIntegerGridMap(m.d, contradictory, o);
  ASSERT_TRUE(s.igm.valid) << s.igm.message;
  EXPECT_GE(s.igm.stats.scaleSteps, 1);
  EXPECT_TRUE(s.igm.stats.ownSeparators);
  EXPECT_GE(s.igm.stats.ownSeparatorRetries, 1);
  expectIntegerGridMap(s, "sphere 0.2, contradictory rows, own rows per scale");
  ASSERT_EQ(own.count(s.igm.problem.scale), 1u);
  for (const solver::LinearRow& row : own[s.igm.problem.scale])
    EXPECT_GE(rowResidual(row, s.igm.x), -1e-7);
}

// poorAreaRatio 0: every map counts as poor, so the ladder tries its larger scales, and each is
// searched again with the rows that separatorsAt hands out (here the starting scale's own, so
// the second search repeats the first and keeps its map). After a poor map that second search
// has the scale's node budget, not the rounding alone (face edge-rel 0.2: 1876 quads by the
// rounding at scale 2, 148 after the search).
TEST(Miqp, APoorMapIsSearchedAgainWithTheScalesOwnSeparators) {
  miqp::MiqpOptions o = fastOptions();
  o.timeLimit = 1000;  // the searches end on their node counts, not on time
  o.poorAreaRatio = 0;
  const Solved base = solve("sphere", 0.2, o);
  ASSERT_TRUE(base.igm.valid) << base.igm.message;
  EXPECT_EQ(base.igm.stats.ownSeparatorRetries, 0);
  int handedOut = 0;
  o.separatorsAt = [&](double scale) -> std::optional<std::vector<solver::LinearRow>> {
    if (std::fabs(scale - 1) < 1e-9) return std::nullopt;
    ++handedOut;
    return base.sep.rows;
  };
  miqp::IntegerGridMap again = miqp::solveIntegerGridMap(base.m.d, base.sep.rows, o);
  ASSERT_TRUE(again.valid) << again.message;
  ASSERT_GE(again.stats.ownSeparatorRetries, 1);
  EXPECT_EQ(again.stats.ownSeparatorRetries, handedOut);
  // The same map (the repeated searches find what the first ones found), more nodes: at least
  // two per repeated search, where the rounding alone would add one (its root).
  EXPECT_EQ(again.problem.scale, base.igm.problem.scale);
  EXPECT_NEAR(again.objective, base.igm.objective, 1e-9 * (1 + std::fabs(base.igm.objective)));
  EXPECT_GE(again.stats.nodes, base.igm.stats.nodes + 2 * again.stats.ownSeparatorRetries)
      << base.igm.stats.nodes << " nodes without the repeated searches";
}

}  // namespace

// The ladder's scales 2 and 1.41 run on a second thread while scale 1 searches: the result is
// the sequential ladder's, to the bit, including where scale 1 has no valid map or a poor one.
TEST(Miqp, ParallelLadderGivesTheSequentialResult) {
  // (A time limit that no search reaches: searches without an incumbent stop at a fraction
  // of it, and then on time, not on nodes.)
  int climbed = 0;
  for (const auto& [name, edgeRel] : std::vector<std::pair<const char*, double>>{
           {"sphere", 0.2}, {"genus2", 0.4}, {"torus", 0.7}, {"genus3", 0.4}}) {
    miqp::MiqpOptions par = fastOptions();
    par.timeLimit = 1000;
    miqp::MiqpOptions seq = par;
    seq.parallelLadder = false;
    const Solved a = solve(name, edgeRel, seq), b = solve(name, edgeRel, par);
    const std::string label = std::string(name) + " edge-rel " + std::to_string(edgeRel);
    ASSERT_EQ(a.igm.valid, b.igm.valid) << label;
    if (!a.igm.valid) continue;
    EXPECT_EQ(a.igm.stats.scaleSteps, b.igm.stats.scaleSteps) << label;
    EXPECT_EQ(a.igm.stats.nodes, b.igm.stats.nodes) << label;
    EXPECT_EQ(a.igm.stats.incumbents, b.igm.stats.incumbents) << label;
    EXPECT_EQ(a.igm.objective, b.igm.objective) << label;
    EXPECT_TRUE(a.igm.x == b.igm.x) << label;
    climbed += a.igm.stats.scaleSteps > 0;
    std::printf("[miqp] %s: scale 2^(%d/2), %d nodes\n", label.c_str(), a.igm.stats.scaleSteps,
                static_cast<int>(a.igm.stats.nodes));
  }
  EXPECT_GT(climbed, 0) << "no case where the ladder climbs: the second thread went untested";
}

// MiqpOptions::cancel: set before the search, no scale of the ladder is attempted (its result
// is not to be used); unset, the same problem searches hundreds of nodes.
TEST(Miqp, ACancelledSearchStopsAtItsRoot) {
  miqp::MiqpOptions o = fastOptions();
  const Solved full = solve("genus2", 0.4, o);
  ASSERT_TRUE(full.igm.valid);
  ASSERT_GT(full.igm.stats.nodes, 1);
  std::atomic<bool> cancel{true};
  o.cancel = &cancel;
  const Solved stopped = solve("genus2", 0.4, o);
  EXPECT_EQ(stopped.igm.stats.nodes, 0);
  EXPECT_FALSE(stopped.igm.valid);
  EXPECT_EQ(stopped.igm.stats.ownSeparatorRetries, 0);
  std::printf("[miqp] genus2 edge-rel 0.4: %d nodes, cancelled: %d\n",
              static_cast<int>(full.igm.stats.nodes), static_cast<int>(stopped.igm.stats.nodes));
}
