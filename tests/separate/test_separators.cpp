// SPDX-License-Identifier: MIT
// Stage 5: close cone pairs by straight unfolding (paper Sec. 3.3). Seamless meshes built in
// code: flat grids (one chart, or two charts across a quarter-turn seam), an L-shaped domain,
// a flat torus, the cube (8 real cones), and degenerate inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <utility>

#include "mesh/error.h"
#include "separate/separators.h"
#include "tests/support/maps.h"

using namespace rmiq;
using decimate::Rigid;
using separate::ConePath;
using separate::SeamlessMesh;

namespace {

// Fills opposite (by directed edges) and the transitions from the corner coordinates: the
// rotation is the one that maps the edge vector of one side onto the other's.
void finishSeamless(SeamlessMesh& m) {
  const Index nh = static_cast<Index>(3 * m.faces.size());
  std::map<std::pair<Index, Index>, Index> halfedge;
  for (Index h = 0; h < nh; ++h)
    halfedge[{m.faces[h / 3][h % 3], m.faces[h / 3][(h % 3 + 1) % 3]}] = h;
  m.opposite.assign(nh, kInvalid);
  m.transition.assign(nh, Rigid{});
  auto nextC = [](Index c) { return c % 3 == 2 ? c - 2 : c + 1; };
  for (Index h = 0; h < nh; ++h) {
    const auto it = halfedge.find({m.faces[h / 3][(h % 3 + 1) % 3], m.faces[h / 3][h % 3]});
    if (it == halfedge.end()) continue;
    const Index o = it->second;
    m.opposite[h] = o;
    // h: u -> v in f; o: v -> u in g.
    const Vec2 ef = m.uv[nextC(h)] - m.uv[h], eg = m.uv[o] - m.uv[nextC(o)];
    int best = 0;
    for (int r = 1; r < 4; ++r)
      if ((decimate::rot90(ef, r) - eg).norm() < (decimate::rot90(ef, best) - eg).norm()) best = r;
    m.transition[h].r = best;
    m.transition[h].t = m.uv[nextC(o)] - decimate::rot90(m.uv[h], best);
  }
}

// A grid of nx x ny square cells of size h (origin 0), each split along the diagonal
// (x, y)-(x+1, y+1); `keep(cx, cy)` drops cells; `chart(world point of the face centroid)` is
// the rigid map from the world to the face's chart.
struct Grid {
  SeamlessMesh mesh;
  std::vector<Vec2> world;  // per vertex
  int nx = 0, ny = 0;
  double h = 1;
  Index vertex(double x, double y) const {
    for (Index v = 0; v < static_cast<Index>(world.size()); ++v)
      if ((world[v] - Vec2(x, y)).norm() < 1e-9) return v;
    ADD_FAILURE() << "no vertex at " << x << ", " << y;
    return 0;
  }
};

Grid grid(int nx, int ny, double h, const std::function<bool(int, int)>& keep = {},
          const std::function<Rigid(const Vec2&)>& chart = {}) {
  Grid g;
  g.nx = nx;
  g.ny = ny;
  g.h = h;
  auto id = [&](int i, int j) { return static_cast<Index>(j * (nx + 1) + i); };
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) g.world.emplace_back(i * h, j * h);
  auto addFace = [&](Index a, Index b, Index c) {
    g.mesh.faces.push_back({a, b, c});
    const Vec2 centroid = (g.world[a] + g.world[b] + g.world[c]) / 3;
    const Rigid r = chart ? chart(centroid) : Rigid{};
    for (Index v : {a, b, c}) g.mesh.uv.push_back(r(g.world[v]));
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (keep && !keep(i, j)) continue;
      addFace(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      addFace(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  g.mesh.cone.assign(g.world.size(), 0);
  finishSeamless(g.mesh);
  return g;
}

Index vertexOf(const SeamlessMesh& m, Index corner) {
  return m.faces[corner / 3][corner % 3];
}

// Composition of the transitions along the crossed halfedges: chart(start face) -> chart(end face).
Rigid along(const SeamlessMesh& m, const ConePath& p) {
  Rigid eta;
  for (Index h : p.crossed) eta = m.transition[h].after(eta);
  return eta;
}

// Properties every reported path has.
void expectConsistent(const SeamlessMesh& m, const ConePath& p, double radius) {
  ASSERT_GE(p.startCorner, 0);
  ASSERT_GE(p.endCorner, 0);
  EXPECT_EQ(vertexOf(m, p.startCorner), p.coneA);
  EXPECT_EQ(vertexOf(m, p.endCorner), p.coneB);
  EXPECT_TRUE(m.cone[p.coneA]);
  EXPECT_TRUE(m.cone[p.coneB]);
  EXPECT_NEAR(p.length, p.delta.norm(), 1e-12);
  EXPECT_GT(p.length, 0);
  EXPECT_LT(p.length, radius);
  // The crossed halfedges form a chain of faces from the start face to the end face ...
  Index face = p.startCorner / 3;
  for (Index h : p.crossed) {
    ASSERT_EQ(h / 3, face);
    ASSERT_NE(m.opposite[h], kInvalid);
    face = m.opposite[h] / 3;
  }
  EXPECT_EQ(face, p.endCorner / 3);
  // ... and their transitions carry the end point, seen from the start chart, onto uv(coneB).
  const Rigid eta = along(m, p);
  EXPECT_LT((eta(m.uv[p.startCorner] + p.delta) - m.uv[p.endCorner]).norm(), 1e-9);
}

std::set<std::pair<Index, Index>> unorderedPairs(const std::vector<ConePath>& paths) {
  std::set<std::pair<Index, Index>> s;
  for (const ConePath& p : paths) s.insert(std::minmax(p.coneA, p.coneB));
  return s;
}

// delta of the path a -> b in world coordinates for a single-chart mesh (identity charts).
Vec2 worldDelta(const ConePath& p, Index a) {
  return p.coneA == a ? p.delta : Vec2(-p.delta);
}

TEST(Separators, FlatGridNeighboursAtDistanceOne) {
  Grid g = grid(6, 6, 0.5);  // [0, 3]^2
  const Index a = g.vertex(1, 1), b = g.vertex(2, 1);
  g.mesh.cone[a] = g.mesh.cone[b] = 1;
  separate::SeparatorStats st;
  const auto paths = separate::closeConePairs(g.mesh, {}, &st);
  ASSERT_EQ(paths.size(), 1u);
  const ConePath& p = paths[0];
  expectConsistent(g.mesh, p, std::sqrt(2.0));
  EXPECT_EQ(std::minmax(p.coneA, p.coneB), std::minmax(a, b));
  EXPECT_NEAR(p.length, 1.0, 1e-12);
  EXPECT_LT((worldDelta(p, a) - Vec2(1, 0)).norm(), 1e-12);
  EXPECT_EQ(st.cones, 2);
  EXPECT_EQ(st.paths, 1);
  EXPECT_GE(st.duplicates, 1);  // found from both ends, reported once
}

TEST(Separators, FlatGridTransversalPath) {
  // The segment (1, 1) -> (2, 1.5) crosses edges inside faces (no vertex on it).
  Grid g = grid(6, 6, 0.5);
  const Index a = g.vertex(1, 1), b = g.vertex(2, 1.5);
  g.mesh.cone[a] = g.mesh.cone[b] = 1;
  const auto paths = separate::closeConePairs(g.mesh);
  ASSERT_EQ(paths.size(), 1u);
  expectConsistent(g.mesh, paths[0], std::sqrt(2.0));
  EXPECT_LT((worldDelta(paths[0], a) - Vec2(1, 0.5)).norm(), 1e-12);
  EXPECT_NEAR(paths[0].length, std::sqrt(1.25), 1e-12);
  EXPECT_FALSE(paths[0].crossed.empty());
}

TEST(Separators, FlatGridAtDistanceTwoNone) {
  Grid g = grid(6, 6, 0.5);
  g.mesh.cone[g.vertex(0.5, 1)] = g.mesh.cone[g.vertex(2.5, 1)] = 1;
  separate::SeparatorStats st;
  EXPECT_TRUE(separate::closeConePairs(g.mesh, {}, &st).empty());
  EXPECT_EQ(st.candidates, 0);
}

TEST(Separators, UnitSquareOfConesEachPairOnce) {
  // Four cones on the corners of a unit square; with radius 1.5 the two diagonals (through the
  // regular vertex (1.5, 1.5)) count too: 6 pairs, each once.
  Grid g = grid(6, 6, 0.5);
  const Index c[4] = {g.vertex(1, 1), g.vertex(2, 1), g.vertex(2, 2), g.vertex(1, 2)};
  for (Index v : c) g.mesh.cone[v] = 1;
  separate::SeparatorOptions o;
  o.radius = 1.5;
  const auto paths = separate::closeConePairs(g.mesh, o);
  EXPECT_EQ(paths.size(), 6u);
  EXPECT_EQ(unorderedPairs(paths).size(), 6u);
  for (const ConePath& p : paths) {
    expectConsistent(g.mesh, p, o.radius);
    EXPECT_LT((worldDelta(p, p.coneA) - (g.world[p.coneB] - g.world[p.coneA])).norm(), 1e-12);
  }
  // with the default radius sqrt(2) the diagonals (length exactly sqrt(2)) are not "closer"
  EXPECT_EQ(separate::closeConePairs(g.mesh).size(), 4u);
}

TEST(Separators, CollinearConesMiddleOneBlocks) {
  Grid g = grid(5, 5, 0.6);  // [0, 3]^2
  const Index a = g.vertex(0.6, 1.2), m = g.vertex(1.2, 1.2), b = g.vertex(1.8, 1.2);
  for (Index v : {a, m, b}) g.mesh.cone[v] = 1;
  separate::SeparatorStats st;
  const auto paths = separate::closeConePairs(g.mesh, {}, &st);
  const auto pairs = unorderedPairs(paths);
  EXPECT_EQ(paths.size(), 2u);
  EXPECT_TRUE(pairs.count(std::minmax(a, m)));
  EXPECT_TRUE(pairs.count(std::minmax(m, b)));
  EXPECT_FALSE(pairs.count(std::minmax(a, b)));  // |ab| = 1.2 < sqrt(2), but m is on the path
  EXPECT_GE(st.rejectedCone, 2);                 // a -> b and b -> a
  for (const ConePath& p : paths) {
    expectConsistent(g.mesh, p, std::sqrt(2.0));
    EXPECT_NEAR(p.length, 0.6, 1e-12);
  }
}

TEST(Separators, CollinearTransversalMiddleOneBlocks) {
  // The same off the grid lines: three cones on the line y = x / 2 + 0.3 (slope 1/2, through
  // faces and regular vertices of a finer grid), |ab| = 1.34, m in the middle.
  Grid g = grid(20, 20, 0.15);  // [0, 3]^2
  const Index a = g.vertex(0.6, 0.6), m = g.vertex(1.2, 0.9), b = g.vertex(1.8, 1.2);
  for (Index v : {a, m, b}) g.mesh.cone[v] = 1;
  const auto paths = separate::closeConePairs(g.mesh);
  const auto pairs = unorderedPairs(paths);
  EXPECT_EQ(paths.size(), 2u);
  EXPECT_TRUE(pairs.count(std::minmax(a, m)));
  EXPECT_TRUE(pairs.count(std::minmax(m, b)));
  EXPECT_FALSE(pairs.count(std::minmax(a, b)));
  for (const ConePath& p : paths) expectConsistent(g.mesh, p, std::sqrt(2.0));
}

// [0, 4] x [0, 2], cells of 0.5; faces right of x = 2 in a chart turned by r quarter turns and
// shifted: a seam with transitions R90^r p + t along x = 2.
Grid seamGrid(int r) {
  const Rigid right{r, Vec2(5, -3)};
  return grid(8, 4, 0.5, {}, [&](const Vec2& c) { return c.x() > 2 ? right : Rigid{}; });
}

void checkAcrossSeam(int r, const Vec2& wa, const Vec2& wb) {
  SCOPED_TRACE("r = " + std::to_string(r));
  Grid g = seamGrid(r);
  const Index a = g.vertex(wa.x(), wa.y()), b = g.vertex(wb.x(), wb.y());
  g.mesh.cone[a] = g.mesh.cone[b] = 1;
  const auto paths = separate::closeConePairs(g.mesh);
  ASSERT_EQ(paths.size(), 1u);
  const ConePath& p = paths[0];
  expectConsistent(g.mesh, p, std::sqrt(2.0));
  // delta in the start chart: the left chart is the world, the right one is turned by r.
  const Vec2 w = p.coneA == a ? Vec2(wb - wa) : Vec2(wa - wb);
  const bool startsLeft = p.coneA == a;
  const Vec2 expected = startsLeft ? w : decimate::rot90(w, r);
  EXPECT_LT((p.delta - expected).norm(), 1e-12) << p.delta.transpose();
  EXPECT_NEAR(p.length, (wb - wa).norm(), 1e-12);
  // the path crosses the seam: the composed transition turns by r (left -> right) or -r
  ASSERT_FALSE(p.crossed.empty());
  EXPECT_EQ(along(g.mesh, p).r, startsLeft ? r : (4 - r) & 3);
  int seamCrossings = 0;
  for (Index h : p.crossed) seamCrossings += g.mesh.transition[h].r != 0;
  EXPECT_EQ(seamCrossings, 1);
}

TEST(Separators, QuarterTurnSeamInsideFaces) {
  // (1.5, 0.5) -> (2.5, 1): crosses the seam at (2, 0.75), between two vertices
  for (int r = 1; r < 4; ++r) checkAcrossSeam(r, Vec2(1.5, 0.5), Vec2(2.5, 1));
}

TEST(Separators, QuarterTurnSeamThroughVertex) {
  // (1.5, 1) -> (2.5, 1): along grid edges, through the regular seam vertex (2, 1)
  for (int r = 1; r < 4; ++r) checkAcrossSeam(r, Vec2(1.5, 1), Vec2(2.5, 1));
}

TEST(Separators, BoundaryWithoutConesEmpty) {
  const Grid g = grid(4, 3, 0.5);
  separate::SeparatorStats st;
  EXPECT_TRUE(separate::closeConePairs(g.mesh, {}, &st).empty());
  EXPECT_EQ(st.cones, 0);
  EXPECT_EQ(st.facesUnfolded, 0);
  EXPECT_TRUE(separate::closeConePairs(SeamlessMesh{}).empty());  // no faces at all
}

TEST(Separators, BoundaryCornerShadows) {
  // L shape: [0, 2]^2 without [1, 2]^2. The segment (0.5, 1.5) -> (1.5, 1) leaves the domain
  // (the geodesic bends around the reflex corner (1, 1)): not seen from a through the
  // unfolded windows, so never a path. The segment
  // (0.5, 1.5) -> (1.5, 0.5) touches the corner and stays inside: found.
  Grid g = grid(4, 4, 0.5, [](int i, int j) { return i < 2 || j < 2; });
  const Index a = g.vertex(0.5, 1.5), b = g.vertex(1.5, 1), c = g.vertex(1.5, 0.5);
  g.mesh.cone[a] = g.mesh.cone[b] = 1;
  separate::SeparatorStats st;
  EXPECT_TRUE(separate::closeConePairs(g.mesh, {}, &st).empty());
  EXPECT_EQ(st.paths, 0);

  g.mesh.cone[b] = 0;
  g.mesh.cone[c] = 1;
  separate::SeparatorOptions o;
  o.radius = 1.5;
  const auto paths = separate::closeConePairs(g.mesh, o);
  ASSERT_EQ(paths.size(), 1u);
  expectConsistent(g.mesh, paths[0], o.radius);
  EXPECT_LT((worldDelta(paths[0], a) - Vec2(1, -1)).norm(), 1e-12);
}

TEST(Separators, TorusPathsToItself) {
  // Flat torus 1 x 1.3 (translations only) with one vertex flagged: the straight closed paths
  // of length 1 and 1.3 from the cone to its own copies, each reported once.
  const int nx = 4, ny = 4;
  const double hx = 0.25, hy = 0.325;
  SeamlessMesh m;
  auto id = [&](int i, int j) { return static_cast<Index>((j % ny) * nx + (i % nx)); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Vec2 p00(i * hx, j * hy), p10((i + 1) * hx, j * hy), p11((i + 1) * hx, (j + 1) * hy),
          p01(i * hx, (j + 1) * hy);
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.uv.insert(m.uv.end(), {p00, p10, p11});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      m.uv.insert(m.uv.end(), {p00, p11, p01});
    }
  m.cone.assign(nx * ny, 0);
  finishSeamless(m);
  for (Index o : m.opposite) ASSERT_NE(o, kInvalid);  // closed
  m.cone[id(1, 1)] = 1;
  const auto paths = separate::closeConePairs(m);
  ASSERT_EQ(paths.size(), 2u);
  std::vector<double> lengths;
  for (const ConePath& p : paths) {
    expectConsistent(m, p, std::sqrt(2.0));
    EXPECT_EQ(p.coneA, id(1, 1));
    EXPECT_EQ(p.coneB, id(1, 1));
    lengths.push_back(p.length);
  }
  std::sort(lengths.begin(), lengths.end());
  EXPECT_NEAR(lengths[0], 1.0, 1e-12);
  EXPECT_NEAR(lengths[1], 1.3, 1e-12);
}

// The cube of testing::cubeMap with its 8 corners as cones (angle 3 pi / 2): quarter-turn
// seams on every cube edge.
SeamlessMesh cubeSeamless(int subdivisions) {
  const ParamMesh pm = rmiq::testing::cubeMap(subdivisions, 1.0);
  SeamlessMesh m;
  m.faces = pm.mesh.faces;
  m.uv = pm.uv;
  m.cone.assign(pm.mesh.positions.size(), 0);
  for (Index v = 0; v < pm.mesh.numVertices(); ++v)
    m.cone[v] = (pm.mesh.positions[v].cwiseAbs() - Vec3::Constant(0.5)).norm() < 1e-12;
  finishSeamless(m);
  return m;
}

TEST(Separators, CubeEdgesAndFaceDiagonals) {
  const SeamlessMesh m = cubeSeamless(4);
  for (Index o : m.opposite) ASSERT_NE(o, kInvalid);
  for (Index h = 0; h < static_cast<Index>(m.opposite.size()); ++h) {  // seamless
    const Index o = m.opposite[h];
    const Index hn = h % 3 == 2 ? h - 2 : h + 1, on = o % 3 == 2 ? o - 2 : o + 1;
    ASSERT_LT((m.transition[h](m.uv[h]) - m.uv[on]).norm(), 1e-12);
    ASSERT_LT((m.transition[h](m.uv[hn]) - m.uv[o]).norm(), 1e-12);
  }
  separate::SeparatorOptions o;
  o.radius = 1.2;  // the 12 cube edges (along seams)
  auto paths = separate::closeConePairs(m, o);
  EXPECT_EQ(paths.size(), 12u);
  EXPECT_EQ(unorderedPairs(paths).size(), 12u);
  for (const ConePath& p : paths) {
    expectConsistent(m, p, o.radius);
    EXPECT_NEAR(p.length, 1.0, 1e-12);
  }
  o.radius = 1.5;  // and the two diagonals of each of the 6 faces
  paths = separate::closeConePairs(m, o);
  EXPECT_EQ(paths.size(), 24u);
  EXPECT_EQ(unorderedPairs(paths).size(), 24u);
  for (const ConePath& p : paths) expectConsistent(m, p, o.radius);
}

TEST(Separators, DegenerateFacesNoCrash) {
  Grid g = grid(6, 6, 0.5);
  for (double x : {1.0, 1.5, 2.0}) g.mesh.cone[g.vertex(x, 1)] = 1;
  g.mesh.cone[g.vertex(1.5, 1.5)] = 1;
  const Index v = g.vertex(1.5, 1), w = g.vertex(2, 1);
  auto check = [](const SeamlessMesh& m) {
    std::vector<ConePath> paths;
    EXPECT_NO_THROW(paths = separate::closeConePairs(m));
    for (const ConePath& p : paths) {
      EXPECT_TRUE(std::isfinite(p.length));
      EXPECT_LT(p.length, std::sqrt(2.0));
      EXPECT_GT(p.length, 0);
    }
    return paths.size();
  };
  // (a) the cone at (1.5, 1) moved onto the cone at (2, 1) in every chart: a zero-length edge
  // and two zero-area faces; the transitions are kept (still consistent: identities).
  SeamlessMesh m = g.mesh;
  for (Index c = 0; c < static_cast<Index>(m.uv.size()); ++c)
    if (vertexOf(m, c) == v) m.uv[c] = g.world[w];
  check(m);
  // (b) one face collapsed to a point inside the others (inconsistent with its neighbours)
  m = g.mesh;
  m.uv[30] = m.uv[31] = m.uv[32] = Vec2(1.25, 1.1);
  check(m);
  // (c) every point the same
  m = g.mesh;
  for (Vec2& x : m.uv) x = Vec2(1, 1);
  EXPECT_EQ(check(m), 0u);
  // (d) NaN coordinates and a NaN translation
  m = g.mesh;
  m.uv[40] = Vec2(std::nan(""), 0.5);
  m.transition[41].t = Vec2(std::nan(""), std::nan(""));
  check(m);
  // (e) all vertices cones, with a tiny budget
  m = g.mesh;
  std::fill(m.cone.begin(), m.cone.end(), 1);
  separate::SeparatorOptions o;
  o.maxFaceVisits = 3;
  separate::SeparatorStats st;
  EXPECT_NO_THROW(separate::closeConePairs(m, o, &st));
  EXPECT_GT(st.budgetExhausted, 0);
  // (f) non-positive radius
  o = {};
  o.radius = -1;
  EXPECT_TRUE(separate::closeConePairs(g.mesh, o).empty());
}

TEST(Separators, MismatchedArraysThrow) {
  Grid g = grid(2, 2, 0.5);
  SeamlessMesh m = g.mesh;
  m.uv.pop_back();
  EXPECT_THROW(separate::closeConePairs(m), Error);
  m = g.mesh;
  m.cone.resize(3);
  EXPECT_THROW(separate::closeConePairs(m), Error);
  m = g.mesh;
  m.opposite[0] = 1000;
  EXPECT_THROW(separate::closeConePairs(m), Error);
}

}  // namespace
