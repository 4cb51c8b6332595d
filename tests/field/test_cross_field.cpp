// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include "field/field_geometry.h"
#include "field/field_io.h"
#include "mesh/error.h"
#include "mesh/examples.h"
#include "mesh/topology.h"
#include "solver/cholesky.h"
#include "tests/field/field_test_util.h"

namespace rmiq::field {
namespace {

using test::runPipeline;

struct Named {
  const char* name;
  TriMesh mesh;
  long chi;
};

std::vector<Named> builtIns() {
  return {{"sphere", examples::sphere(3), 2},
          {"torus", examples::torus(), 0},
          {"genus3", examples::genus(3), -4},
          {"disk", examples::disk(), 1},
          {"cube", examples::cube(), 2},
          {"cylinder", examples::cylinder(), 0},
          {"random-sphere", examples::randomSphere(1), 2}};
}

TEST(CrossField, PoincareHopfOnBuiltInMeshes) {
  for (auto& b : builtIns()) {
    SCOPED_TRACE(b.name);
    const auto p = runPipeline(b.mesh);
    EXPECT_EQ(p.sing.eulerCharacteristic, b.chi);
    EXPECT_EQ(p.sing.quarterSum, 4 * b.chi);
    EXPECT_EQ(test::sumQuarters(p.sing), 4 * b.chi);
    for (const Cone& c : p.sing.cones) {
      EXPECT_NE(c.quarters, 0);
      EXPECT_GT(c.valence, 0);
      EXPECT_EQ(c.valence, (c.boundary ? 2 : 4) - c.quarters);
    }
    EXPECT_LE(maxFeatureMisalignment(p.mesh, *p.conn, p.features, p.field), 1e-9);
  }
}

TEST(CrossField, CubeIsFeatureAlignedWithEightCornerCones) {
  const auto p = runPipeline(examples::cube(8));
  EXPECT_LE(maxFeatureMisalignment(p.mesh, *p.conn, p.features, p.field, /*allEdges=*/true), 1e-9);
  // Flat faces with aligned borders: the smoothest field is constant, so every face is
  // aligned with the cube's axes, not only the constrained ones.
  const auto dirs = fieldDirections(p.mesh, p.field);
  for (const Vec3& d : dirs) EXPECT_NEAR(d.cwiseAbs().maxCoeff(), 1.0, 1e-9);
  ASSERT_EQ(p.sing.cones.size(), 8u);
  for (const Cone& c : p.sing.cones) {
    EXPECT_EQ(c.quarters, 1);
    EXPECT_EQ(c.valence, 3);
    EXPECT_FALSE(c.boundary);
    EXPECT_NEAR(p.mesh.positions[c.vertex].cwiseAbs().minCoeff(), 0.5, 1e-12);
  }
  EXPECT_EQ(p.sing.featureVertices, p.features.featureVertices);  // the 8 corners, nothing more
  EXPECT_EQ(p.sing.featureVertices.size(), 8u);
}

// Boundary-aligned smoothest field on the flat disk: the harmonic extension of the boundary
// values has total index 1 inside (paper-style valence 3 cones), boundary vertices stay regular.
TEST(CrossField, FlatDiskIndexSumIsOne) {
  const auto p = runPipeline(examples::disk());
  EXPECT_EQ(p.sing.quarterSum, 4);
  long interior = 0;
  for (const Cone& c : p.sing.cones)
    if (!c.boundary) interior += c.quarters;
  for (const Cone& c : p.sing.cones) EXPECT_FALSE(c.boundary) << "boundary cone at " << c.vertex;
  EXPECT_EQ(interior, 4);
}

TEST(CrossField, TorusAndSphereWithoutConstraintsUseInverseIteration) {
  const auto s = runPipeline(examples::sphere(3));
  EXPECT_GT(s.field.inverseIterations, 0);
  EXPECT_EQ(s.sing.quarterSum, 8);
  // The smoothest field on the icosphere: only positive cones.
  for (const Cone& c : s.sing.cones) EXPECT_GT(c.quarters, 0);
}

TEST(CrossField, DeterministicAcrossRuns) {
  const auto a = runPipeline(examples::genus(3));
  const auto b = runPipeline(examples::genus(3));
  EXPECT_EQ(a.field.angle, b.field.angle);
  EXPECT_EQ(a.sing.matching, b.sing.matching);
}

TEST(CrossField, CurvatureAlignmentKeepsPoincareHopf) {
  const TriMesh m = examples::torus();
  const Connectivity conn(m);
  const FeatureGraph g = detectFeatures(m, conn);
  CrossFieldOptions o;
  o.curvatureWeight = 1.0;
  const CrossField f = computeCrossField(m, conn, g, o);
  const Singularities s = computeMatchingsAndCones(m, conn, g, f);
  EXPECT_EQ(s.quarterSum, 0);
  // On a torus of revolution the principal directions are the two circle families: the aligned
  // field has no cones.
  EXPECT_TRUE(s.cones.empty()) << s.cones.size() << " cones";
}

TEST(CrossField, UserFieldRoundTrips) {
  const auto p = runPipeline(examples::genus(3));
  const std::string path = std::string(RMIQ_BINARY_DIR) + "/test_field_roundtrip.txt";
  writeCrossField(path, p.mesh, p.field);
  const std::vector<Vec3> dirs = readCrossFieldFile(path);
  std::remove(path.c_str());
  ASSERT_EQ(static_cast<Index>(dirs.size()), p.mesh.numFaces());
  const CrossField user = crossFieldFromDirections(p.mesh, dirs);
  for (Index f = 0; f < p.mesh.numFaces(); ++f)
    EXPECT_NEAR(wrapAngle(user.angle[f] - p.field.angle[f]), 0.0, 1e-12);
  const auto q = runPipeline(p.mesh, {}, {}, &user);
  EXPECT_EQ(q.sing.matching, p.sing.matching);
  EXPECT_EQ(q.sing.quarters, p.sing.quarters);
  ASSERT_EQ(q.sing.cones.size(), p.sing.cones.size());
}

TEST(CrossField, ConeFileRoundTrips) {
  const auto p = runPipeline(examples::cube(4));
  const std::string path = std::string(RMIQ_BINARY_DIR) + "/test_field_cones.txt";
  writeCones(path, p.sing);
  const auto cones = readCones(path);
  std::remove(path.c_str());
  ASSERT_EQ(cones.size(), p.sing.cones.size());
  for (size_t i = 0; i < cones.size(); ++i) {
    EXPECT_EQ(cones[i].vertex, p.sing.cones[i].vertex);
    EXPECT_EQ(cones[i].quarters, p.sing.cones[i].quarters);
    EXPECT_EQ(cones[i].valence, p.sing.cones[i].valence);
  }
  EXPECT_EQ(quarterFraction(1), "1/4");
  EXPECT_EQ(quarterFraction(-2), "-1/2");
  EXPECT_EQ(quarterFraction(-4), "-1");
  EXPECT_EQ(quarterFraction(-5), "-5/4");
}

TEST(CrossField, WrongUserFieldSizeIsRejected) {
  const TriMesh m = examples::sphere(1);
  try {
    crossFieldFromDirections(m, std::vector<Vec3>(3, Vec3(1, 0, 0)));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Mismatch);
  }
}

// A field with a +1 cone (valence 0) must be refused when cones are not split: a flat fan of 12
// triangles around the origin with the "radial" cross d = (cos phi, sin phi) turns by a full
// turn around the center (30 degrees per edge, below the 45 degrees a matching can resolve):
// index 1. Split (the default), one quarter goes to a boundary vertex of the fan.
TEST(CrossField, IndexOneConeIsRefusedUnlessSplit) {
  TriMesh m;
  const int n = 12;
  m.positions.emplace_back(0, 0, 0);
  for (int k = 0; k < n; ++k)
    m.positions.emplace_back(std::cos(2 * kPi * k / n), std::sin(2 * kPi * k / n), 0);
  for (int k = 0; k < n; ++k) m.faces.push_back({0, 1 + k, 1 + (k + 1) % n});
  std::vector<Vec3> dirs;
  for (const auto& t : m.faces) {
    const Vec3 c = (m.positions[t[0]] + m.positions[t[1]] + m.positions[t[2]]) / 3;
    const double phi = std::atan2(c.y(), c.x());
    dirs.emplace_back(std::cos(phi), std::sin(phi), 0);
  }
  const CrossField f = crossFieldFromDirections(m, dirs);
  const Connectivity conn(m);
  const FeatureGraph g = detectFeatures(m, conn);
  SingularityOptions o;
  o.splitCones = false;
  try {
    computeMatchingsAndCones(m, conn, g, f, o);
    FAIL() << "expected Unsupported";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Unsupported);
    EXPECT_NE(std::string(e.what()).find("index 1 "), std::string::npos) << e.what();
  }
  o.refuseNonPositiveValence = false;
  const Singularities s = computeMatchingsAndCones(m, conn, g, f, o);
  EXPECT_EQ(s.quarters[0], 4);
  EXPECT_EQ(s.quarterSum, 4);
  EXPECT_EQ(s.splitCones, 0);

  const Singularities split = computeMatchingsAndCones(m, conn, g, f);
  EXPECT_EQ(split.splitCones, 1);
  EXPECT_EQ(split.quarterMoves, 1);
  EXPECT_EQ(split.quarters[0], 3);  // valence 1
  EXPECT_EQ(split.quarterSum, 4);   // chi = 1
  for (const Cone& c : split.cones) EXPECT_GE(c.valence, 1) << "vertex " << c.vertex;
}

// Paper Fig. 7: random positions, random field. Many cones of valence 1..9, and a consistent
// layout.
TEST(CrossField, RandomSphereRandomFieldGivesManyConesAndAConsistentLayout) {
  const TriMesh m = examples::randomSphere(1);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  CrossField user;
  user.angle.resize(m.numFaces());
  user.constrained.assign(m.numFaces(), 0);
  for (double& a : user.angle) a = angle(rng);
  const auto p = runPipeline(m, {}, {}, &user);
  EXPECT_EQ(p.sing.quarterSum, 8);
  // Our sphere is a UV sphere whose two poles have 18 neighbours; at those two vertices the
  // random geometry (angle sums of many full turns) gives higher valences. Everywhere else the
  // cones have valences 1..9 as in the paper (194 cones there, 188 here).
  std::vector<int> meshValence(m.numVertices(), 0);
  for (const auto& t : m.faces)
    for (Index v : t) ++meshValence[v];
  std::map<int, int> byValence;
  for (const Cone& c : p.sing.cones) {
    EXPECT_GE(c.valence, 1);
    if (meshValence[c.vertex] <= 8) {
      EXPECT_LE(c.valence, 9) << "vertex " << c.vertex;
      ++byValence[c.valence];
    }
  }
  EXPECT_GE(p.sing.cones.size(), 150u);
  EXPECT_EQ(byValence.begin()->first, 1);
  EXPECT_GE(byValence.rbegin()->first, 8);
  EXPECT_GE(byValence.size(), 7u);  // valences 1,2,3,5,6,7,8
  EXPECT_TRUE(checkChartLayout(p.mesh, *p.conn, p.sing, p.layout).empty());
  const TopologyStats t = analyzeTopology(cutMesh(p.mesh, p.layout));
  EXPECT_EQ(t.eulerCharacteristic, 1);
  EXPECT_EQ(t.boundaryLoops, 1);
  EXPECT_EQ(p.layout.cones.size(), p.sing.cones.size());
}

}  // namespace
}  // namespace rmiq::field

namespace rmiq::field {
namespace {

// A flat square grid: four boundary corners of 90 degrees. Each is a feature corner and a
// boundary cone of index 1/4 (one quad at the corner); nothing else is singular.
TEST(CrossField, SquareHasFourBoundaryCornerCones) {
  TriMesh m;
  const int n = 8;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.positions.emplace_back(double(i) / n, double(j) / n, 0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Index a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      m.faces.push_back({a, b, d});
      m.faces.push_back({a, d, c});
    }
  const auto p = test::runPipeline(m);
  EXPECT_LE(maxFeatureMisalignment(p.mesh, *p.conn, p.features, p.field, true), 1e-9);
  ASSERT_EQ(p.sing.cones.size(), 4u);
  for (const Cone& c : p.sing.cones) {
    EXPECT_TRUE(c.boundary);
    EXPECT_EQ(c.quarters, 1);
    EXPECT_EQ(c.valence, 1);
    EXPECT_EQ(p.features.kind[c.vertex], FeatureVertexKind::Corner);
  }
  EXPECT_EQ(p.sing.featureVertices.size(), 4u);
  EXPECT_TRUE(p.layout.cones.empty());
  EXPECT_EQ(p.layout.cutEdges, 0);
  EXPECT_TRUE(checkChartLayout(p.mesh, *p.conn, p.sing, p.layout).empty());
}

TEST(CrossField, SimplicialFallbackAgreesWithDefaultSolver) {
  const TriMesh m = examples::genus(3);
  const Connectivity conn(m);
  const FeatureGraph g = detectFeatures(m, conn);
  CrossFieldOptions o;
  const CrossField a = computeCrossField(m, conn, g, o);
  o.useCholmod = false;
  const CrossField b = computeCrossField(m, conn, g, o);
  EXPECT_EQ(b.solver, "simplicial-ldlt");
  double worst = 0;
  for (Index f = 0; f < m.numFaces(); ++f) {
    const double x = 4 * (a.angle[f] - b.angle[f]);
    worst = std::max(worst, std::abs(wrapAngle(x)));
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_EQ(computeMatchingsAndCones(m, conn, g, a).matching,
            computeMatchingsAndCones(m, conn, g, b).matching);
}

// The two-way split Cholesky (forced on a small mesh) gives the same field and cones as one
// factorization, with genus 3's inverse iteration and the cube's constraints.
TEST(CrossField, SplitCholeskyAgreesWithOneFactorization) {
  if (std::string(solver::SparseCholesky::backend()) != "cholmod-supernodal") GTEST_SKIP();
  for (const TriMesh& m : {examples::genus(3), examples::cube()}) {
    const Connectivity conn(m);
    const FeatureGraph g = detectFeatures(m, conn);
    CrossFieldOptions o;
    const CrossField a = computeCrossField(m, conn, g, o);
    o.cholesky.minSize = 100;
    o.cholesky.maxSeparatorFraction = 0.2;
    const CrossField b = computeCrossField(m, conn, g, o);
    EXPECT_EQ(a.solver, "cholmod-supernodal");
    EXPECT_EQ(b.solver, "cholmod-supernodal-split");
    EXPECT_EQ(a.inverseIterations, b.inverseIterations);
    double worst = 0;
    for (Index f = 0; f < m.numFaces(); ++f)
      worst = std::max(worst, std::abs(wrapAngle(4 * (a.angle[f] - b.angle[f]))));
    EXPECT_LT(worst, 1e-6);
    const Singularities sa = computeMatchingsAndCones(m, conn, g, a);
    const Singularities sb = computeMatchingsAndCones(m, conn, g, b);
    EXPECT_EQ(sa.quarters, sb.quarters);  // the same cones
    // On the cube 48 halfedges around the corner cones get another matching: a flip under a
    // 1e-6 change of the field means the transported crosses there differ by almost exactly
    // half a quarter turn (a tie). Genus 3 has no such tie.
    if (g.featureVertices.empty()) {
      EXPECT_EQ(sa.matching, sb.matching);
    }
  }
}

// Unconstrained smoothest field on a curved closed surface (no features, no boundary).
TEST(CrossField, UnconstrainedTorusFieldIsSmooth) {
  const TriMesh m = examples::torus();
  const Connectivity conn(m);
  FeatureOptions fo;
  fo.detectSharpEdges = false;
  const FeatureGraph g = detectFeatures(m, conn, fo);
  const CrossField f = computeCrossField(m, conn, g);
  EXPECT_GT(f.inverseIterations, 0);
  EXPECT_EQ(f.eigenMethod, "lobpcg");  // the default on a closed surface without constraints
  const Singularities s = computeMatchingsAndCones(m, conn, g, f);
  EXPECT_EQ(s.quarterSum, 0);
  // The smoothest field of this fat torus is not cone-free (Knoeppel et al. observe the same):
  // the cones come in +-1/4 pairs; more iterations do not change them.
  // LOBPCG's cones are those of inverse iteration run to convergence.
  CrossFieldOptions more;
  more.lobpcg = false;
  more.maxInverseIterations = 300;
  const Singularities s2 =
      computeMatchingsAndCones(m, conn, g, computeCrossField(m, conn, g, more));
  EXPECT_EQ(s2.quarters, s.quarters);
  int pos = 0, neg = 0;
  for (const Cone& c : s.cones) (c.quarters > 0 ? pos : neg) += std::abs(c.quarters);
  EXPECT_EQ(pos, neg);
}

}  // namespace
}  // namespace rmiq::field
