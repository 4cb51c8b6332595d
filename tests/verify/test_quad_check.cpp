// SPDX-License-Identifier: MIT
// `check` on known-valid and known-broken quad meshes built in code.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mesh/examples.h"
#include "tests/verify/test_meshes.h"
#include "verify/quad_check.h"
#include "verify/reference_surface.h"

using namespace rmiq;
using namespace rmiq::testing;
using verify::checkQuadMesh;

namespace {

TriMesh triangulate(const PolyMesh& q) {
  TriMesh t;
  t.positions = q.positions;
  for (Index f = 0; f < q.numFaces(); ++f)
    for (Index i = 1; i + 1 < q.degree(f); ++i)
      t.faces.push_back({q.face(f)[0], q.face(f)[i], q.face(f)[i + 1]});
  return t;
}

verify::QuadCheckOptions fast() {
  verify::QuadCheckOptions o;
  o.samples = 5000;
  return o;
}

}  // namespace

TEST(QuadCheck, ValidGrid) {
  const auto r = checkQuadMesh(quadGrid(5), nullptr, fast());
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.quads, 25);
  EXPECT_EQ(r.topology.boundaryLoops, 1);
  EXPECT_EQ(r.topology.eulerCharacteristic, 1);
  EXPECT_EQ(r.irregularInterior, 0);
  EXPECT_EQ(r.irregularBoundary, 4);  // the four corners have valence 2
  EXPECT_DOUBLE_EQ(r.sjMin, 1.0);
}

TEST(QuadCheck, ValidTorusAgainstItsTriangulation) {
  const PolyMesh q = quadTorus(16, 8);
  const TriMesh ref = triangulate(q);
  const auto r = checkQuadMesh(q, &ref, fast());
  EXPECT_TRUE(r.valid) << (r.reasons.empty() ? "" : r.reasons[0]);
  EXPECT_EQ(r.topology.genus, 1);
  EXPECT_EQ(r.irregularInterior, 0);
  EXPECT_EQ(r.flippedQuads, 0);
  EXPECT_TRUE(r.topologyMatches);
  EXPECT_LT(r.hausdorffRel, 0.01);  // bilinear quads vs one diagonal: small, not zero
}

TEST(QuadCheck, FoldedQuad) {
  PolyMesh q = quadGrid(3);
  q.positions[5] = Vec3(2.5, 2.5, 0);  // vertex (1,1) pushed across its quad's diagonal
  const auto r = checkQuadMesh(q, nullptr, fast());
  EXPECT_FALSE(r.valid);
  EXPECT_GE(r.foldedQuads, 1);
  // badQuads lists exactly the folded ones: those with a corner of scaled Jacobian <= 0.
  EXPECT_EQ(static_cast<Index>(r.badQuads.size()), r.foldedQuads);
  for (Index f = 0; f < q.numFaces(); ++f)
    EXPECT_EQ(std::count(r.badQuads.begin(), r.badQuads.end(), f),
              verify::quadScaledJacobian(q, f) <= 0 ? 1 : 0)
        << f;
}

TEST(QuadCheck, FlippedAgainstReference) {
  const PolyMesh q = quadTorus(12, 6);
  const TriMesh ref = triangulate(q);
  PolyMesh reversed = q;
  for (Index f = 0; f < q.numFaces(); ++f)
    std::reverse(reversed.corners.begin() + q.faceStart[f],
                 reversed.corners.begin() + q.faceStart[f + 1]);
  const auto r = checkQuadMesh(reversed, &ref, fast());
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.flippedQuads, q.numFaces());
  EXPECT_EQ(r.foldedQuads, 0);  // convex, only mirrored: only the reference sees it
  ASSERT_EQ(static_cast<Index>(r.badQuads.size()), q.numFaces());  // each once, ascending
  for (Index f = 0; f < q.numFaces(); ++f) EXPECT_EQ(r.badQuads[f], f);
}

TEST(QuadCheck, NonQuadNonManifoldAndTopologyMismatch) {
  PolyMesh tri = quadGrid(2);
  tri.addFace({0, 1, 4});
  auto r = checkQuadMesh(tri, nullptr, fast());
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.nonQuadFaces, 1);

  PolyMesh fin = quadGrid(2);  // a third quad on the interior edge (1,4)
  fin.positions.emplace_back(1, 0, 1);
  fin.positions.emplace_back(1, 1, 1);
  fin.addFace({1, 4, 10, 9});
  r = checkQuadMesh(fin, nullptr, fast());
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.topology.nonManifoldEdges, 1);

  const PolyMesh q = quadTorus(12, 6);
  const TriMesh ref = triangulate(q);
  PolyMesh holed;
  holed.positions = q.positions;
  for (Index f = 1; f < q.numFaces(); ++f) holed.addFace(q.face(f), q.face(f) + 4);
  r = checkQuadMesh(holed, &ref, fast());
  EXPECT_FALSE(r.valid);
  EXPECT_FALSE(r.topologyMatches);
  EXPECT_EQ(r.topology.boundaryLoops, 1);
}

TEST(QuadCheck, DegenerateAndHausdorff) {
  PolyMesh q = quadGrid(2);
  q.positions[4] = q.positions[3];  // collapses two quads' edge: zero-length, repeated positions
  q.corners[1] = q.corners[0];      // face 0 repeats a vertex
  auto r = checkQuadMesh(q, nullptr, fast());
  EXPECT_GE(r.degenerateFaces, 1);
  EXPECT_FALSE(r.valid);

  // A cube scaled by 1.1 against the unit cube: Hausdorff attained at a corner, 0.05 * sqrt(3).
  const TriMesh unit = examples::cube(1);
  PolyMesh big = splitIntoQuads(toPolyMesh(unit));
  for (Vec3& p : big.positions) p *= 1.1;
  r = checkQuadMesh(big, &unit, fast());
  EXPECT_NEAR(r.hausdorff, 0.05 * std::sqrt(3.0), 1e-12);
  EXPECT_TRUE(r.valid);
}

// QuadCheckOptions::distances: with IfValid an invalid mesh is judged the same without its
// sampled distances, a valid one gets exactly the distances of the full check; Skip (the
// remesher's attempts) gives the same verdict, and measureDistances afterwards (on the result
// the remesher returns) the same numbers.
TEST(QuadCheck, DistancesIfValidOrSkipped) {
  const TriMesh unit = examples::cube(1);
  PolyMesh big = splitIntoQuads(toPolyMesh(unit));
  for (Vec3& p : big.positions) p *= 1.1;
  verify::QuadCheckOptions o = fast();
  const auto full = checkQuadMesh(big, &unit, o);
  o.distances = verify::QuadCheckOptions::Distances::IfValid;
  const auto lazy = checkQuadMesh(big, &unit, o);
  ASSERT_TRUE(full.valid && lazy.valid);
  EXPECT_TRUE(full.distancesMeasured && lazy.distancesMeasured);
  EXPECT_EQ(lazy.hausdorff, full.hausdorff);
  EXPECT_EQ(lazy.meanDistanceRel, full.meanDistanceRel);

  PolyMesh reversed = big;  // every quad mirrored: flipped against the cube
  for (Index f = 0; f < big.numFaces(); ++f)
    std::reverse(reversed.corners.begin() + big.faceStart[f],
                 reversed.corners.begin() + big.faceStart[f + 1]);
  const auto flippedFull = checkQuadMesh(reversed, &unit, fast());
  const auto flippedLazy = checkQuadMesh(reversed, &unit, o);
  EXPECT_FALSE(flippedLazy.valid);
  EXPECT_EQ(flippedLazy.reasons, flippedFull.reasons);
  EXPECT_EQ(flippedLazy.badQuads, flippedFull.badQuads);
  EXPECT_TRUE(flippedFull.distancesMeasured);
  EXPECT_GT(flippedFull.hausdorff, 0.0);
  EXPECT_FALSE(flippedLazy.distancesMeasured);
  EXPECT_EQ(flippedLazy.hausdorff, 0.0);

  o.distances = verify::QuadCheckOptions::Distances::Skip;
  auto later = checkQuadMesh(big, &unit, o);
  EXPECT_TRUE(later.valid);
  EXPECT_EQ(later.reasons, full.reasons);
  EXPECT_FALSE(later.distancesMeasured);
  EXPECT_EQ(later.hausdorff, 0.0);
  verify::measureDistances(big, verify::ReferenceSurface(unit), o, later);
  EXPECT_TRUE(later.distancesMeasured);
  EXPECT_EQ(later.hausdorff, full.hausdorff);
  EXPECT_EQ(later.hausdorffRel, full.hausdorffRel);
  EXPECT_EQ(later.meanDistanceRel, full.meanDistanceRel);
}

// A quad whose centroid is as far from two opposite sheets of the surface (a plate 2 thick,
// the centroid in its middle plane): the sum of their normals cancels, the quad's side of the
// surface is undetermined, and it is not accepted. Closest to one sheet it is judged by that
// sheet's normal: kept with the surface's orientation, flagged against it.
TEST(QuadCheck, AgainstSurfaceWhenOppositeSheetsTie) {
  TriMesh plate = examples::cube(4);
  for (Vec3& p : plate.positions) p = Vec3(20 * p.x(), 20 * p.y(), 2 * p.z());  // z in [-1, 1]
  const verify::ReferenceSurface surface(plate);
  PolyMesh q;
  // A vertical quad through the plate (x in [0.3, 1.3], y = 0.2): centroid z = 0, 1 from both.
  q.positions = {{0.3, 0.2, 1}, {1.3, 0.2, 1}, {1.3, 0.2, -1}, {0.3, 0.2, -1}};
  q.addFace({0, 1, 2, 3});
  EXPECT_TRUE(verify::quadAgainstSurface(q, 0, surface.bvh, surface.diagonal));
  // Lying on the top face (z = 1, outward normal +z), counter-clockwise seen from above.
  PolyMesh top;
  top.positions = {{0.3, 0.2, 1}, {1.3, 0.2, 1}, {1.3, 1.2, 1}, {0.3, 1.2, 1}};
  top.addFace({0, 1, 2, 3});
  EXPECT_FALSE(verify::quadAgainstSurface(top, 0, surface.bvh, surface.diagonal));
  // 0.1 above it (off the surface, the bottom sheet 2.1 away): still judged by the top face.
  PolyMesh above = top;
  for (Vec3& p : above.positions) p.z() += 0.1;
  EXPECT_FALSE(verify::quadAgainstSurface(above, 0, surface.bvh, surface.diagonal));
  PolyMesh reversed = top;
  std::reverse(reversed.corners.begin(), reversed.corners.end());
  EXPECT_TRUE(verify::quadAgainstSurface(reversed, 0, surface.bvh, surface.diagonal));
}
