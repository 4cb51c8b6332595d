// SPDX-License-Identifier: MIT
// Two grid edges between the same two grid points (a grid two units around a handle): the
// sheet that splits one of them (extract/double_edges.h), and the loop of their grid line as
// a path of triangles (extract/grid_loops.h), on quads and maps built in code.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <optional>
#include <vector>

#include "extract/double_edges.h"
#include "extract/extract.h"
#include "mesh/topology.h"
#include "tests/extract/test_maps.h"

namespace rmiq::extract {
namespace {

// The n x 2 quad grid of a torus: rows j = 0, 1, so vertices (i, 0) and (i, 1) are joined by
// two edges (j = 0 -> 1 and j = 1 -> 2 = 0) for every i.
std::vector<std::array<Index, 4>> ringOfTwo(int n) {
  std::vector<std::array<Index, 4>> q;
  auto id = [&](int i, int j) { return Index((j % 2) * n + (i % n)); };
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < n; ++i)
      q.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  return q;
}

std::optional<SurfacePoint> anywhere(Index q, const std::array<double, 4>& w) {
  return SurfacePoint{q, Vec3(w[0], w[1], w[2] + w[3])};
}

TEST(DoubleEdges, RingOfTwoQuadsAroundGetsOneSheet) {
  const int n = 5;
  const auto quads = ringOfTwo(n);
  EXPECT_FALSE(edgeManifold(quads));
  const DoubleEdgeSplit s = splitDoubleEdges(quads, 2 * n, anywhere);
  ASSERT_TRUE(s.ok);
  EXPECT_EQ(s.doubledPairs, n);
  EXPECT_EQ(s.sheets, 1);  // one chord crosses all n pairs
  EXPECT_EQ(s.addedQuads, n);
  EXPECT_EQ(Index(s.newPoints.size()), n);
  ASSERT_EQ(Index(s.quads.size()), 3 * n);
  EXPECT_TRUE(edgeManifold(s.quads));
  // The n x 3 torus grid: every vertex in 4 quads, Euler characteristic 0.
  std::map<Index, int> valence;
  for (const auto& q : s.quads)
    for (Index v : q) ++valence[v];
  EXPECT_EQ(Index(valence.size()), 3 * n);
  for (auto [v, k] : valence) EXPECT_EQ(k, 4) << "vertex " << v;
  PolyMesh m;
  m.positions.assign(3 * n, Vec3::Zero());
  for (const auto& q : s.quads) m.addFace({q[0], q[1], q[2], q[3]});
  const TopologyStats t = analyzeTopology(m);
  EXPECT_TRUE(t.manifold());
  EXPECT_EQ(t.eulerCharacteristic, 0);
  EXPECT_EQ(t.genus, 1);
}

TEST(DoubleEdges, UndecidedPairingOrUnlocatedPointIsRefused) {
  // 2 x 2: every pair is doubled, the fans around every vertex are ambiguous.
  const DoubleEdgeSplit a = splitDoubleEdges(ringOfTwo(2), 4, anywhere);
  EXPECT_FALSE(a.ok);
  EXPECT_TRUE(a.quads.empty());
  const DoubleEdgeSplit b = splitDoubleEdges(
      ringOfTwo(4), 8,
      [](Index, const std::array<double, 4>&) { return std::optional<SurfacePoint>(); });
  EXPECT_FALSE(b.ok);
  EXPECT_EQ(b.doubledPairs, 4);
  EXPECT_TRUE(b.quads.empty());
  // A manifold grid: nothing to split.
  std::vector<std::array<Index, 4>> grid;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      auto id = [](int x, int y) { return Index(y * 4 + x); };
      grid.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  EXPECT_TRUE(edgeManifold(grid));
  const DoubleEdgeSplit c = splitDoubleEdges(grid, 16, anywhere);
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.doubledPairs, 0);
}

// The torus map with 8 units around the long way and 2 around the tube.
ParamMesh tubeOfTwo() {
  return testmaps::torus(32, 8, 0.25, 0.25, Vec2(0.3, 0.1));
}

TEST(Extract, TubeTwoUnitsAroundGetsASheetAndItsLoops) {
  const ParamMesh map = tubeOfTwo();
  const ExtractResult r = extractQuadMesh(map);
  EXPECT_TRUE(r.stats.complete());
  EXPECT_EQ(r.stats.doubledEdgePairs, 8);
  EXPECT_EQ(r.stats.sheetQuads, 8);  // the 8 x 2 grid becomes 8 x 3
  EXPECT_EQ(r.stats.quads, 24);
  EXPECT_EQ(r.stats.nonManifoldQuads, 0);
  const TopologyStats t = analyzeTopology(r.quads);
  EXPECT_TRUE(t.manifold());
  EXPECT_EQ(t.eulerCharacteristic, 0);
  // The sheet's vertices (after the 16 grid points) are midpoints of unit edges: one
  // coordinate an integer, the other a half-integer.
  ASSERT_EQ(r.quads.numVertices(), 24);
  for (Index v = 16; v < 24; ++v) {
    const SurfacePoint& p = r.vertexLocation[v];
    Vec2 uv = Vec2::Zero();
    for (int k = 0; k < 3; ++k) uv += p.bary[k] * map.uv[3 * p.face + k];
    const Vec2 frac(uv.x() - std::floor(uv.x()), uv.y() - std::floor(uv.y()));
    const bool uHalf = std::fabs(frac.x() - 0.5) < 1e-9, vHalf = std::fabs(frac.y() - 0.5) < 1e-9;
    const bool uInt = std::fabs(frac.x()) < 1e-9 || std::fabs(frac.x() - 1) < 1e-9;
    const bool vInt = std::fabs(frac.y()) < 1e-9 || std::fabs(frac.y() - 1) < 1e-9;
    EXPECT_TRUE((uHalf && vInt) || (uInt && vHalf)) << "vertex " << v << " at " << uv.transpose();
  }
  // Each pair's grid line closes after 2 units around the tube, as a path of triangles.
  ASSERT_EQ(Index(r.doubledEdgeLoops.size()), 8);
  for (const GridLoop& loop : r.doubledEdgeLoops) {
    EXPECT_DOUBLE_EQ(loop.translation.norm(), 2.0);
    EXPECT_GE(Index(loop.crossed.size()), 8);  // at least once around the 8 faces of a column
  }
}

TEST(Extract, WithoutSheetsTheDoubledQuadsAreDroppedButTheLoopsFound) {
  ExtractOptions o;
  o.splitDoubleEdges = false;
  const ExtractResult r = extractQuadMesh(tubeOfTwo(), o);
  EXPECT_FALSE(r.stats.complete());
  EXPECT_EQ(r.stats.nonManifoldQuads, 16);
  EXPECT_EQ(r.stats.quads, 0);
  EXPECT_EQ(r.stats.sheetQuads, 0);
  EXPECT_EQ(Index(r.doubledEdgeLoops.size()), 8);
}

}  // namespace
}  // namespace rmiq::extract
