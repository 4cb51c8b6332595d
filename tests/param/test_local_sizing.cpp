// SPDX-License-Identifier: MIT
// The target refined around holes (param/local_sizing.h): half the gap between two holes of
// the perforated plate at the vertices facing each other, the uniform size far from the holes,
// graded along every edge, nothing refined where no loop is small or close.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mesh/examples.h"
#include "param/local_sizing.h"

using namespace rmiq;

namespace {

struct Plate {
  TriMesh mesh = examples::perforatedPlate(5, 6, 2, 6);  // cells of 1/50, gaps of 2 cells
  Connectivity conn{mesh};
  double cell = 1.0 / 50;
};

// The largest |h(a) - h(b)| / |ab| over the edges.
double steepestGrade(const TriMesh& m, const Connectivity& conn, const std::vector<double>& h) {
  double worst = 0;
  for (Index e = 0; e < conn.numEdges(); ++e) {
    const Index he = conn.edgeHalfedge(e), a = conn.from(he), b = conn.to(he);
    worst = std::max(worst, std::abs(h[a] - h[b]) / (m.positions[a] - m.positions[b]).norm());
  }
  return worst;
}

TEST(LocalSizing, HalfTheGapWhereTwoHolesFaceEachOtherAndGradedElsewhere) {
  const Plate p;
  const param::LocalSizingOptions o;
  const double uniform = 0.2;
  const param::LocalSizing s = param::boundaryLoopSizing(p.mesh, p.conn, uniform, o);
  EXPECT_EQ(s.loops, 6);  // the rim and five holes
  ASSERT_EQ(static_cast<Index>(s.vertexSizing.size()), p.mesh.numVertices());
  // The vertices on a hole's side facing the next hole: d1 = 0, d2 = the gap (2 cells).
  const double gap = 2 * p.cell;
  EXPECT_NEAR(s.minEdgeLength, o.gapFraction * gap, 1e-12);
  Index refined = 0, atGap = 0;
  for (Index v = 0; v < p.mesh.numVertices(); ++v) {
    const double h = s.vertexSizing[v];
    EXPECT_LE(h, uniform) << v;
    EXPECT_GE(h, o.gapFraction * gap - 1e-12) << v;
    refined += h < uniform * (1 - 1e-9);
    // x of the first hole's right side: 6 + 6 cells; y inside the hole's rows.
    const Vec3& q = p.mesh.positions[v];
    if (std::abs(q.x() - 12 * p.cell) < 1e-12 && q.y() > 6.5 * p.cell && q.y() < 11.5 * p.cell) {
      EXPECT_NEAR(h, o.gapFraction * gap, 1e-12) << v;
      ++atGap;
    }
  }
  EXPECT_EQ(atGap, 5);
  EXPECT_EQ(refined, s.refinedVertices);
  EXPECT_GT(refined, 0);
  EXPECT_LE(steepestGrade(p.mesh, p.conn, s.vertexSizing),
            std::max(2 * o.gapFraction, o.growth) + 1e-9);
}

TEST(LocalSizing, NothingRefinedWhereTheLoopsAreLargeAndFarApart) {
  const Plate p;
  // Finer than half of every gap and a quarter of every loop: the uniform size holds.
  const param::LocalSizing fine = param::boundaryLoopSizing(p.mesh, p.conn, 0.01);
  EXPECT_EQ(fine.loops, 6);
  EXPECT_TRUE(fine.vertexSizing.empty());
  EXPECT_EQ(fine.refinedVertices, 0);
  EXPECT_EQ(fine.minEdgeLength, 0.01);
  param::LocalSizingOptions off;
  off.enabled = false;
  EXPECT_TRUE(param::boundaryLoopSizing(p.mesh, p.conn, 0.2, off).vertexSizing.empty());

  const TriMesh sphere = examples::sphere(2);
  const param::LocalSizing closed = param::boundaryLoopSizing(sphere, Connectivity(sphere), 5.0);
  EXPECT_EQ(closed.loops, 0);
  EXPECT_TRUE(closed.vertexSizing.empty());

  // The unit disk: its rim (perimeter about 2 pi) is one loop; a quarter of it binds only for
  // a size above about 1.57, and then only near the rim. By default a refinement to 0.78 x
  // the size is not returned (minRatio 0.5), nor at 3.0 (0.52 x); at 3.2 it is.
  const TriMesh disk = examples::disk(12);
  const Connectivity dc(disk);
  EXPECT_TRUE(param::boundaryLoopSizing(disk, dc, 2.0).vertexSizing.empty());
  EXPECT_TRUE(param::boundaryLoopSizing(disk, dc, 3.0).vertexSizing.empty());
  EXPECT_FALSE(param::boundaryLoopSizing(disk, dc, 3.2).vertexSizing.empty());
  param::LocalSizingOptions any;
  any.minRatio = 1;
  EXPECT_TRUE(param::boundaryLoopSizing(disk, dc, 1.0, any).vertexSizing.empty());
  const param::LocalSizing coarse = param::boundaryLoopSizing(disk, dc, 2.0, any);
  ASSERT_FALSE(coarse.vertexSizing.empty());
  EXPECT_EQ(coarse.loops, 1);
  EXPECT_NEAR(coarse.vertexSizing[0], 2.0, 1e-12);  // the centre, 1 from the rim
  EXPECT_LT(coarse.minEdgeLength, 1.6);
  EXPECT_GT(coarse.minEdgeLength, 1.5);
  EXPECT_LT(coarse.refinedVertices, disk.numVertices());
}

}  // namespace
