// SPDX-License-Identifier: MIT
// Stage 3: the energy reproduces exact grid scalings, the orientation constraints are what
// Sec. 3.1 says, the lazy loop removes every flip, the baselines give grid automorphisms.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mesh/examples.h"
#include "param/relaxed.h"
#include "param/rounding.h"
#include "tests/support/front.h"
#include "verify/map_check.h"

using namespace rmiq;

namespace {

using dtest::Front;
using dtest::front;
using dtest::relax;

TriMesh flatSquare(int n) {
  TriMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.positions.emplace_back(double(i) / n, double(j) / n, 0);
  auto id = [&](int i, int j) { return Index(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

double angleBetween(const Vec2& a, const Vec2& b) {
  return std::acos(a.normalized().dot(b.normalized()));
}

}  // namespace

TEST(Param, FlatSquareIsAnExactGridScaling) {
  const Front f = front(flatSquare(6));
  const double diag = std::sqrt(2.0), edgeRel = 0.25 / diag;  // h = 1/4: the square maps to 4 x 4
  const param::RelaxedMap r = relax(f, edgeRel);
  ASSERT_EQ(r.status, solver::QpStatus::Optimal);
  EXPECT_NEAR(r.energy, 0.0, 1e-9);
  EXPECT_EQ(r.flips.flipped + r.flips.degenerate, 0);
  for (Index t = 0; t < f.mesh.numFaces(); ++t) {
    const Eigen::Matrix2d J = param::faceJacobian(r.problem.energy, t, r.map.uv);
    EXPECT_NEAR((J - 4.0 * Eigen::Matrix2d::Identity()).norm(), 0.0, 1e-8);
  }
  // The boundary maps to iso-lines 4 apart: the square's image is a 4 x 4 square.
  Vec2 lo = r.map.uv[0], hi = r.map.uv[0];
  for (const Vec2& p : r.map.uv) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  EXPECT_NEAR(hi.x() - lo.x(), 4.0, 1e-9);
  EXPECT_NEAR(hi.y() - lo.y(), 4.0, 1e-9);
}

TEST(Param, FermatPointSeesCornersAt120Degrees) {
  const Vec2 a(0, 0), b(3, 0.4), c(1.1, 2.5);
  const Eigen::Vector3d l = param::fermatBarycentric(a, b, c);
  EXPECT_NEAR(l.sum(), 1.0, 1e-12);
  EXPECT_TRUE((l.array() > 0).all());
  const Vec2 m = l[0] * a + l[1] * b + l[2] * c;
  const double third = 2 * 3.14159265358979323846 / 3;
  EXPECT_NEAR(angleBetween(a - m, b - m), third, 1e-9);
  EXPECT_NEAR(angleBetween(b - m, c - m), third, 1e-9);
  EXPECT_NEAR(angleBetween(c - m, a - m), third, 1e-9);
}

TEST(Param, ObtuseTriangleUsesTheVirtualSplit) {
  // One triangle with its own three wedges and the chart axis along its first edge.
  TriMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 0.1, 0}};  // about 157 degrees at vertex 2
  m.faces = {{0, 1, 2}};
  field::ChartLayout layout;
  layout.cornerWedge = {0, 1, 2};
  param::ParamVariables vars;
  vars.numWedges = 3;
  vars.chartAngle = {0.0};
  const double h = 0.25;
  const param::TriangleConstraints tc = param::orientationConstraints(m, layout, vars, 0, h);
  EXPECT_TRUE(tc.virtuallySplit);
  ASSERT_EQ(tc.rows.size(), 12u);
  // At the reference shape (the corners divided by h) every row has value exactly 1.
  const auto ref = param::referenceTriangle(m, vars, 0, h);
  EXPECT_NEAR(ref[1].x(), 4.0, 1e-12);
  solver::Vector x(6);
  for (int i = 0; i < 3; ++i) x[2 * i] = ref[i].x(), x[2 * i + 1] = ref[i].y();
  for (const auto& row : tc.rows) EXPECT_NEAR(param::rowValue(row, x), 1.0, 1e-9);
  // Every row holds under translation and uniform scaling of the reference.
  solver::Vector y = 3.0 * x;
  for (int i = 0; i < 3; ++i) y[2 * i] += 5, y[2 * i + 1] -= 2;
  for (const auto& row : tc.rows) EXPECT_GT(param::rowValue(row, y), 0);
  // A flipped configuration violates at least one row.
  solver::Vector z = x;
  z[5] = -z[5];  // vertex 2 mirrored below the edge
  double minValue = 1e9;
  for (const auto& row : tc.rows) minValue = std::min(minValue, param::rowValue(row, z));
  EXPECT_LT(minValue, 0);
  // Without a large angle: six rows.
  m.positions[2] = Vec3(0.4, 0.8, 0);
  const param::TriangleConstraints six = param::orientationConstraints(m, layout, vars, 0, h);
  EXPECT_FALSE(six.virtuallySplit);
  EXPECT_EQ(six.rows.size(), 6u);
}

TEST(Param, LazyOrientationConstraintsRemoveEveryFlip) {
  // The paper's random sphere (Fig. 7) with its smoothest field: the plain map flips.
  const Front f = front(examples::randomSphere(1), false);
  const param::RelaxedMap plain = relax(f, 0.1, false);
  EXPECT_GT(plain.flips.flipped + plain.flips.degenerate, 0);
  const param::RelaxedMap r = relax(f, 0.1, true);
  ASSERT_EQ(r.status, solver::QpStatus::Optimal) << r.message;
  EXPECT_EQ(r.flips.flipped + r.flips.degenerate, 0);
  EXPECT_GE(r.lazyRounds, 1);
  EXPECT_GT(r.orientationRows.size(), 0u);
  EXPECT_LT(r.constrainedFaces, f.mesh.numFaces() / 4) << "lazy: only where needed";
  for (const auto& row : r.orientationRows) EXPECT_GE(param::rowValue(row, r.x), -1e-7);
  EXPECT_EQ(verify::checkMap(r.map).flippedTriangles, 0);
}

// Past the low-rank limit (here set to 10 rows, so that every round is the sparse interior
// point) the faces around the flipped ones get their violated rows too: no flip left, every
// row holds, and fewer rounds than without the ring (here 1 instead of 2).
TEST(Param, LazyRingAroundFlipsPastTheLowRankLimit) {
  // The paper's random sphere with a random field (Fig. 7): its plain map flips.
  Front f = front(examples::randomSphere(1), false);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> angle(-3.14159, 3.14159);
  for (double& a : f.cross.angle) a = angle(rng);
  f.sing = field::computeMatchingsAndCones(f.mesh, f.conn, f.features, f.cross);
  f.layout = field::buildCutGraph(f.mesh, f.conn, f.features, f.sing);
  param::RelaxedOptions o;
  o.sizing.edgeRel = 0.1;
  o.qp.maxLowRankRows = 10;
  auto run = [&](bool ring) {
    o.lazyRingAboveLowRank = ring;
    return param::computeRelaxedMap(f.mesh, f.conn, f.features, f.cross, f.sing, f.layout, o);
  };
  const param::RelaxedMap without = run(false), with = run(true);
  for (const param::RelaxedMap* r : {&without, &with}) {
    ASSERT_EQ(r->status, solver::QpStatus::Optimal) << r->message;
    EXPECT_EQ(verify::checkMap(r->map).flippedTriangles, 0);
    for (const auto& row : r->orientationRows) EXPECT_GE(param::rowValue(row, r->x), -1e-7);
  }
  EXPECT_GE(without.lazyRounds, 2);
  EXPECT_LT(with.lazyRounds, without.lazyRounds);
  EXPECT_GT(with.orientationRows.size(), without.orientationRows.size()) << "the ring's rows";
  EXPECT_GT(with.constrainedFaces, without.constrainedFaces);
}

TEST(Param, ZeroFlipsOnBuiltInMeshes) {
  for (const std::string name : {"sphere", "torus", "genus3", "cube", "disk", "cylinder"}) {
    SCOPED_TRACE(name);
    const Front f = front(examples::byName(name));
    for (double rel : {0.05, 0.2}) {
      const param::RelaxedMap r = relax(f, rel);
      ASSERT_EQ(r.status, solver::QpStatus::Optimal) << r.message;
      const verify::MapCheckReport c = verify::checkMap(r.map);
      EXPECT_EQ(c.flippedTriangles + c.degenerateTriangles, 0) << "edge-rel " << rel;
    }
  }
}

TEST(Param, BaselinesGiveGridAutomorphisms) {
  const Front f = front(examples::sphere(3));
  const param::RelaxedMap r = relax(f, 0.1, false);
  for (auto method : {param::RoundingMethod::QuadCover, param::RoundingMethod::Miq}) {
    const param::RoundedMap m = param::roundIntegers(r, f.layout, method);
    ParamMesh map = r.map;
    map.uv = m.uv;
    const verify::MapCheckReport c = verify::checkMap(map);
    EXPECT_EQ(c.non90Rotations, 0);
    EXPECT_EQ(c.nonIntegerTranslations, 0);
    EXPECT_EQ(c.nonIntegerCones, 0);
    if (method == param::RoundingMethod::Miq) {
      EXPECT_EQ(m.contradictions, 0);
    }
    EXPECT_GE(m.energy, r.energy - 1e-9);  // rounding can only cost energy
  }
}

TEST(Param, PerVertexSizingDrivesTheScale) {
  const Front f = front(flatSquare(6));
  param::RelaxedOptions o;
  o.sizing.vertexSizing.assign(f.mesh.numVertices(), 0.5);  // h = 1/2 everywhere: a 2 x 2 square
  const param::RelaxedMap r =
      param::computeRelaxedMap(f.mesh, f.conn, f.features, f.cross, f.sing, f.layout, o);
  ASSERT_EQ(r.status, solver::QpStatus::Optimal);
  for (Index t = 0; t < f.mesh.numFaces(); ++t) {
    const Eigen::Matrix2d J = param::faceJacobian(r.problem.energy, t, r.map.uv);
    EXPECT_NEAR((J - 2.0 * Eigen::Matrix2d::Identity()).norm(), 0.0, 1e-8);
  }
  // Finer on one side: the map stretches there (larger Jacobian), and nothing flips.
  for (Index v = 0; v < f.mesh.numVertices(); ++v)
    o.sizing.vertexSizing[v] = f.mesh.positions[v].x() < 0.5 ? 0.25 : 0.5;
  const param::RelaxedMap g =
      param::computeRelaxedMap(f.mesh, f.conn, f.features, f.cross, f.sing, f.layout, o);
  ASSERT_EQ(g.status, solver::QpStatus::Optimal);
  EXPECT_EQ(g.flips.flipped + g.flips.degenerate, 0);
  const Eigen::Matrix2d left = param::faceJacobian(g.problem.energy, 0, g.map.uv);
  const Eigen::Matrix2d right = param::faceJacobian(g.problem.energy, 11, g.map.uv);
  EXPECT_GT(left.trace(), right.trace());
}

// A fan of six triangles around one interior vertex whose corner UVs each open 120 degrees at
// the centre: no triangle is flipped, but the map winds twice around the vertex (angle sum
// 4 pi). The field says the vertex is regular, so its six faces are reported; the flat fan
// (60 degrees each) is not.
TEST(Param, DoubleWindingAroundAVertexIsFound) {
  TriMesh fan;
  fan.positions.emplace_back(0, 0, 0);
  for (int i = 0; i < 6; ++i)
    fan.positions.emplace_back(std::cos(i * M_PI / 3), std::sin(i * M_PI / 3), 0);
  for (int i = 0; i < 6; ++i) fan.faces.push_back({0, Index(1 + i), Index(1 + (i + 1) % 6)});
  const Connectivity conn(fan);
  field::Singularities sing;
  sing.quarters.assign(7, 0);
  auto cornerUVs = [&](double step) {
    std::vector<Vec2> uv;
    for (int i = 0; i < 6; ++i) {
      uv.emplace_back(0, 0);
      uv.emplace_back(std::cos(i * step), std::sin(i * step));
      uv.emplace_back(std::cos((i + 1) * step), std::sin((i + 1) * step));
    }
    return uv;
  };
  const std::vector<Vec2> wound = cornerUVs(2 * M_PI / 3), flat = cornerUVs(M_PI / 3);
  ASSERT_TRUE(param::countFlips(wound).faces.empty());
  Index vertices = -1;
  EXPECT_EQ(param::wrongWindingFaces(fan, conn, sing, wound, vertices).size(), 6u);
  EXPECT_EQ(vertices, 1);
  EXPECT_TRUE(param::wrongWindingFaces(fan, conn, sing, flat, vertices).empty());
  EXPECT_EQ(vertices, 0);
  sing.quarters[0] = -4;  // a cone of index -1 (valence 8) is wound twice by definition
  EXPECT_TRUE(param::wrongWindingFaces(fan, conn, sing, wound, vertices).empty());
}
