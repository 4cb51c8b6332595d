// SPDX-License-Identifier: MIT
// Splitting cones of too small a valence (field/singularities.h): quarters of index move to
// neighbouring vertices through changed matchings, Poincare-Hopf holds, the chart layout stays
// consistent, and the local re-smoothing with the matchings fixed lowers the field's turn
// across the changed edges without changing any index.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "field/field_geometry.h"
#include "mesh/error.h"
#include "mesh/examples.h"
#include "tests/field/field_test_util.h"

namespace rmiq::field {
namespace {

struct Stages {
  TriMesh mesh;
  std::unique_ptr<Connectivity> conn;
  FeatureGraph features;
  CrossField field;
};

Stages stages(TriMesh mesh, bool sharpEdges) {
  Stages s;
  s.mesh = std::move(mesh);
  s.conn = std::make_unique<Connectivity>(s.mesh);
  FeatureOptions fo;
  fo.detectSharpEdges = sharpEdges;
  s.features = detectFeatures(s.mesh, *s.conn, fo);
  s.field = computeCrossField(s.mesh, *s.conn, s.features);
  return s;
}

// The largest turn of the field against parallel transport across an interior edge, for the
// matchings and angles of s: |r pi/2 - (theta_i + rho - theta_j)| wrapped to [0, pi].
double largestTurn(const Stages& st, const Singularities& s) {
  const FieldGeometry geo = computeFieldGeometry(st.mesh, *st.conn);
  double worst = 0;
  for (Index h = 0; h < st.conn->numHalfedges(); ++h) {
    const Index o = st.conn->opposite(h);
    if (o == kInvalid) continue;
    const double x =
        s.angle[Connectivity::face(h)] + geo.transport[h] - s.angle[Connectivity::face(o)];
    worst = std::max(worst, std::abs(wrapAngle(s.matching[h] * kHalfPi - x)));
  }
  return worst;
}

void expectConsistent(const Stages& st, const Singularities& s, int minValence) {
  EXPECT_EQ(s.quarterSum, 4 * s.eulerCharacteristic);
  EXPECT_EQ(test::sumQuarters(s), 4 * s.eulerCharacteristic);
  for (const Cone& c : s.cones)
    EXPECT_GE(c.valence, c.boundary ? 1 : minValence) << "vertex " << c.vertex;
  const ChartLayout layout = buildCutGraph(st.mesh, *st.conn, st.features, s);
  EXPECT_TRUE(checkChartLayout(st.mesh, *st.conn, s, layout).empty());
  EXPECT_EQ(s.angle.size(), st.field.angle.size());  // the field of these matchings
}

// randomSphere(3) with its detected sharp edges (most of its edges): the smooth field has two
// cones of index 1 (valence 0), at vertices 167 and 239, each with one non-feature edge. Not
// split, they are refused; split, every valence is >= 1 and Poincare-Hopf holds (chi = 2).
TEST(SplitCones, IndexOneConesOfARandomSphereAreSplit) {
  const Stages st = stages(examples::randomSphere(3), true);
  SingularityOptions off;
  off.splitCones = false;
  off.refuseNonPositiveValence = false;
  const Singularities before =
      computeMatchingsAndCones(st.mesh, *st.conn, st.features, st.field, off);
  int indexOne = 0;
  for (const Cone& c : before.cones) indexOne += !c.boundary && c.quarters >= 4;
  ASSERT_GE(indexOne, 1) << "the test needs an index >= 1 cone";
  off.refuseNonPositiveValence = true;
  EXPECT_THROW(computeMatchingsAndCones(st.mesh, *st.conn, st.features, st.field, off), Error);

  const Singularities s = computeMatchingsAndCones(st.mesh, *st.conn, st.features, st.field);
  EXPECT_EQ(s.splitCones, indexOne);
  EXPECT_GE(s.quarterMoves, indexOne);
  EXPECT_EQ(s.eulerCharacteristic, 2);
  EXPECT_EQ(s.quarterSum, 8);
  for (Index v = 0; v < st.mesh.numVertices(); ++v) EXPECT_LE(s.quarters[v], 3) << "vertex " << v;
  expectConsistent(st, s, 1);
  // Only matchings changed where a cone was split: elsewhere the indices are the field's.
  Index changed = 0;
  for (Index v = 0; v < st.mesh.numVertices(); ++v) changed += s.quarters[v] != before.quarters[v];
  EXPECT_LE(changed, 2 * s.quarterMoves);
}

// An index-1 cone whose every edge is a feature edge has no edge to move a quarter over: it is
// refused with a message that says so (remesh then retries without the sharp edges).
TEST(SplitCones, ConeEnclosedBySharpEdgesIsRefused) {
  const Stages st = stages(examples::randomSphere(2), true);
  try {
    computeMatchingsAndCones(st.mesh, *st.conn, st.features, st.field);
    FAIL() << "expected Unsupported";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Unsupported);
    EXPECT_NE(std::string(e.what()).find("no path"), std::string::npos) << e.what();
  }
}

// minValence 3 (what remesh asks for) on randomSphere(1) without sharp edges: its 2 cones of
// valence 1 and 24 of valence 2 are split; no interior cone below valence 3 is left and the
// layout is consistent. Re-smoothing the faces around the changed edges lowers the largest
// turn of the field across an edge (without it, a changed edge turns by at least 45 degrees).
TEST(SplitCones, MinimumValenceThreeAndLocalResmoothing) {
  const Stages st = stages(examples::randomSphere(1), false);
  SingularityOptions o;
  o.minValence = 3;
  const Singularities plain = computeMatchingsAndCones(st.mesh, *st.conn, st.features, st.field);
  int small = 0;
  for (const Cone& c : plain.cones) small += !c.boundary && c.valence < 3;
  ASSERT_GT(small, 0);
  EXPECT_EQ(plain.splitCones, 0);  // the default (minValence 1) leaves valence 1 and 2 alone
  EXPECT_EQ(plain.angle, st.field.angle);

  const Singularities s = computeMatchingsAndCones(st.mesh, *st.conn, st.features, st.field, o);
  EXPECT_EQ(s.splitCones, small);
  expectConsistent(st, s, 3);
  EXPECT_GT(s.smoothedFaces, 0);

  SingularityOptions raw = o;
  raw.smoothRings = 0;
  const Singularities r = computeMatchingsAndCones(st.mesh, *st.conn, st.features, st.field, raw);
  EXPECT_EQ(r.quarters, s.quarters);  // re-smoothing never changes an index
  EXPECT_EQ(r.matching, s.matching);
  EXPECT_EQ(r.angle, st.field.angle);
  const double turnRaw = largestTurn(st, r), turnSmoothed = largestTurn(st, s);
  EXPECT_GE(turnRaw, kPi / 4 - 1e-9);
  EXPECT_LT(turnSmoothed, turnRaw);
  std::printf(
      "[split] randomSphere(1): %d cones below valence 3 split, %d matchings changed, "
      "%d faces re-smoothed; largest turn %.1f -> %.1f degrees\n",
      static_cast<int>(s.splitCones), static_cast<int>(s.quarterMoves),
      static_cast<int>(s.smoothedFaces), turnRaw * 180 / kPi, turnSmoothed * 180 / kPi);
}

}  // namespace
}  // namespace rmiq::field

namespace rmiq::field {
namespace {

// Opposite cones (+1/4, -1/4) at most k edges apart cancel in pairs: each cancellation
// removes exactly two cones, the index sum stays 4 chi (Poincare-Hopf), no such pair is left
// one edge apart, and the matchings give a consistent chart layout. randomSphere(1)'s
// smoothest field has many such pairs (the noise of its crumpled surface).
TEST(Dipoles, OppositeConesCloseTogetherCancelInPairs) {
  const Stages st = stages(examples::randomSphere(1), false);
  const Singularities plain = computeMatchingsAndCones(st.mesh, *st.conn, st.features, st.field);
  EXPECT_EQ(plain.cancelledDipoles, 0);  // off by default in the field stage
  for (int k : {1, 2}) {
    SingularityOptions o;
    o.dipoleEdges = k;
    const Singularities s = computeMatchingsAndCones(st.mesh, *st.conn, st.features, st.field, o);
    EXPECT_GT(s.cancelledDipoles, 0) << k;
    EXPECT_EQ(s.cones.size() + 2 * s.cancelledDipoles, plain.cones.size()) << k;
    EXPECT_EQ(s.quarterSum, 4 * s.eulerCharacteristic) << k;
    Index adjacentLeft = 0;
    for (Index h = 0; h < st.conn->numHalfedges(); ++h) {
      if (st.conn->opposite(h) == kInvalid) continue;
      const int a = s.quarters[st.conn->from(h)], b = s.quarters[st.conn->to(h)];
      adjacentLeft += a * b == -1;
    }
    EXPECT_EQ(adjacentLeft, 0) << k;
    const ChartLayout layout = buildCutGraph(st.mesh, *st.conn, st.features, s);
    EXPECT_TRUE(checkChartLayout(st.mesh, *st.conn, s, layout).empty()) << k;
    std::printf("[dipoles] randomSphere(1), %d edges: %d -> %d cones (%d pairs)\n", k,
                static_cast<int>(plain.cones.size()), static_cast<int>(s.cones.size()),
                static_cast<int>(s.cancelledDipoles));
  }
}

// The smoothing energy of the field: sum over interior edges of |turn against parallel
// transport|^2, weighted as the re-smoothing weighs it (edge length^2 over the two areas).
double turnEnergy(const Stages& st, const Singularities& s) {
  const FieldGeometry geo = computeFieldGeometry(st.mesh, *st.conn);
  double e = 0;
  for (Index h = 0; h < st.conn->numHalfedges(); ++h) {
    const Index o = st.conn->opposite(h);
    if (o == kInvalid || o < h) continue;
    const Index fi = Connectivity::face(h), fj = Connectivity::face(o);
    const double x = s.angle[fi] + geo.transport[h] - s.angle[fj];
    const double t = wrapAngle(s.matching[h] * kHalfPi - x);
    const double len2 =
        (st.mesh.positions[st.conn->to(h)] - st.mesh.positions[st.conn->from(h)]).squaredNorm();
    e += 3 * len2 / (geo.area[fi] + geo.area[fj]) * t * t;
  }
  return e;
}

// Dipoles up to 8 edges apart (what remesh asks for at a coarse size) on genus(3), whose
// smoothest field has cones far apart in pairs: more pairs cancel than
// at 2 edges, and the faces re-smoothed cover at least as many rings as the longest path has
// edges. The cones, matchings and Poincare-Hopf are the same with a 2-ring band; the field's
// turn energy is lower with the wider band (the narrow band's field is a candidate of the wide
// band's least squares).
TEST(Dipoles, LongPathsAreResmoothedAlongTheirLength) {
  const Stages st = stages(examples::genus(3), false);
  SingularityOptions o;
  o.minValence = 3;
  o.dipoleEdges = 2;
  const Singularities shortPaths =
      computeMatchingsAndCones(st.mesh, *st.conn, st.features, st.field, o);
  o.dipoleEdges = 8;
  const Singularities wide = computeMatchingsAndCones(st.mesh, *st.conn, st.features, st.field, o);
  o.smoothRingsPerPathEdge = 0;
  const Singularities narrow =
      computeMatchingsAndCones(st.mesh, *st.conn, st.features, st.field, o);
  EXPECT_GT(wide.cancelledDipoles, shortPaths.cancelledDipoles);
  EXPECT_GT(wide.longestCancelledPath, 2);
  EXPECT_LE(wide.longestCancelledPath, 8);
  EXPECT_LE(shortPaths.longestCancelledPath, 2);
  expectConsistent(st, wide, 3);
  EXPECT_EQ(narrow.quarters, wide.quarters);
  EXPECT_EQ(narrow.matching, wide.matching);
  EXPECT_GT(wide.smoothedFaces, narrow.smoothedFaces);
  const double eWide = turnEnergy(st, wide), eNarrow = turnEnergy(st, narrow);
  EXPECT_LT(eWide, eNarrow);
  std::printf(
      "[dipoles] genus(3), 8 edges: %d pairs (%d at 2 edges), longest path %d; "
      "%d faces re-smoothed (%d with 2 rings), turn energy %.4g (%.4g)\n",
      static_cast<int>(wide.cancelledDipoles), static_cast<int>(shortPaths.cancelledDipoles),
      wide.longestCancelledPath, static_cast<int>(wide.smoothedFaces),
      static_cast<int>(narrow.smoothedFaces), eWide, eNarrow);
}

}  // namespace
}  // namespace rmiq::field
