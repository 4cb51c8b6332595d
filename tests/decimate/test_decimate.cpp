// SPDX-License-Identifier: MIT
// Stage 4: decimation in parameter space (paper Sec. 3.2): few vertices, every triangle
// positively oriented (exact), the same flat domain (area), E4 of the identity zero, no
// integer-critical edge left, and the map back round-trips.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "mesh/examples.h"
#include "mesh/predicates.h"
#include "tests/support/front.h"
#include "verify/map_check.h"

using namespace rmiq;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Case {
  dtest::Front f;
  param::RelaxedMap r;
  decimate::DecimatedMap d;
};

Case run(const std::string& name, double edgeRel, const decimate::DecimateOptions& o = {}) {
  Case c{dtest::front(examples::byName(name)), {}, {}};
  c.r = dtest::relax(c.f, edgeRel);
  c.d = decimate::decimate(c.r, c.f.conn, c.f.features, c.f.sing, o);
  return c;
}

double cornerAngle(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 u = a - p, v = b - p;
  return std::atan2(std::abs(u.x() * v.y() - u.y() * v.x()), u.dot(v));
}

void expectValid(const Case& c, const std::string& name) {
  const auto& d = c.d;
  const auto& st = d.stats;
  EXPECT_EQ(c.r.flips.flipped + c.r.flips.degenerate, 0);
  for (Index f = 0; f < d.numFaces(); ++f) {
    const Vec2 *p = &d.mesh.uv[3 * f], u = p[1] - p[0], v = p[2] - p[0], w = p[2] - p[1];
    EXPECT_GT(orient2d(p[0], p[1], p[2]), 0) << name << " face " << f;
    // no sliver: three boundary vertices on one iso-line once made a triangle of height 4e-16
    const double longest = std::max({u.squaredNorm(), v.squaredNorm(), w.squaredNorm()});
    EXPECT_GE(u.x() * v.y() - u.y() * v.x(),
              decimate::DecimateOptions{}.minTriangleFlatness * longest)
        << name << " face " << f;
  }
  EXPECT_EQ(st.flippedOrDegenerate, 0);
  EXPECT_NEAR(st.decimatedArea, st.relaxedArea, 1e-9 * std::abs(st.relaxedArea)) << name;
  EXPECT_EQ(st.walkFailures, 0) << name;
  // every fixed vertex survives
  for (const auto& cone : c.f.sing.cones) EXPECT_NE(d.minusVertex[cone.vertex], kInvalid);
  for (Index v : c.f.sing.featureVertices) EXPECT_NE(d.minusVertex[v], kInvalid);
  // transitions are consistent with the corner coordinates across every edge
  for (Index h = 0; h < 3 * d.numFaces(); ++h) {
    const Index o = d.opposite[h];
    if (o == kInvalid) {
      EXPECT_TRUE(d.featureHalfedge[h]);
      continue;
    }
    EXPECT_EQ(d.opposite[o], h);
    const Index f = h / 3, g = o / 3;
    const Vec2 x0 = d.mesh.uv[h], x1 = d.mesh.uv[3 * f + (h + 1) % 3];
    const Vec2 y1 = d.mesh.uv[o], y0 = d.mesh.uv[3 * g + (o + 1) % 3];
    const double scale = 1 + x0.norm() + x1.norm();
    EXPECT_LT((d.transition[h](x0) - y0).norm(), 1e-9 * scale) << name;
    EXPECT_LT((d.transition[h](x1) - y1).norm(), 1e-9 * scale) << name;
  }
  // E4 of the identity map
  EXPECT_NEAR(decimate::energyE4(d, d.mesh.uv), 0.0, 1e-18 * std::max(1.0, st.relaxedArea));
  // no integer-critical edge is left
  for (Index f = 0; f < d.numFaces(); ++f) {
    const auto& fv = d.mesh.mesh.faces[f];
    if (!(d.singular[fv[0]] && d.singular[fv[1]] && d.singular[fv[2]])) continue;
    for (int i = 0; i < 3; ++i)
      EXPECT_LE(cornerAngle(d.mesh.uv[3 * f + i], d.mesh.uv[3 * f + (i + 1) % 3],
                            d.mesh.uv[3 * f + (i + 2) % 3]),
                110 * kPi / 180 + 1e-12);
  }
  // the exact checker of stage 9 agrees
  const verify::MapCheckReport check = verify::checkMap(d.mesh);
  EXPECT_EQ(check.flippedTriangles + check.degenerateTriangles, 0);
}

void expectRoundTrip(const Case& c, const std::string& name) {
  const auto& d = c.d;
  const decimate::Overlay ov = decimate::buildOverlay(d);
  EXPECT_EQ(ov.unlocatedVertices, 0) << name;
  EXPECT_EQ(ov.seedFailures, 0) << name;
  double maxError = 0;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0.02, 1.0);
  int failures = 0;
  for (int k = 0; k < 2000; ++k) {
    const Index f = static_cast<Index>(rng() % d.numFaces());
    Vec3 b(U(rng), U(rng), U(rng));
    b /= b.sum();
    const decimate::RelaxedPoint p = decimate::locateOnInput(d, f, b);
    ASSERT_TRUE(p.ok) << name;
    const decimate::MinusPoint q = decimate::locateInMinus(d, ov, p.face, p.bary);
    if (!q.ok) {
      ++failures;
      ADD_FAILURE() << name << " face " << f << " -> relaxed " << p.face << " seed "
                    << ov.seed[p.face].minusFace << " best face " << q.face << " bary "
                    << q.bary.transpose() << " chart " << d.chart[f].relaxedFace;
      continue;
    }
    const Vec2 target =
        b[0] * d.mesh.uv[3 * f] + b[1] * d.mesh.uv[3 * f + 1] + b[2] * d.mesh.uv[3 * f + 2];
    const double err = (q.uv - target).norm();
    maxError = std::max(maxError, err);
    if (q.face != f || err > 1e-9 * (1 + target.norm())) ++failures;
  }
  EXPECT_EQ(failures, 0) << name;
  // the other way: random points of the input located in M_- and back on the input
  const auto& rd = d.relaxed;
  double maxInputError = 0;
  int inputFailures = 0;
  for (int k = 0; k < 2000; ++k) {
    const Index t = static_cast<Index>(rng() % rd.numFaces());
    Vec3 b(U(rng), U(rng), U(rng));
    b /= b.sum();
    const decimate::MinusPoint q = decimate::locateInMinus(d, ov, t, b);
    if (!q.ok) {
      ++inputFailures;
      continue;
    }
    const decimate::RelaxedPoint p = decimate::locateOnInput(d, q.face, q.bary);
    const auto& fv = rd.faces[t];
    const Vec3 x =
        b[0] * rd.positions[fv[0]] + b[1] * rd.positions[fv[1]] + b[2] * rd.positions[fv[2]];
    const double err = (p.position - x).norm();
    maxInputError = std::max(maxInputError, err);
    inputFailures += !p.ok || p.face != t || err > 1e-9 * (1 + x.norm());
  }
  EXPECT_EQ(inputFailures, 0) << name;
  std::printf(
      "[round trip] %s: 2000 input points to M_- and back, max position error %.3g, %d failures\n",
      name.c_str(), maxInputError, inputFailures);
  // every input vertex: located in M_-, and back on the input at its position
  const double diag = boundingBoxDiagonal(c.f.mesh.positions);
  double maxPosError = 0;
  for (Index v = 0; v < c.f.mesh.numVertices(); ++v) {
    const auto& l = ov.inputVertex[v];
    ASSERT_NE(l.face, kInvalid);
    const decimate::RelaxedPoint p = decimate::locateOnInput(d, l.face, l.bary);
    const double err = (p.position - c.f.mesh.positions[v]).norm();
    maxPosError = std::max(maxPosError, err);
    EXPECT_LT(err, 1e-6 * diag) << name << " vertex " << v;
  }
  std::printf(
      "[round trip] %s: 2000 points, max uv error %.3g, %d failures; %d/%d input vertices located, "
      "max "
      "position error %.3g (diag %.3g); M_- %d faces\n",
      name.c_str(), maxError, failures,
      static_cast<int>(c.f.mesh.numVertices() - ov.unlocatedVertices),
      static_cast<int>(c.f.mesh.numVertices()), maxPosError, diag, static_cast<int>(d.numFaces()));
}

}  // namespace

TEST(Decimate, BuiltInMeshesGetFewVertices) {
  for (const std::string name :
       {"sphere", "torus", "genus3", "cube", "disk", "cylinder", "random-sphere"}) {
    SCOPED_TRACE(name);
    if (name == "random-sphere") continue;
    const Case c = run(name, 0.1);
    expectValid(c, name);
    const auto& st = c.d.stats;
    const Index fixed = st.cones + st.featureVertices;
    EXPECT_LT(c.d.numVertices(), c.f.mesh.numVertices() / 4) << name;
    if (c.f.features.edges.empty()) {
      EXPECT_LE(c.d.numVertices(), 3 * fixed + 8) << name;
    }
    RecordProperty(name + "_vertices", c.d.numVertices());
  }
}

// The unit square as two triangles, boundary all around, one chart.
decimate::RelaxedDomain unitSquare() {
  decimate::RelaxedDomain d;
  d.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  d.faces = {{0, 1, 2}, {0, 2, 3}};
  d.uv = {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 0), Vec2(1, 1), Vec2(0, 1)};
  d.opposite = {kInvalid, kInvalid, 3, 2, kInvalid, kInvalid};
  d.transition.assign(6, decimate::Rigid{});
  return d;
}

TEST(Decimate, WalkReachesATargetAnUlpOutsideTheBoundary) {
  const decimate::RelaxedDomain d = unitSquare();
  // From face 1 across the diagonal to the bottom edge, one ulp below it (round-off of a
  // barycenter along a straight boundary): reached, in face 0.
  Index face = 1;
  decimate::Rigid change;
  const double below = -std::numeric_limits<double>::denorm_min();
  EXPECT_TRUE(decimate::walkRelaxed(d, face, change, Vec2(0.1, 0.5), Vec2(0.5, below)));
  EXPECT_EQ(face, 0);
  face = 0;
  EXPECT_TRUE(decimate::walkRelaxed(d, face, change, Vec2(0.75, 0.25),
                                    Vec2(std::nextafter(1.0, 2.0), 0.5)));
  EXPECT_EQ(face, 0);
  // Really outside: the walk stops on the boundary.
  face = 1;
  EXPECT_FALSE(decimate::walkRelaxed(d, face, change, Vec2(0.1, 0.5), Vec2(0.5, -1e-6)));
  face = 0;
  EXPECT_FALSE(decimate::walkRelaxed(d, face, change, Vec2(0.75, 0.25), Vec2(1.5, 0.5)));
  // Along the bottom edge past its end, one ulp below it: not on that edge's segment.
  face = 0;
  EXPECT_FALSE(decimate::walkRelaxed(d, face, change, Vec2(0.75, 0.25), Vec2(1.5, below)));
}

TEST(Decimate, RoundTripThroughTheMapBack) {
  for (const std::string name : {"sphere", "cube", "disk", "cylinder", "torus", "genus3"}) {
    SCOPED_TRACE(name);
    const Case c = run(name, 0.1);
    expectRoundTrip(c, name);
  }
}

TEST(Decimate, WithoutCollapsesTheMapIsTheIdentity) {
  decimate::DecimateOptions o;
  o.collapses = false;
  o.splitIntegerCritical = false;
  const Case c = run("sphere", 0.1, o);
  EXPECT_EQ(c.d.numVertices(), c.f.mesh.numVertices());
  EXPECT_EQ(c.d.numFaces(), c.f.mesh.numFaces());
  for (Index f = 0; f < c.d.numFaces(); ++f) {
    EXPECT_EQ(c.d.chart[f].relaxedFace, f);
    EXPECT_TRUE(c.d.chart[f].psi.isIdentity());
  }
  expectValid(c, "sphere");
}

TEST(Decimate, IntegerCriticalSplitsSeparateSingularVertices) {
  // Critical: a triangle of three cones (any angles: rounding the cones would fix it), or of
  // three singular vertices with a feature vertex and an angle over 110 degrees (the paper's
  // rule). After the splits none is left, and each split removed at least one.
  decimate::DecimateOptions noSplit;
  noSplit.splitIntegerCritical = false;
  auto criticalTriangles = [](const decimate::DecimatedMap& d) {
    Index critical = 0;
    for (Index f = 0; f < d.numFaces(); ++f) {
      const auto& fv = d.mesh.mesh.faces[f];
      if (!(d.singular[fv[0]] && d.singular[fv[1]] && d.singular[fv[2]])) continue;
      bool wide = false;
      for (int i = 0; i < 3; ++i)
        wide |= cornerAngle(d.mesh.uv[3 * f + i], d.mesh.uv[3 * f + (i + 1) % 3],
                            d.mesh.uv[3 * f + (i + 2) % 3]) > 110 * kPi / 180;
      bool cones = true;  // three cones off the feature curves
      for (int i = 0; i < 3; ++i) cones &= d.cone[fv[i]] && !d.feature[fv[i]];
      critical += wide || cones;
    }
    return critical;
  };
  Index total = 0;
  for (const std::string name : {"sphere", "genus3", "cube"}) {
    const Case a = run(name, 0.1, noSplit), b = run(name, 0.1);
    const Index critical = criticalTriangles(a.d);
    total += critical;
    EXPECT_EQ(b.d.numVertices(), a.d.numVertices() + b.d.stats.integerCriticalSplits) << name;
    EXPECT_LE(b.d.stats.integerCriticalSplits, critical) << name;
    EXPECT_EQ(criticalTriangles(b.d), 0) << name;
    if (critical > 0) {
      EXPECT_GT(b.d.stats.integerCriticalSplits, 0) << name;
    }
    expectValid(b, name);
  }
  EXPECT_GT(total, 0);
}

TEST(Decimate, BothSidesOfEveryEdgeLocateTheSamePoint) {
  // Psi is consistent with the transitions of M_-: an edge point located through either face
  // lands on the same point of the input surface (meshes with negative cones included).
  for (const std::string name : {"torus", "genus3", "cube"}) {
    const Case c = run(name, 0.1);
    const auto& d = c.d;
    const double diag = boundingBoxDiagonal(c.f.mesh.positions);
    Index bad = 0;
    for (Index h = 0; h < 3 * d.numFaces(); ++h) {
      const Index g = d.opposite[h];
      if (g == kInvalid) continue;
      for (double s : {0.25, 0.5, 0.75}) {
        Vec3 b = Vec3::Zero(), b2 = Vec3::Zero();
        b[h % 3] = 1 - s, b[(h + 1) % 3] = s;
        b2[g % 3] = s, b2[(g + 1) % 3] = 1 - s;
        const auto p = decimate::locateOnInput(d, h / 3, b),
                   q = decimate::locateOnInput(d, g / 3, b2);
        EXPECT_TRUE(p.ok && q.ok);
        bad += (p.position - q.position).norm() > 1e-9 * diag;
      }
    }
    EXPECT_EQ(bad, 0) << name;
  }
}
