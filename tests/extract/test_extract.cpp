// SPDX-License-Identifier: MIT
// Extraction on integer-grid maps built in code (tests/extract/test_maps.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <map>
#include <string>

#include "extract/extract.h"
#include "extract/fold_holes.h"
#include "mesh/io.h"
#include "tests/extract/test_maps.h"
#include "verify/quad_check.h"

namespace rmiq::extract {
namespace {

// Pure quad, valid per checkQuadMesh against the map's triangle mesh, same Euler characteristic.
verify::QuadCheckReport expectValidQuadMesh(const ExtractResult& r, const ParamMesh& map) {
  verify::QuadCheckOptions o;
  o.samples = 2000;
  const verify::QuadCheckReport q = verify::checkQuadMesh(r.quads, &map.mesh, o);
  EXPECT_TRUE(r.stats.complete()) << r.stats.unclosedFaces << " unclosed faces";
  EXPECT_EQ(q.nonQuadFaces, 0);
  EXPECT_EQ(q.quads, r.stats.quads);
  EXPECT_TRUE(q.valid) << (q.reasons.empty() ? "" : q.reasons.front());
  EXPECT_EQ(q.topology.eulerCharacteristic, q.refEulerCharacteristic);
  EXPECT_EQ(q.flippedQuads, 0);
  EXPECT_EQ(r.stats.flippedTriangles, 0);
  EXPECT_EQ(r.stats.mergedGridPoints, 0);
  return q;
}

TEST(Extract, FlatSquareGivesTheGrid) {
  for (int n : {1, 3, 7}) {
    // 10 x 10 mesh cells onto [0, n]^2: grid points inside triangles, on edges and on vertices.
    const ParamMesh map = testmaps::flatSquare(10, n);
    const ExtractResult r = extractQuadMesh(map);
    const verify::QuadCheckReport q = expectValidQuadMesh(r, map);
    EXPECT_EQ(r.stats.quads, n * n);
    EXPECT_EQ(r.quads.numVertices(), (n + 1) * (n + 1));
    EXPECT_EQ(q.topology.eulerCharacteristic, 1);
    EXPECT_EQ(q.topology.boundaryLoops, 1);
    EXPECT_EQ(q.irregularInterior, 0);
    // Quad vertices are the grid points: on the unit square at multiples of 1/n.
    for (const Vec3& p : r.quads.positions) {
      EXPECT_NEAR(p.x() * n, std::round(p.x() * n), 1e-12);
      EXPECT_NEAR(p.y() * n, std::round(p.y() * n), 1e-12);
    }
  }
}

TEST(Extract, GridPointsExactlyOnVerticesAndEdges) {
  // Scale 2 on 4 cells: every mesh vertex is a grid point... and scale 8 on 4 cells puts
  // grid points on edge midpoints and on the diagonals; iso-lines run along mesh edges.
  for (int scale : {4, 8}) {
    const ParamMesh map = testmaps::flatSquare(4, scale);
    const ExtractResult r = extractQuadMesh(map);
    expectValidQuadMesh(r, map);
    EXPECT_EQ(r.stats.quads, scale * scale);
    EXPECT_EQ(r.stats.gridPointsOnVertices, 25);
    if (scale == 8) {
      EXPECT_EQ(r.stats.gridPointsOnEdges, 2 * 4 * 5 + 16);
    }
  }
  // An offset that is exact in binary keeps grid points off vertices but on edges.
  const ParamMesh map = testmaps::flatSquare(4, 4, Vec2(0.5, 0.0));
  const ExtractResult r = extractQuadMesh(map, {});
  EXPECT_EQ(r.stats.quads, 12);  // 3 full columns of 4; the two half columns do not close
  EXPECT_EQ(r.stats.unclosedFaces, 8);
}

TEST(Extract, TorusGivesQuadTorus) {
  // 48 x 24 vertex grid onto [0, 36] x [0, 12] with an offset: no grid point on a vertex.
  const ParamMesh map = testmaps::torus(48, 24, 0.75, 0.5, Vec2(0.3, 0.1));
  const ExtractResult r = extractQuadMesh(map);
  const verify::QuadCheckReport q = expectValidQuadMesh(r, map);
  EXPECT_EQ(r.stats.quads, 36 * 12);
  EXPECT_EQ(r.quads.numVertices(), 36 * 12);
  EXPECT_EQ(q.topology.eulerCharacteristic, 0);
  EXPECT_EQ(q.irregularInterior, 0);
  EXPECT_EQ(r.stats.seamEdges, 48 + 24);
  EXPECT_EQ(r.stats.cones, 0);
  EXPECT_EQ(r.stats.gridPointsOnVertices, 0);
}

TEST(Extract, CubeHasEightValenceThreeCorners) {
  for (auto [subdiv, m] : std::map<int, int>{{4, 3}, {3, 3}, {2, 4}}) {
    const ParamMesh map = testmaps::cube(subdiv, m);
    const ExtractResult r = extractQuadMesh(map);
    const verify::QuadCheckReport q = expectValidQuadMesh(r, map);
    EXPECT_EQ(r.stats.quads, 6 * m * m);
    EXPECT_EQ(r.quads.numVertices(), 6 * m * m + 2);
    EXPECT_EQ(q.topology.eulerCharacteristic, 2);
    EXPECT_EQ(r.stats.cones, 8);
    EXPECT_EQ(q.irregularInterior, 8);
    EXPECT_EQ(q.interiorValence.at(3), 8);
    EXPECT_GT(r.stats.rotationHistogram[1] + r.stats.rotationHistogram[3], 0);
  }
}

TEST(Extract, NoisyTransitionsAreMadeExact) {
  // The torus map with noise of 1e-9 on every corner: seams and cones no longer hold
  // exactly in double; the sanitising pass recovers them.
  ParamMesh map = testmaps::torus(24, 12, 0.5, 0.5, Vec2(0.25, 0.25));
  for (size_t c = 0; c < map.uv.size(); ++c) map.uv[c] += Vec2(1e-9 * std::sin(double(c)), 1e-9 * std::cos(double(c)));
  const ExtractResult r = extractQuadMesh(map);
  expectValidQuadMesh(r, map);
  EXPECT_EQ(r.stats.quads, 12 * 6);
  ParamMesh cube = testmaps::cube(3, 3);
  for (size_t c = 0; c < cube.uv.size(); ++c) cube.uv[c] += Vec2(1e-10 * std::sin(3.0 * c), 1e-10 * std::cos(5.0 * c));
  const ExtractResult rc = extractQuadMesh(cube);
  expectValidQuadMesh(rc, cube);
  EXPECT_EQ(rc.stats.quads, 54);
  EXPECT_EQ(rc.stats.nonIntegerCones, 0);
}

TEST(Extract, FlippedTriangleIsReportedNotFatal) {
  ParamMesh map = testmaps::flatSquare(8, 4);
  // Push the centre vertex across the far edge of one of its triangles.
  const Index centre = 4 * 9 + 4;
  Index flipped = 0;
  for (double d = 0.3; d <= 1.5 && flipped == 0; d += 0.1) {
    ParamMesh m = map;
    testmaps::moveVertexUv(m, centre, Vec2(d, 0.37 * d));
    if (testmaps::countFlipped(m) == 1) map = m, flipped = 1;
  }
  ASSERT_EQ(flipped, 1);
  const ExtractResult r = extractQuadMesh(map);
  EXPECT_EQ(r.stats.flippedTriangles, 1);
  EXPECT_GT(r.stats.quads, 0);
  EXPECT_LE(r.stats.quads, 16);
  if (!r.stats.complete()) {
    ASSERT_FALSE(r.stats.unclosed.empty());
    EXPECT_GE(r.stats.unclosed[0].triangle, 0);
  }
}

TEST(Extract, DegenerateMapDoesNotCrash) {
  // Every corner at the same point: nothing to extract, no crash.
  ParamMesh map = testmaps::flatSquare(3, 1);
  for (Vec2& t : map.uv) t = Vec2(0.5, 0.5);
  const ExtractResult r = extractQuadMesh(map);
  EXPECT_EQ(r.stats.quads, 0);
  EXPECT_EQ(r.stats.degenerateTriangles, map.mesh.numFaces());
}

// The configuration of duck_miq_16 (shared/qex-suite): the quad (16, 14, 2, 17) tiled by one
// map quad and two fold quads through two extra vertices, 18 a doublet (valence 2) and 6 one
// after the first merge. Dissolving them leaves the one quad QEx gives; a doublet of two map
// quads (40, 41) is kept.
TEST(FoldHoles, DoubletsOfFoldTilingsAreDissolved) {
  std::vector<std::array<Index, 4>> quads = {{17, 55, 9, 16}, {18, 17, 16, 6}, {40, 41, 42, 43},
                                             {40, 43, 44, 41}, {16, 14, 2, 6},  {18, 6, 2, 17}};
  EXPECT_EQ(dissolveFoldDoublets(quads, 4), 2);
  ASSERT_EQ(quads.size(), 4u);
  std::array<Index, 4> q = quads[1];
  std::rotate(q.begin(), std::min_element(q.begin(), q.end()), q.end());
  EXPECT_EQ(q, (std::array<Index, 4>{2, 17, 16, 14}));
  EXPECT_EQ(quads[2], (std::array<Index, 4>{40, 41, 42, 43}));
  EXPECT_EQ(quads[3], (std::array<Index, 4>{40, 43, 44, 41}));
}

}  // namespace
}  // namespace rmiq::extract

namespace rmiq::extract {
namespace {
// With RMIQ_EXTRACT_DUMP_DIR set, writes the test maps (OBJ with vt) so that
// `rmiq extract`, `rmiq check` and qmeval can be run on them from the shell.
TEST(Extract, DumpMapsForExternalCheck) {
  const char* dir = std::getenv("RMIQ_EXTRACT_DUMP_DIR");
  if (!dir) GTEST_SKIP() << "RMIQ_EXTRACT_DUMP_DIR not set";
  const std::string d(dir);
  writeParamMeshObj(d + "/square_7.obj", testmaps::flatSquare(10, 7));
  writeParamMeshObj(d + "/square_8_on_edges.obj", testmaps::flatSquare(4, 8));
  writeParamMeshObj(d + "/torus.obj", testmaps::torus(48, 24, 0.75, 0.5, Vec2(0.3, 0.1)));
  writeParamMeshObj(d + "/cube_4_3.obj", testmaps::cube(4, 3));
  writeParamMeshObj(d + "/cube_2_4.obj", testmaps::cube(2, 4));
}
}  // namespace
}  // namespace rmiq::extract
