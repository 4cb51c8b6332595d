// SPDX-License-Identifier: MIT
// The whole pipeline through the one-call API remesh::remesh (stages 1-9): on the built-in
// meshes (closed, with sharp features, with one and two boundaries) at a coarse and a fine
// size the result is a verified pure quad mesh of the input's topology on an integer-grid map
// without flipped triangles; the greedy baselines fail where rmiq does not; and a size that
// cannot be reached is reported as a larger scale, not as an invalid result; and the paper's
// random spheres (Fig. 7) give valid maps whose quads are valid on the sphere.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

#include "mesh/error.h"
#include "mesh/examples.h"
#include "mesh/io.h"
#include "mesh/prepare.h"
#include "mesh/topology.h"
#include "param/local_sizing.h"
#include "param/relaxed.h"
#include "param/rounding.h"
#include "remesh/remesh.h"
#include "tests/support/front.h"
#include "verify/map_check.h"

using namespace rmiq;

namespace {

remesh::RemeshOptions fastOptions(double edgeRel) {
  remesh::RemeshOptions o;
  o.sizing.edgeRel = edgeRel;
  o.miqp.timeLimit = 5;
  o.check.samples = 5000;
  return o;
}

struct Timed {
  remesh::RemeshResult r;
  double seconds = 0;
};

Timed run(const TriMesh& mesh, const remesh::RemeshOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  Timed out{remesh::remesh(mesh, o), 0};
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

// The verdict and everything it is made of, checked one by one.
void expectValidRemesh(const TriMesh& input, const remesh::RemeshResult& r,
                       const std::string& label) {
  EXPECT_TRUE(r.valid) << label << ": " << r.message;
  const TopologyStats in = analyzeTopology(toPolyMesh(input));

  // Pure quad mesh.
  ASSERT_GT(r.quads.numFaces(), 0) << label;
  Index nonQuads = 0;
  for (Index f = 0; f < r.quads.numFaces(); ++f) nonQuads += r.quads.degree(f) != 4;
  EXPECT_EQ(nonQuads, 0) << label;
  EXPECT_TRUE(r.quadCheck.valid) << label << ": "
                                 << (r.quadCheck.reasons.empty() ? ""
                                                                 : r.quadCheck.reasons.front());
  EXPECT_EQ(r.quadCheck.nonQuadFaces, 0) << label;
  EXPECT_EQ(r.quadCheck.degenerateFaces, 0) << label;
  EXPECT_EQ(r.quadCheck.foldedQuads, 0) << label;
  EXPECT_TRUE(r.quadCheck.hasReference) << label;
  EXPECT_EQ(r.quadCheck.flippedQuads, 0) << label;
  EXPECT_TRUE(r.quadCheck.topologyMatches) << label;

  // Same topology as the input, computed here from the quads themselves.
  const TopologyStats out = analyzeTopology(r.quads);
  EXPECT_TRUE(out.manifold()) << label;
  EXPECT_TRUE(out.orientable) << label;
  EXPECT_EQ(out.inconsistentEdges, 0) << label;
  EXPECT_EQ(out.eulerCharacteristic, in.eulerCharacteristic) << label;
  EXPECT_EQ(out.genus, in.genus) << label;
  EXPECT_EQ(out.boundaryLoops, in.boundaryLoops) << label;
  EXPECT_EQ(out.components, in.components) << label;
  EXPECT_EQ(r.quadCheck.topology.eulerCharacteristic, in.eulerCharacteristic) << label;

  // The integer-grid map it was extracted from.
  EXPECT_TRUE(r.mapCheck.valid) << label << ": "
                                << (r.mapCheck.reasons.empty() ? "" : r.mapCheck.reasons.front());
  EXPECT_EQ(r.mapCheck.flippedTriangles, 0) << label;
  EXPECT_EQ(r.mapCheck.degenerateTriangles, 0) << label;
  EXPECT_EQ(r.mapCheck.nonIntegerTranslations, 0) << label;
  EXPECT_EQ(r.mapCheck.nonIntegerCones, 0) << label;
  EXPECT_TRUE(r.integer.valid) << label;
  EXPECT_TRUE(r.extractStats.complete()) << label;
  EXPECT_GE(r.stats.scale, 1.0) << label;
  EXPECT_GE(r.stats.attempts, 1) << label;
}

struct Case {
  const char* mesh;
  double edgeRel;
};
std::string caseName(const ::testing::TestParamInfo<Case>& info) {
  return std::string(info.param.mesh) + "_" +
         std::to_string(static_cast<int>(std::round(info.param.edgeRel * 100)));
}

class RemeshTest : public ::testing::TestWithParam<Case> {};

TEST_P(RemeshTest, VerifiedQuadMeshOfTheInputTopology) {
  const Case c = GetParam();
  const TriMesh mesh = examples::byName(c.mesh);
  const Timed x = run(mesh, fastOptions(c.edgeRel));
  const std::string label = std::string(c.mesh) + " edge-rel " + std::to_string(c.edgeRel);
  expectValidRemesh(mesh, x.r, label);
  std::printf(
      "[remesh] %s: %d quads (requested %.0f), %d cones, %d separators, scale %.3g, %d attempts, "
      "stop %s, "
      "gap %.3g, Hausdorff %.3g; %.2f s\n",
      label.c_str(), static_cast<int>(x.r.quads.numFaces()), x.r.stats.requestedQuads,
      static_cast<int>(x.r.stats.cones), static_cast<int>(x.r.stats.separators), x.r.stats.scale,
      x.r.stats.attempts, x.r.integer.stats.stop.c_str(), x.r.integer.gap,
      x.r.quadCheck.hausdorffRel, x.seconds);
}

INSTANTIATE_TEST_SUITE_P(BuiltIn, RemeshTest,
                         ::testing::Values(Case{"sphere", 0.2}, Case{"sphere", 0.02},
                                           Case{"torus", 0.2}, Case{"torus", 0.02},
                                           Case{"genus3", 0.2}, Case{"genus3", 0.02},
                                           Case{"cube", 0.2}, Case{"cube", 0.02}, Case{"disk", 0.2},
                                           Case{"disk", 0.02}, Case{"cylinder", 0.2},
                                           Case{"cylinder", 0.02}),
                         caseName);

// Greedy rounding (the baselines of the paper's Table 1) against rmiq on the same mesh and
// size. On the icosphere at edge-rel 0.3 (about 11 quads, 8 cones of valence 3 close to each
// other in grid units) the plain seamless relaxation has no flipped triangle, so every flip of
// the baselines comes from the rounding itself: QuadCover rounds all cones and translations at
// once and MIQ one by one, neither looks at the triangles, and both fold the map (found by a
// scan over the built-in meshes at edge-rel 0.1-0.5: QuadCover 30, MIQ 3 flipped triangles).
// rmiq keeps the orientation constraints (4) and the separators (5) in every relaxation of the
// branch and bound, so at the very same size (scale 1) it returns a valid integer-grid map:
// no flipped or degenerate triangle (exact), every cone on an integer point, and the cones
// still distinct vertices of their own valence (in a map with only positive triangles two
// cones cannot share a grid point), hence a valid quad mesh.
TEST(Remesh, GreedyRoundingFoldsWhereRmiqStaysValid) {
  const double edgeRel = 0.3;
  const TriMesh mesh = examples::sphere();
  const dtest::Front f = dtest::front(mesh, true, 1);  // the front stages as remesh runs them
  const param::RelaxedMap plain = dtest::relax(f, edgeRel, false);
  ASSERT_EQ(plain.status, solver::QpStatus::Optimal) << plain.message;
  ASSERT_TRUE(plain.flips.faces.empty()) << "the flips below must come from the rounding";
  for (auto method : {param::RoundingMethod::QuadCover, param::RoundingMethod::Miq}) {
    const param::RoundedMap m = param::roundIntegers(plain, f.layout, method);
    const param::FlipCount flips = param::countFlips(m.uv);
    EXPECT_FALSE(flips.faces.empty()) << "baseline " << static_cast<int>(method);
    // The exact checker of stage 9 agrees: not an integer-grid map without flips.
    const verify::MapCheckReport check = verify::checkMap(ParamMesh{f.mesh, m.uv});
    EXPECT_GT(check.flippedTriangles + check.degenerateTriangles, 0)
        << "baseline " << static_cast<int>(method);
    std::printf("[baseline] sphere edge-rel %.2f, %s: %d flipped, %d degenerate triangles\n",
                edgeRel, method == param::RoundingMethod::QuadCover ? "QuadCover" : "MIQ",
                static_cast<int>(flips.flipped), static_cast<int>(flips.degenerate));
  }

  const Timed x = run(mesh, fastOptions(edgeRel));
  const auto& r = x.r;
  expectValidRemesh(mesh, r, "sphere edge-rel 0.3");
  EXPECT_EQ(r.stats.scale, 1.0) << "rmiq must not need a larger size where the baselines fold";
  EXPECT_EQ(r.mapCheck.flippedTriangles + r.mapCheck.degenerateTriangles, 0);
  EXPECT_EQ(param::countFlips(r.integerMap.uv).faces.size(), 0u);
  // Every cone of the field survives as its own vertex of the map, on an integer point.
  EXPECT_EQ(static_cast<Index>(r.mapCheck.cones.size()), r.stats.cones);
  for (const auto& cone : r.mapCheck.cones)
    EXPECT_TRUE(cone.integer) << "cone vertex " << cone.vertex;
  EXPECT_TRUE(r.mapCheck.gaussBonnetOk);
  std::printf("[rmiq] sphere edge-rel %.2f: %d quads, %d cones, scale %.3g; %.2f s\n", edgeRel,
              static_cast<int>(r.quads.numFaces()), static_cast<int>(r.stats.cones), r.stats.scale,
              x.seconds);
}

// A size the surface cannot carry: the genus-3 plate (32 cones) at edge-rel 0.3 asks for a
// handful of quads, fewer than its cones and handles need. The separators push the cones
// apart (and the primal heuristic scales the grid if rounding still fails); the result is
// valid with more quads than requested, and the stats say how many were asked for.
TEST(Remesh, UnreachableSizeGivesAValidMeshWithMoreQuads) {
  const TriMesh mesh = examples::genus(3);
  remesh::RemeshOptions o = fastOptions(0.3);
  o.miqp.timeLimit = 10;  // the heuristic may take 3x this; a loaded machine needs the margin
  const Timed x = run(mesh, o);
  const auto& r = x.r;
  expectValidRemesh(mesh, r, "genus3 edge-rel 0.3");
  EXPECT_GE(r.stats.scale, 1.0);
  EXPECT_GT(r.stats.requestedQuads, 0.0);
  EXPECT_GT(static_cast<double>(r.quads.numFaces()), r.stats.requestedQuads);
  std::printf("[remesh] genus3 edge-rel 0.3: %d quads (requested %.0f), scale %.3g; %.2f s\n",
              static_cast<int>(r.quads.numFaces()), r.stats.requestedQuads, r.stats.scale,
              x.seconds);
}

// At a coarse size opposite cones closer than half the target edge length cancel
// (RemeshOptions::dipoleTargetFraction): genus(3) at edge-rel 0.4 has 4 such pairs of its 32
// cones. Both results are valid with the input's topology; the one with the pairs cancelled
// has fewer cones and irregular vertices (each cone is one, Poincare-Hopf: 4 chi in quarters).
TEST(Remesh, ConesCloserThanHalfTheTargetCancelAtCoarseSizes) {
  const TriMesh mesh = examples::genus(3);
  remesh::RemeshOptions o = fastOptions(0.4);
  o.miqp.timeLimit = 10;
  o.dipoleTargetFraction = 0;
  const auto kept = remesh::remesh(mesh, o);
  o.dipoleTargetFraction = 0.5;
  const auto cancelled = remesh::remesh(mesh, o);
  expectValidRemesh(mesh, kept, "genus3 edge-rel 0.4, the field's cones");
  expectValidRemesh(mesh, cancelled, "genus3 edge-rel 0.4, close pairs cancelled");
  EXPECT_EQ(kept.stats.cancelledDipoles, 0);
  EXPECT_GT(cancelled.stats.cancelledDipoles, 0);
  EXPECT_EQ(cancelled.stats.cones + 2 * cancelled.stats.cancelledDipoles, kept.stats.cones);
  const auto irregular = [](const remesh::RemeshResult& r) {
    return r.quadCheck.irregularInterior + r.quadCheck.irregularBoundary;
  };
  EXPECT_LT(irregular(cancelled), irregular(kept));
  // Valence sum: sum over the vertices of (4 - valence) = 4 chi on a closed quad mesh.
  for (const auto* r : {&kept, &cancelled}) {
    long quarters = 0;
    for (const auto& [valence, count] : r->quadCheck.interiorValence)
      quarters += static_cast<long>(4 - valence) * count;
    EXPECT_EQ(quarters, 4 * (-4));
  }
  std::printf("[remesh] genus3 edge-rel 0.4: %d -> %d cones, %d -> %d quads\n",
              static_cast<int>(kept.stats.cones), static_cast<int>(cancelled.stats.cones),
              static_cast<int>(kept.quads.numFaces()),
              static_cast<int>(cancelled.quads.numFaces()));
}

// The paper's Fig. 7: the 254-vertex sphere with every vertex moved to a random point of the
// unit cube (a crumpled, self-intersecting surface; about 180 cones), remeshed at edge-rel 0.05,
// and the quad mesh "mapped back onto the sphere to better inspect the result": stages 1-7 run
// on the random positions, the quads are placed on (and checked against) the sphere the
// positions came from (RemeshOptions::inspectionSurface). Without sharp edges: most edges of
// the crumpled surface are sharper than 35 degrees, and the paper's experiment has none. The
// map is valid, the quad mesh on the sphere too, with the sphere's Euler characteristic.
TEST(Remesh, RandomSphereOfThePaper) {
  const TriMesh sphere = examples::randomSphereBase();
  for (std::uint64_t seed : {1, 2, 3, 4}) {
    const TriMesh mesh = examples::randomSphere(seed);
    ASSERT_EQ(mesh.faces, sphere.faces);
    remesh::RemeshOptions o = fastOptions(0.05);
    o.miqp.timeLimit = 10;
    o.features.detectSharpEdges = false;
    o.singularities.dipoleEdges = 0;  // the paper's experiment: the field's cones as they are
    o.inspectionSurface = &sphere;
    const Timed x = run(mesh, o);
    const auto& r = x.r;
    const std::string label = "random sphere " + std::to_string(seed) + " edge-rel 0.05";
    expectValidRemesh(sphere, r, label);
    EXPECT_TRUE(r.stats.onInspectionSurface) << label;
    EXPECT_EQ(r.quadCheck.topology.eulerCharacteristic, 2) << label;
    EXPECT_EQ(analyzeTopology(r.quads).eulerCharacteristic, 2) << label;
    EXPECT_GT(r.stats.cones, 150) << label;
    // Every quad vertex is on the sphere's triangles (within the distance check's samples).
    EXPECT_LT(r.quadCheck.hausdorffRel, 0.02) << label;
    std::printf(
        "[remesh] %s: %d cones (%d split), %d quads, %d irregular vertices, scale %.3g, %d "
        "attempts, SJ min %.3f, %d folded before untangling; %.2f s\n",
        label.c_str(), static_cast<int>(r.stats.cones), static_cast<int>(r.stats.splitCones),
        static_cast<int>(r.quads.numFaces()),
        static_cast<int>(r.quadCheck.irregularInterior + r.quadCheck.irregularBoundary),
        r.stats.scale, r.stats.attempts, r.quadCheck.sjMin,
        static_cast<int>(r.stats.foldedBeforeUntangling), x.seconds);
  }
}

// An inspection surface must have the input's faces: another mesh is refused before any stage.
TEST(Remesh, InspectionSurfaceOfOtherConnectivityIsRefused) {
  const TriMesh mesh = examples::randomSphere(1), other = examples::sphere(2);
  remesh::RemeshOptions o = fastOptions(0.05);
  o.inspectionSurface = &other;
  try {
    remesh::remesh(mesh, o);
    FAIL() << "expected Mismatch";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Mismatch) << e.what();
  }
}

}  // namespace

// Non-uniform sizing (per-vertex edge lengths, 3x finer on the upper half of the sphere):
// with per-vertex sizing the integer search minimizes E3 (the overlay energy against each
// input triangle's own target, paper Sec. 3.2) instead of E4; the result is valid and its
// quads follow the sizing.
TEST(Remesh, NonUniformSizingUsesE3AndFollowsTheSizing) {
  const TriMesh mesh = examples::sphere();
  const double diag = boundingBoxDiagonal(mesh.positions);
  remesh::RemeshOptions o = fastOptions(0.1);
  for (const Vec3& p : mesh.positions)
    o.sizing.vertexSizing.push_back((p.z() > 0 ? 0.04 : 0.12) * diag);
  const Timed x = run(mesh, o);
  const auto& r = x.r;
  expectValidRemesh(mesh, r, "sphere with non-uniform sizing");
  EXPECT_EQ(r.stats.energy, "E3");
  Index upper = 0, lower = 0;
  for (Index f = 0; f < r.quads.numFaces(); ++f) {
    double z = 0;
    for (Index i = 0; i < 4; ++i) z += r.quads.positions[r.quads.face(f)[i]].z();
    (z > 0 ? upper : lower) += 1;
  }
  // Edge lengths 3x apart would be 9x the quads per area, but a flat metric with the
  // sphere's 8 cones can only change its density slowly: ask for clearly more, 1.5x.
  EXPECT_GT(2 * upper, 3 * lower) << upper << " quads on the fine half, " << lower
                                  << " on the coarse";
  std::printf("[remesh] sphere, sizing 0.04 / 0.12: %d quads above, %d below (E3); %.2f s\n",
              static_cast<int>(upper), static_cast<int>(lower), x.seconds);
}

// Holes closer together than the requested size (the perforated plate: five holes 0.04 apart,
// edge-rel 0.2 asks for quads of 0.21): by default the target is refined around them
// (param/local_sizing.h) and the integer search minimizes E3; the result is valid with the
// input's topology and the same as that sizing given by the caller. Without local sizing the
// uniform size is valid too (the map stretches the strips between the square holes), and it
// is the result when the refined run has none.
TEST(Remesh, HolesCloserThanTheSizeGetATargetRefinedAroundThem) {
  const TriMesh mesh = examples::perforatedPlate();
  const Connectivity conn(mesh);
  const remesh::RemeshOptions o = fastOptions(0.2);
  const double h = 0.2 * boundingBoxDiagonal(mesh.positions);
  const param::LocalSizing local = param::boundaryLoopSizing(mesh, conn, h, o.localSizing);
  ASSERT_FALSE(local.vertexSizing.empty());

  const remesh::RemeshResult d = remesh::remesh(mesh, o);
  expectValidRemesh(mesh, d, "plate, defaults");
  EXPECT_TRUE(d.stats.localSizingTried);
  EXPECT_EQ(d.stats.energy, "E3");
  EXPECT_EQ(d.stats.localSizingVertices, local.refinedVertices);
  EXPECT_NEAR(d.stats.localSizingMinEdgeLength, local.minEdgeLength, 1e-15);
  EXPECT_NEAR(d.stats.uniformEdgeLength, h, 1e-12);
  EXPECT_LT(d.stats.requestedEdgeLength, h);  // the mean target of the faces

  EXPECT_NEAR(d.stats.localSizingBaseEdgeLength, h, 1e-12);
  // The retry at a finer uniform part (after a result at scale > localSizingRetryAboveScale)
  // replaces the result only with fewer quads: at scale 1 it is the same run.
  remesh::RemeshOptions always = o;
  always.localSizingRetryAboveScale = 0;
  const remesh::RemeshResult a = remesh::remesh(mesh, always);
  expectValidRemesh(mesh, a, "plate, retried");
  ASSERT_EQ(d.stats.scale, 1.0);
  EXPECT_EQ(a.quads.numFaces(), d.quads.numFaces());
  EXPECT_NEAR(a.stats.localSizingBaseEdgeLength, h, 1e-12);
  EXPECT_EQ(a.stats.localSizingVertices, local.refinedVertices);

  remesh::RemeshOptions given = o;
  given.sizing.vertexSizing = local.vertexSizing;
  const remesh::RemeshResult l = remesh::remesh(mesh, given);
  expectValidRemesh(mesh, l, "plate, the same sizing given");
  EXPECT_FALSE(l.stats.localSizingTried);  // a caller's sizing is taken as it is
  EXPECT_EQ(l.stats.uniformEdgeLength, 0.0);
  EXPECT_EQ(l.quads.numFaces(), d.quads.numFaces());

  remesh::RemeshOptions uniformOnly = o;
  uniformOnly.localSizing.enabled = false;
  const remesh::RemeshResult u = remesh::remesh(mesh, uniformOnly);
  expectValidRemesh(mesh, u, "plate, uniform size");
  EXPECT_FALSE(u.stats.localSizingTried);
  EXPECT_EQ(u.stats.localSizingVertices, 0);
  EXPECT_EQ(u.stats.energy, "E4");
  // A refined run without a valid result (here: its map would need more quads than the
  // budget allows, about 87 against the uniform size's 7 at scale 1) gives way to the uniform
  // size.
  remesh::RemeshOptions budget = o;
  budget.miqp.maxQuads = 50;
  const remesh::RemeshResult b = remesh::remesh(mesh, budget);
  expectValidRemesh(mesh, b, "plate, refined run over the quad budget");
  EXPECT_TRUE(b.stats.localSizingTried);
  EXPECT_EQ(b.stats.localSizingVertices, 0);
  EXPECT_EQ(b.stats.localSizingBaseEdgeLength, 0.0);
  EXPECT_EQ(b.stats.energy, "E4");
  EXPECT_EQ(b.quads.numFaces(), u.quads.numFaces());
  std::printf(
      "[remesh] plate edge-rel 0.2: refined around the holes %d quads (scale %g, down to "
      "%.3f at %d vertices), uniform %d (scale %g)\n",
      static_cast<int>(d.quads.numFaces()), d.stats.scale, local.minEdgeLength,
      static_cast<int>(local.refinedVertices), static_cast<int>(u.quads.numFaces()), u.stats.scale);
}

// deckel (../shared, skipped when absent) at edge-rel 0.1: a few quads fold or flip at one
// scale (one over a thin rim at scale 2, measured) and the uniform ladder then needs a grid
// twice as fine everywhere (2939 quads at scale 4). With the target refined around those
// quads only, the result must be valid, of the input's topology, with fewer quads. Where
// another machine's last bits give no such attempt, the test says so and skips.
TEST(Remesh, AFewFoldedQuadsGetATargetRefinedAroundThemOnly) {
  const std::string path = std::string(RMIQ_SHARED_DIR) + "/meshes/deckel_input.off";
  if (!std::ifstream(path)) GTEST_SKIP() << path << " not found";
  const PreparedMesh prepared = prepareTriMesh(readMeshFile(path));
  remesh::RemeshOptions o = remesh::frontEndDefaults();
  o.sizing.edgeRel = 0.1;
  o.miqp.timeLimit = 30;  // as `rmiq remesh` (some of its searches stop on time)
  remesh::RemeshOptions off = o;
  off.refineAroundFolds = false;
  const remesh::RemeshResult u = remesh::remesh(prepared.mesh, off);
  ASSERT_TRUE(u.valid) << u.message;
  EXPECT_FALSE(u.stats.foldRefined);
  if (u.stats.foldedAt.empty() ||
      static_cast<Index>(u.stats.foldedAt.size()) > o.foldRefinementMaxQuads ||
      u.stats.scale < 2 * u.stats.foldedAtScale)
    GTEST_SKIP() << "no attempt failed by a few folded quads before a grid twice as fine ("
                 << u.stats.foldedAt.size() << " quads at scale " << u.stats.foldedAtScale
                 << ", valid at " << u.stats.scale << ")";
  const remesh::RemeshResult r = remesh::remesh(prepared.mesh, o);
  expectValidRemesh(prepared.mesh, r, "deckel 0.1, refined around the folds");
  EXPECT_LE(r.quads.numFaces(), u.quads.numFaces());
  EXPECT_EQ(r.stats.foldRefined, r.quads.numFaces() < u.quads.numFaces());
  EXPECT_EQ(r.stats.energy, r.stats.foldRefined ? "E3" : u.stats.energy);
  std::printf(
      "[remesh] deckel 0.1: %d quads folded at scale %g, valid at %g with %d quads; "
      "refined around them: %d quads (scale %g)\n",
      static_cast<int>(u.stats.foldedAt.size()), u.stats.foldedAtScale, u.stats.scale,
      static_cast<int>(u.quads.numFaces()), static_cast<int>(r.quads.numFaces()), r.stats.scale);
}

// Scan noise (examples::noisySphere: 544 "sharp" edges in pieces, 1.08 chain ends per sharp
// edge) is recognised before any field: the run with the sharp edges is not started, the one
// without them is the result (one relaxed stage, not two), valid and marked as without sharp
// features. With the prediction off, the run with them comes first and the result is the same
// kind (without them), after two relaxed stages or more.
TEST(Remesh, ScanNoiseSharpEdgesAreDroppedBeforeTheFirstField) {
  const TriMesh mesh = examples::noisySphere();
  // Relaxed stages over all runs of one call (stats.stageSeconds has the returned run's only).
  int relaxedStages = 0;
  auto counting = [&](remesh::RemeshOptions o) {
    o.onStage = [&](const std::string& stage, double) { relaxedStages += stage == "relaxed"; };
    return o;
  };
  const Timed predicted = run(mesh, counting(fastOptions(0.2)));
  expectValidRemesh(mesh, predicted.r, "noisy sphere edge-rel 0.2");
  EXPECT_TRUE(predicted.r.stats.sharpFeaturesDropped);
  EXPECT_EQ(predicted.r.stats.sharpEdges, 0);
  EXPECT_EQ(relaxedStages, 1);  // the run with the sharp edges was not started
  remesh::RemeshOptions o = fastOptions(0.2);
  o.noisySharpFragmentation = std::numeric_limits<double>::infinity();
  relaxedStages = 0;
  const Timed tested = run(mesh, counting(o));
  expectValidRemesh(mesh, tested.r, "noisy sphere edge-rel 0.2, no prediction");
  EXPECT_TRUE(tested.r.stats.sharpFeaturesDropped);
  EXPECT_GE(relaxedStages, 2);  // with them first, then without
  std::printf(
      "[remesh] noisy sphere edge-rel 0.2: %d quads, %.2f s predicted; %d quads, %.2f s "
      "and %d relaxed stages without the prediction\n",
      static_cast<int>(predicted.r.quads.numFaces()), predicted.seconds,
      static_cast<int>(tested.r.quads.numFaces()), tested.seconds, relaxedStages);
}

// RemeshOptions::searchAhead: the next attempt's search runs on the second thread while an
// attempt is untangled and checked. The torus at edge-rel 0.45 takes two attempts (the second
// at the same scale with a grid loop row): the second attempt takes the search started during
// the first (before its untangling: the loop row makes the next attempt certain). Started
// before every untangling (searchAheadAfterSweeps 0), the one started during the second attempt,
// for a third that does not follow, is cancelled. Quads, map, search statistics and log lines
// are those of the run without it.
TEST(Remesh, SearchAheadChangesNothingButWhenTheSearchRuns) {
  const TriMesh mesh = examples::torus();
  auto withLog = [](std::vector<std::string>& lines, bool ahead, int afterSweeps) {
    remesh::RemeshOptions o = remesh::frontEndDefaults();
    o.sizing.edgeRel = 0.45;
    o.check.samples = 5000;
    o.searchAhead = ahead;
    o.searchAheadAfterSweeps = afterSweeps;
    o.miqp.log = [&lines](const std::string& line) {
      if (line.rfind("the search of this attempt ran", 0) == 0) return;  // only with it
      std::string kept;                                                  // without the seconds
      for (size_t i = 0; i < line.size(); ++i) {
        size_t j = i;
        while (j < line.size() &&
               (std::isdigit(static_cast<unsigned char>(line[j])) || line[j] == '.'))
          ++j;
        if (j > i && line.compare(j, 2, " s") == 0)
          i = j + 1;
        else
          kept += line[i];
      }
      lines.push_back(kept);
    };
    return o;
  };
  std::vector<std::string> logAlone;
  const remesh::RemeshResult b = remesh::remesh(mesh, withLog(logAlone, false, 0));
  ASSERT_GE(b.stats.attempts, 2);
  // (With other last bits, e.g. a build without -march=native, the second attempt can be the
  // next scale instead of the loop row: the search ahead is then started after the sweeps.)
  std::printf("[remesh] torus edge-rel 0.45: %d attempts, %d grid loop rows\n", b.stats.attempts,
              static_cast<int>(b.stats.gridLoopRows));
  EXPECT_EQ(b.stats.searchesAhead, 0);
  EXPECT_GT(logAlone.size(), 10u);
  for (int afterSweeps : {0, 2}) {
    const std::string label =
        "torus edge-rel 0.45, search ahead after " + std::to_string(afterSweeps) + " sweeps";
    std::vector<std::string> logAhead;
    const remesh::RemeshResult a = remesh::remesh(mesh, withLog(logAhead, true, afterSweeps));
    expectValidRemesh(mesh, a, label);
    EXPECT_EQ(a.stats.attempts, b.stats.attempts) << label;
    EXPECT_EQ(a.stats.searchesAheadTaken, a.stats.attempts - 1) << label;
    if (afterSweeps == 0)
      EXPECT_EQ(a.stats.searchesAhead, a.stats.attempts) << label;  // the last one cancelled
    else
      EXPECT_GE(a.stats.searchesAhead, a.stats.searchesAheadTaken) << label;
    EXPECT_EQ(a.quads.positions, b.quads.positions) << label;
    EXPECT_EQ(a.quads.corners, b.quads.corners) << label;
    EXPECT_EQ(a.quads.faceStart, b.quads.faceStart) << label;
    EXPECT_EQ(a.integerMap.uv, b.integerMap.uv) << label;
    EXPECT_EQ(a.integer.objective, b.integer.objective) << label;
    EXPECT_EQ(a.integer.stats.nodes, b.integer.stats.nodes) << label;
    EXPECT_EQ(logAhead, logAlone) << label;
  }
}

// The torus at edge-rel 0.45: the map at scale 1.41 has a grid line that closes after 2 units
// around the tube, so two grid points are joined by two edges. The search is run again at the
// same scale with that loop at least 3 units long (RemeshOptions::maxGridLoopRounds).
TEST(Remesh, ShortHandleLoopsAreLengthenedAtTheSameScale) {
  const TriMesh mesh = examples::torus();
  remesh::RemeshOptions o = remesh::frontEndDefaults();
  o.sizing.edgeRel = 0.45;
  o.check.samples = 5000;
  const Timed x = run(mesh, o);
  expectValidRemesh(mesh, x.r, "torus edge-rel 0.45");
  EXPECT_GT(x.r.stats.gridLoopRows, 0);
  remesh::RemeshOptions finer = o;
  finer.maxGridLoopRounds = 0;
  const Timed y = run(mesh, finer);
  expectValidRemesh(mesh, y.r, "torus edge-rel 0.45 without loop rows");
  EXPECT_EQ(y.r.stats.gridLoopRows, 0);
  std::printf(
      "[remesh] torus edge-rel 0.45: %d quads at scale %.3g with %d loop rows, %d sheet "
      "quads (%.2f s); without loop rows %d quads at scale %.3g, %d sheet quads (%.2f s)\n",
      int(x.r.quads.numFaces()), x.r.stats.scale, int(x.r.stats.gridLoopRows),
      int(x.r.extractStats.sheetQuads), x.seconds, int(y.r.quads.numFaces()), y.r.stats.scale,
      int(y.r.extractStats.sheetQuads), y.seconds);
}

// RemeshOptions::replacementQuadBudget: the crumpled random sphere (vertices at random points
// of a cube) at edge-rel 0.45 is valid with a few hundred quads in the run with its sharp
// edges; the run without them and the retry around the folds can only replace that result
// with fewer quads. Without the budget they climbed to 30186 and 2M quads (468 s for the same
// result); with it no attempt of any run goes past about twice the result's quads.
TEST(Remesh, RetriesStopShortOfMoreQuadsThanTheResultTheyCouldReplace) {
  const TriMesh mesh = examples::randomSphere(1);
  remesh::RemeshOptions o = remesh::frontEndDefaults();
  o.sizing.edgeRel = 0.45;
  o.miqp.timeLimit = 2;
  o.check.samples = 3000;
  std::vector<long> attemptQuads;  // of every attempt of every run
  o.miqp.log = [&](const std::string& line) {
    const size_t at = line.find("attempt "), colon = line.find(": ");
    if (at == 0 && colon != std::string::npos)
      attemptQuads.push_back(std::stol(line.substr(colon + 2)));
  };
  const Timed x = run(mesh, o);
  expectValidRemesh(mesh, x.r, "random sphere edge-rel 0.45");
  ASSERT_GE(attemptQuads.size(), 2u);
  const long most = *std::max_element(attemptQuads.begin(), attemptQuads.end());
  // (2 x the default budget: an attempt that ran had at most about budget x Q; without the
  // budget, and the search capped at 20000 quads, an attempt had 15108.)
  ASSERT_EQ(o.replacementQuadBudget, 2);
  EXPECT_LE(most, 4 * x.r.quads.numFaces());
  std::printf(
      "[remesh] random sphere edge-rel 0.45: %d quads, %d attempts in all, at most %ld "
      "quads; %.2f s\n",
      static_cast<int>(x.r.quads.numFaces()), static_cast<int>(attemptQuads.size()), most,
      x.seconds);
}

// A result valid only on a grid s times finer than the target is tried once more with the
// target sqrt(s) times finer (RemeshOptions::finerTargetAboveScale) and replaced only by
// clearly fewer quads. genus(3) at edge-rel 0.45 is valid at scale 2 (38 quads), its retry at
// the target sqrt 2 times finer has more: the result stays the first run's, bit for bit; with
// any valid retry kept, the result is the retry's, its sizes relative to the requested target.
TEST(Remesh, AResultOnAMuchFinerGridIsTriedAtAFinerTarget) {
  const TriMesh mesh = examples::genus(3);
  remesh::RemeshOptions o = fastOptions(0.45);
  o.finerTargetAboveScale = 0;
  const remesh::RemeshResult first = remesh::remesh(mesh, o);
  expectValidRemesh(mesh, first, "genus3 edge-rel 0.45");
  ASSERT_GE(first.stats.scale, 2.0 * (1 - 1e-9));  // (the case needs a climb)
  EXPECT_EQ(first.stats.finerTargetFactor, 0);

  o.finerTargetAboveScale = first.stats.scale * 1.01;  // above the result's scale: no retry
  EXPECT_EQ(remesh::remesh(mesh, o).stats.finerTargetFactor, 0);

  o.finerTargetAboveScale = first.stats.scale;
  const remesh::RemeshResult again = remesh::remesh(mesh, o);
  expectValidRemesh(mesh, again, "genus3 edge-rel 0.45, finer target tried");
  EXPECT_DOUBLE_EQ(again.stats.finerTargetFactor, std::sqrt(first.stats.scale));
  if (again.stats.finerTargetTaken) {
    EXPECT_LT(again.quads.numFaces(), o.finerTargetMaxQuadRatio * first.quads.numFaces());
  } else {  // the first run's result, unchanged
    EXPECT_EQ(again.quads.corners, first.quads.corners);
    EXPECT_EQ(again.quads.positions, first.quads.positions);
    EXPECT_EQ(again.stats.scale, first.stats.scale);
  }

  o.finerTargetMaxQuadRatio = 1e9;  // any valid retry replaces the result
  const remesh::RemeshResult taken = remesh::remesh(mesh, o);
  expectValidRemesh(mesh, taken, "genus3 edge-rel 0.45, finer target kept");
  ASSERT_TRUE(taken.stats.finerTargetTaken);
  EXPECT_EQ(taken.stats.finerTargetQuads, taken.quads.numFaces());
  EXPECT_EQ(taken.stats.requestedEdgeLength, first.stats.requestedEdgeLength);
  EXPECT_EQ(taken.stats.requestedQuads, first.stats.requestedQuads);
  // Its grid relative to the requested target: the retry's scale times the factor.
  EXPECT_GE(taken.stats.scale, taken.stats.finerTargetFactor * (1 - 1e-9));
  EXPECT_NEAR(taken.stats.achievedEdgeLength * taken.stats.scale,
              first.stats.achievedEdgeLength * first.stats.scale,
              0.5 * first.stats.achievedEdgeLength * first.stats.scale);
  std::printf("[remesh] genus3 edge-rel 0.45: %d quads at scale %g; retry at %gx: %d quads\n",
              static_cast<int>(first.quads.numFaces()), first.stats.scale,
              taken.stats.finerTargetFactor, static_cast<int>(taken.quads.numFaces()));
}
