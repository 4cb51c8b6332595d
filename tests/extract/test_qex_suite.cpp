// SPDX-License-Identifier: MIT
// The reference suite: real MIQ / QuadCover maps of a 20k-triangle duck and the quad
// meshes the reference extractor QEx made from them (shared/qex-suite). Skipped
// when the folder is absent.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "extract/extract.h"
#include "mesh/io.h"
#include "mesh/prepare.h"
#include "tests/extract/mesh_compare.h"
#include "verify/quad_check.h"

namespace rmiq::extract {
namespace {

const std::string kSuite = std::string(RMIQ_SHARED_DIR) + "/qex-suite/";

// What we reach against QEx (vertices and faces of both, matched vertices, identical faces),
// with ExtractOptions::coneCopyWeight = 0.4 (QEx's placement of a merged grid point
// with a copy on a cone, measured on these references). duck_miq_4 matches exactly.
// duck_qc_8 / duck_miq_16 keep residual differences, all at clusters of cones inside
// fold-overs (MIQ/QuadCover greedy rounding puts several cones within one or two grid
// squares): (a) 2 merged classes (qc_8: grid points 63 and 69) that QEx places at the
// copy F itself, not at 0.6 F + 0.4 C; their cone copy lies ~0.06 of the diagonal away,
// a different spot of the surface; (b) vertices where 2-3 cones and several copies meet,
// which QEx places at points that are no 2-point blend of copies (residual > 50e-6 diag
// for every pair); (c) duck_qc_8 has one vertex and one quad more than QEx, duck_miq_16
// three of each. Face by face (RMIQ_QEX_DUMP_DIR), every extra pair sits at an open face
// covering its square twice (fold_holes.h) whose corner sets have one grid point P at two
// opposite corners (k, k+2) and 2-3 copies at another corner. We tile it with two quads
// [.., P, ..] and [P, ..] sharing the edge at P; QEx merges two of the copies at one
// corner into one vertex X and keeps one quad: its second sheet is [P, X, P, .] (zero
// area, dropped), so P is left with valence 2 (qc_8: reference vertex 211 next to 124;
// miq_16: reference 48 next to 25, and 37 where the collapse also removes one of our
// vertices). Not yet reproduced: every double-covered group of the suite (5 more, where
// QEx agrees with our two quads) has the same corner-set structure, so the criterion is
// not in the corner sets; the merged copies lie in different charts, 2-10 units apart.
struct Expected {
  const char* name;
  Index vertices, faces, matchedVertices, commonFaces;
};
constexpr Expected kExpected[] = {
    {"duck_miq_4", 1075, 1073, 1075, 1073},
    {"duck_miq_16", 59, 57, 52, 39},
    {"duck_qc_8", 276, 274, 268, 248},
};

class QexSuite : public ::testing::TestWithParam<Expected> {};

TEST_P(QexSuite, MatchesReference) {
  const Expected& e = GetParam();
  const std::string param = kSuite + e.name + "_param.obj", quad = kSuite + e.name + "_quad.obj";
  if (!std::filesystem::exists(param) || !std::filesystem::exists(quad)) GTEST_SKIP() << "no " << param;
  const ParamMesh map = prepareParamMesh(readMeshFile(param));
  ExtractOptions options;
  options.coneCopyWeight = 0.4;
  if (const char* w = std::getenv("RMIQ_QEX_CONE_WEIGHT")) options.coneCopyWeight = std::atof(w);
  const ExtractResult r = extractQuadMesh(map, options);
  // Our quads and, per vertex, its triangle, barycentric coordinates and UV (in that
  // triangle's chart), for comparing with the reference face by face.
  if (const char* dir = std::getenv("RMIQ_QEX_DUMP_DIR")) {
    writePolyMesh(std::string(dir) + "/" + e.name + "_ours.obj", r.quads);
    std::FILE* f = std::fopen((std::string(dir) + "/" + e.name + "_ours_loc.txt").c_str(), "w");
    for (const SurfacePoint& l : r.vertexLocation) {
      Vec2 uv = Vec2::Zero();
      for (int k = 0; k < 3; ++k) uv += l.bary[k] * map.uv[3 * l.face + k];
      std::fprintf(f, "%d %.17g %.17g %.17g %.17g %.17g\n", l.face, l.bary[0], l.bary[1], l.bary[2], uv.x(), uv.y());
    }
    std::fclose(f);
  }
  const PolyMesh ref = readMeshFile(quad).mesh;
  const double tol = 1e-6 * boundingBoxDiagonal(ref.positions);
  const testing::MeshComparison c = testing::compareMeshes(r.quads, ref, tol);
  const ExtractStats& s = r.stats;
  std::printf("[%s] ours %d V %d F | reference %d V %d F | matched %d V, %d F (%d any orientation) | "
              "flipped %d, unclosed %d, merged %d, fold groups %d (%d quads), blended %d, grid points %d\n",
              e.name, c.verticesA, c.facesA, c.verticesB, c.facesB, c.matchedVertices, c.commonFaces,
              c.commonFacesAnyOrientation, s.flippedTriangles, s.unclosedFaces, s.mergedGridPoints,
              s.closedFoldGroups, s.foldQuads, s.blendedVertices, s.gridPoints);
  for (size_t i = 0; i < c.unmatchedA.size() && i < 8; ++i) {
    const Vec3& p = r.quads.positions[c.unmatchedA[i]];
    std::printf("  ours unmatched %d at %.6g %.6g %.6g\n", c.unmatchedA[i], p.x(), p.y(), p.z());
  }
  for (size_t i = 0; i < c.unmatchedB.size() && i < 8; ++i) {
    const Vec3& p = ref.positions[c.unmatchedB[i]];
    std::printf("  ref unmatched %d at %.6g %.6g %.6g\n", c.unmatchedB[i], p.x(), p.y(), p.z());
  }
  for (size_t i = 0; i < s.unclosed.size() && i < 8; ++i)
    std::printf("  unclosed at triangle %d (%.6g %.6g %.6g), corners %d, conflict %d\n", s.unclosed[i].triangle,
                s.unclosed[i].position.x(), s.unclosed[i].position.y(), s.unclosed[i].position.z(),
                s.unclosed[i].cornersFound, int(s.unclosed[i].rotationConflict));
  for (Index f = 0; f < r.quads.numFaces(); ++f) ASSERT_EQ(r.quads.degree(f), 4);
  EXPECT_GT(s.flippedTriangles, 0);
  // No holes: every open face closes (double covers at fold-overs too, fold_holes.h),
  // and the quad mesh has the input's topology.
  EXPECT_EQ(s.unclosedFaces, 0);
  EXPECT_EQ(s.nonManifoldQuads, 0);
  const verify::QuadCheckReport q = verify::checkQuadMesh(r.quads, &map.mesh);
  EXPECT_EQ(q.topology.eulerCharacteristic, q.refEulerCharacteristic);
  EXPECT_EQ(q.topology.boundaryLoops, q.refBoundaryLoops);
  EXPECT_TRUE(q.topologyMatches) << (q.topologyMismatch.empty() ? "" : q.topologyMismatch.front());
  // (No assertion on flipped quads: the references have folded quads themselves, and the
  // QEx placement (coneCopyWeight) folds one on duck_miq_16; with w = 0 there are none.)
  // The reference match, exactly as far as it is reached (kExpected).
  EXPECT_EQ(c.verticesA, e.vertices);
  EXPECT_EQ(c.facesA, e.faces);
  if (!std::getenv("RMIQ_QEX_CONE_WEIGHT")) {
    EXPECT_EQ(c.matchedVertices, e.matchedVertices);
    EXPECT_EQ(c.commonFaces, e.commonFaces);
  }
  // The full match on every case: RMIQ_QEX_STRICT=1 (fails on duck_qc_8 and duck_miq_16, see above).
  if (std::getenv("RMIQ_QEX_STRICT")) {
    EXPECT_EQ(c.verticesA, c.verticesB);
    EXPECT_EQ(c.facesA, c.facesB);
    EXPECT_EQ(c.matchedVertices, c.verticesB);
    EXPECT_EQ(c.commonFaces, c.facesB);
    EXPECT_TRUE(q.valid);
  }
}

// The placement option moves vertices only: same counts and faces with the default (w = 0).
TEST(QexSuiteOnSurface, PlacementDoesNotChangeTopology) {
  const std::string param = kSuite + "duck_miq_4_param.obj";
  if (!std::filesystem::exists(param)) GTEST_SKIP() << "no " << param;
  const ParamMesh map = prepareParamMesh(readMeshFile(param));
  ExtractOptions qex;
  qex.coneCopyWeight = 0.4;
  const ExtractResult a = extractQuadMesh(map), b = extractQuadMesh(map, qex);
  ASSERT_EQ(a.quads.numFaces(), b.quads.numFaces());
  ASSERT_EQ(a.quads.numVertices(), b.quads.numVertices());
  EXPECT_EQ(a.stats.blendedVertices, 0);
  EXPECT_GT(b.stats.blendedVertices, 0);
  for (Index f = 0; f < a.quads.numFaces(); ++f)
    for (Index k = 0; k < 4; ++k) EXPECT_EQ(a.quads.face(f)[k], b.quads.face(f)[k]);
}

INSTANTIATE_TEST_SUITE_P(Reference, QexSuite, ::testing::ValuesIn(kExpected),
                         [](const ::testing::TestParamInfo<Expected>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace rmiq::extract
