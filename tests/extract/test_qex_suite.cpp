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
// with ExtractOptions::coneCopyWeight = 0.4. duck_miq_4 matches exactly; the rest, difference
// by difference, with which side is right (rmiq check / qmeval on both meshes; both are
// INVALID on duck_qc_8, 3 folded quads each, the map's own fold-overs):
//
// How QEx places a vertex (read from its source, reproduced in the weight 0.4): its traces
// reverse at fold curves and end at another copy of their start, and at cones with
// "missing" directions (a floating-point angle-sum estimate) it adds zero-length edges
// between copies. Its faces thus hold several copies of one grid point; a postprocess merges
// copies with the same local uv within a face and places the result at their average
// weighted by the copy's degree in that merge multigraph, +1 for its lowest-index copy. A
// face copy F joined to a cone copy C in two faces gives 3F + 2C (w = 0.4; exact on all 10
// such vertices of duck_miq_4, 8 of 10 of duck_qc_8, 10 of 13 of duck_miq_16). The degrees come from QEx's traced faces, which
// our open faces (cell unions) do not reproduce inside fold-overs: duck_qc_8's cone copies
// g22 and g7 each lie in exactly one of our open faces with their partner, QEx gives g22
// weight 2 and g7 weight 0. Matching them would take QEx's tracing and its inexact valence
// estimate, which we do not adopt (no epsilon decisions).
//  - placement only (same faces otherwise): duck_qc_8 reference vertices 27, 33 (QEx: F
//    alone), 53 (QEx: 4:4:3 of three cone copies, residual 4e-8 of the diagonal), 213;
//    duck_miq_16 reference 1, 9, 37. Neither side is "right": the map is not injective
//    there, so no position is the preimage; QEx's averages of copies up to 0.06 diagonal
//    apart lie off the surface, ours with w = 0 lie on it (vertexLocation always does).
//  - duck_qc_8 +1 V +1 F (ours 167 and 227 for reference 124): QEx has a doublet there
//    (vertex 211 of valence 2, quads [211 124 156 150] and [124 211 150 149] sharing two
//    edges) and a valence-6 vertex 124; we have two vertices and no doublet (qmeval valence
//    histogram: ours 3:16 4:252 5:8, QEx 2:1 3:16 4:249 5:8 6:1). Ours is right.
//  - duck_miq_16 +1 V +1 F (ours 33 and 41 for reference 25): the same, QEx's doublet is
//    vertex 48. Ours is right. (Reference 1 = ours 0 is a doublet in both: map quads.)
//  - duck_miq_16 reference 9/37 was 3 quads of ours through 2 extra vertices, a doublet of
//    our fold tiling; dissolveFoldDoublets now gives QEx's one quad (placement differs).
// rmiq check: duck_miq_16 ours VALID (QEx: 1 folded quad); duck_qc_8 ours and QEx 3 folded
// each (ours 1 with w = 0). RMIQ_QEX_STRICT=1 asserts the full match (fails on both).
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
  // The full match: RMIQ_QEX_STRICT=1 (fails on duck_qc_8 and duck_miq_16, see above).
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
