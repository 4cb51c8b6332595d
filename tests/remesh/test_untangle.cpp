// SPDX-License-Identifier: MIT
// Stage 8's untangling on quad meshes built in code: a folded quad is unfolded on the surface
// with the connectivity kept and the boundary fixed; a fold it cannot reach ends after a
// bounded number of sweeps.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "remesh/untangle.h"
#include "verify/quad_check.h"

using namespace rmiq;

namespace {

// The unit square [0, 1]^2 in the plane z = 0: n x n quads and their triangulation (the surface).
struct Grid {
  TriMesh surface;
  PolyMesh quads;
  Index id(int i, int j) const { return static_cast<Index>(j * (n + 1) + i); }
  int n = 0;
};

Grid grid(int n) {
  Grid g;
  g.n = n;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      g.surface.positions.emplace_back(double(i) / n, double(j) / n, 0);
      g.quads.positions.emplace_back(double(i) / n, double(j) / n, 0);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Index a = g.id(i, j), b = g.id(i + 1, j), c = g.id(i + 1, j + 1), d = g.id(i, j + 1);
      g.quads.addFace({a, b, c, d});
      g.surface.faces.push_back({a, b, c});
      g.surface.faces.push_back({a, c, d});
    }
  return g;
}

bool onBoundary(const Grid& g, Index v) {
  const int i = static_cast<int>(v) % (g.n + 1), j = static_cast<int>(v) / (g.n + 1);
  return i == 0 || j == 0 || i == g.n || j == g.n;
}

TEST(Untangle, UnfoldsAQuadPushedOverItsNeighbour) {
  Grid g = grid(6);
  const Index moved = g.id(2, 2);
  g.quads.positions[moved] = Vec3(3.3 / 6, 3.2 / 6, 0);  // past (3, 3): its quads fold
  const PolyMesh before = g.quads;
  ASSERT_FALSE(verify::checkQuadMesh(before, &g.surface).valid);
  const remesh::UntangleResult r = remesh::untangleFoldedQuads(g.quads, g.surface);
  EXPECT_GT(r.foldedBefore, 0);
  EXPECT_EQ(r.foldedAfter, 0);
  EXPECT_GT(r.moves, 0);
  const verify::QuadCheckReport c = verify::checkQuadMesh(g.quads, &g.surface);
  EXPECT_TRUE(c.valid) << (c.reasons.empty() ? "" : c.reasons.front());
  EXPECT_EQ(g.quads.corners, before.corners);  // the connectivity is kept
  EXPECT_EQ(g.quads.faceStart, before.faceStart);
  for (Index v = 0; v < g.quads.numVertices(); ++v) {
    EXPECT_EQ(g.quads.positions[v].z(), 0.0) << "on the surface";
    if (onBoundary(g, v)) {
      EXPECT_EQ(g.quads.positions[v], before.positions[v]) << "boundary";
    }
  }
}

// Two boundary vertices swapped along the bottom side: the quad between them folds whatever the
// interior vertices do (boundary vertices stay). With every move counted as progress the sweeps
// end once the folded count stalls, after at most (rings + 1) stalls (36 sweeps without the
// rule, 32 with it).
TEST(Untangle, AFoldItCannotReachEndsAfterStalledSweeps) {
  Grid g = grid(5);
  std::swap(g.quads.positions[g.id(1, 0)], g.quads.positions[g.id(2, 0)]);
  // The interior vertices off the grid (a fixed pattern), so that moves keep finding energy.
  for (int j = 1; j < g.n; ++j)
    for (int i = 1; i < g.n; ++i)
      g.quads.positions[g.id(i, j)] +=
          Vec3(0.25 * std::sin(7.0 * i + 3.0 * j), 0.25 * std::cos(5.0 * i + 11.0 * j), 0) / g.n;
  remesh::UntangleOptions o;
  o.minEnergyDecrease = 0;  // every move counts as progress: only the stall rule ends it
  const PolyMesh before = g.quads;
  remesh::UntangleOptions noStall = o;
  noStall.stallSweeps = o.sweeps + 1;
  PolyMesh other = g.quads;
  const remesh::UntangleResult without = remesh::untangleFoldedQuads(other, g.surface, noStall);
  const remesh::UntangleResult r = remesh::untangleFoldedQuads(g.quads, g.surface, o);
  EXPECT_GT(r.foldedBefore, 0);
  EXPECT_GT(r.foldedAfter, 0);
  EXPECT_LE(r.sweeps, (o.ringGrowth + 1) * o.stallSweeps + 1);
  EXPECT_LT(r.sweeps, o.sweeps);
  EXPECT_GT(without.sweeps, (o.ringGrowth + 1) * o.stallSweeps + 1) << "the rule ends it";
  EXPECT_EQ(without.foldedAfter, r.foldedAfter);
  for (Index v = 0; v < g.quads.numVertices(); ++v) {
    if (onBoundary(g, v)) {
      EXPECT_EQ(g.quads.positions[v], before.positions[v]);
    }
  }
}

// The untangling's two shortcuts change nothing but the work: a vertex that found no better
// position is not tried again until a vertex of its quads moves (skipUnchanged), and a
// candidate's surface tests stop at the first quad that leaves it no better than the best
// (stopAtRejection). On a bumpy surface, with two pairs of boundary vertices swapped (folds it
// cannot reach) and the interior jittered into more folds or not, every combination gives the
// same positions bit for bit; each shortcut saves visits or tests (without jitter: 10 instead
// of 28 visits).
TEST(Untangle, ItsShortcutsChangeNothingButTheWork) {
  for (double jitter : {0.0, 0.1, 0.45, 0.75}) {
    Grid g = grid(12);
    auto height = [](Vec3& p) { p.z() = 0.1 * std::sin(9 * p.x()) * std::cos(7 * p.y()); };
    for (Vec3& p : g.surface.positions) height(p);
    for (int j = 1; j < g.n; ++j)
      for (int i = 1; i < g.n; ++i)
        g.quads.positions[g.id(i, j)] +=
            jitter * Vec3(std::sin(7.0 * i + 3.0 * j), std::cos(5.0 * i + 11.0 * j), 0) / g.n;
    for (Vec3& p : g.quads.positions) height(p);
    std::swap(g.quads.positions[g.id(5, 0)], g.quads.positions[g.id(6, 0)]);
    std::swap(g.quads.positions[g.id(0, 5)], g.quads.positions[g.id(0, 6)]);
    remesh::UntangleOptions both, noSkip = both, noStop = both;
    noSkip.skipUnchanged = false;
    noStop.stopAtRejection = false;
    // The observer of the sweeps (RemeshOptions::searchAheadAfterSweeps) sees each one once,
    // and the last count is the result's; it does not change the work.
    std::vector<std::pair<int, Index>> seen;
    both.afterSweep = [&](int sweeps, Index folded) { seen.emplace_back(sweeps, folded); };
    PolyMesh a = g.quads, b = g.quads, c = g.quads;
    const remesh::UntangleResult ra = remesh::untangleFoldedQuads(a, g.surface, both);
    const remesh::UntangleResult rb = remesh::untangleFoldedQuads(b, g.surface, noSkip);
    const remesh::UntangleResult rc = remesh::untangleFoldedQuads(c, g.surface, noStop);
    EXPECT_GT(ra.foldedBefore, 0);
    EXPECT_GT(ra.foldedAfter, 0);
    ASSERT_EQ(static_cast<int>(seen.size()), ra.sweeps);
    for (size_t k = 0; k < seen.size(); ++k) EXPECT_EQ(seen[k].first, static_cast<int>(k) + 1);
    EXPECT_EQ(seen.back().second, ra.foldedAfter);
    for (const auto* r : {&rb, &rc}) {
      EXPECT_EQ(ra.foldedAfter, r->foldedAfter);
      EXPECT_EQ(ra.moves, r->moves);
      EXPECT_EQ(ra.sweeps, r->sweeps);
    }
    EXPECT_EQ(a.positions, b.positions);
    EXPECT_EQ(a.positions, c.positions);
    EXPECT_LT(ra.visits, rb.visits) << "jitter " << jitter;
    EXPECT_EQ(ra.visits, rc.visits);
    EXPECT_LT(ra.surfaceTests, rc.surfaceTests) << "jitter " << jitter;
  }
}

}  // namespace

// A valid mesh with one nearly degenerate quad (a corner of almost 180 degrees, scaled
// Jacobian 0.04, none folded): the untangling leaves it alone unless asked to raise quads
// below its target quality (UntangleOptions::alsoWithoutFolds); then it is above the target,
// the mesh still valid with the same connectivity.
TEST(Untangle, RaisesANearlyDegenerateQuadOnlyWhenAsked) {
  Grid g = grid(6);
  g.quads.positions[g.id(2, 2)] = Vec3(2.49 / 6, 2.49 / 6, 0);  // just short of (3,2)-(2,3)
  const verify::QuadCheckReport start = verify::checkQuadMesh(g.quads, &g.surface);
  ASSERT_TRUE(start.valid);
  ASSERT_GT(start.sjMin, 0.0);
  ASSERT_LT(start.sjMin, 0.05);
  PolyMesh untouched = g.quads;
  const remesh::UntangleResult none = remesh::untangleFoldedQuads(untouched, g.surface);
  EXPECT_EQ(none.moves, 0);
  EXPECT_EQ(untouched.positions, g.quads.positions);
  remesh::UntangleOptions o;
  o.alsoWithoutFolds = true;
  const remesh::UntangleResult r = remesh::untangleFoldedQuads(g.quads, g.surface, o);
  EXPECT_EQ(r.badBefore, 1);
  EXPECT_EQ(r.badAfter, 0);
  EXPECT_GT(r.moves, 0);
  const verify::QuadCheckReport c = verify::checkQuadMesh(g.quads, &g.surface);
  EXPECT_TRUE(c.valid);
  EXPECT_GT(c.sjMin, o.targetQuality);
  EXPECT_EQ(g.quads.corners, untouched.corners);
}
