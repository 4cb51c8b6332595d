// SPDX-License-Identifier: MIT
// The triangle BVH's closest-point and range queries against brute force, for a tree built on
// one thread and one large enough for its two-thread build.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "verify/bvh.h"

namespace rmiq::verify {
namespace {

// A wavy height field of side x side quads, two triangles each.
std::vector<Triangle3> wavyGrid(int side) {
  auto p = [&](int i, int j) {
    const double x = double(i) / side, y = double(j) / side;
    return Vec3(x, y, 0.05 * std::sin(9 * x) * std::cos(7 * y));
  };
  std::vector<Triangle3> t;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) {
      t.push_back({p(i, j), p(i + 1, j), p(i + 1, j + 1)});
      t.push_back({p(i, j), p(i + 1, j + 1), p(i, j + 1)});
    }
  return t;
}

void expectMatchesBruteForce(int side, int queries) {
  const std::vector<Triangle3> tris = wavyGrid(side);
  const TriangleBvh bvh(tris);
  ASSERT_EQ(bvh.size(), static_cast<Index>(tris.size()));
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-0.2, 1.2), h(-0.3, 0.3);
  std::vector<Index> near;
  for (int q = 0; q < queries; ++q) {
    const Vec3 p(u(rng), u(rng), h(rng));
    double best = std::numeric_limits<double>::infinity();
    for (const Triangle3& t : tris)
      best = std::min(best, (closestPointOnTriangle(p, t) - p).squaredNorm());
    const ClosestHit hit = bvh.closest(p);
    EXPECT_EQ(hit.distanceSquared, best);  // exact: the same computation on the same triangle
    EXPECT_EQ((closestPointOnTriangle(p, tris[hit.triangle]) - p).squaredNorm(), best);
    const double r2 = best * 1.5 + 1e-6;
    bvh.within(p, r2, near);
    Index expected = 0;
    for (const Triangle3& t : tris)
      expected += (closestPointOnTriangle(p, t) - p).squaredNorm() <= r2;
    EXPECT_EQ(static_cast<Index>(near.size()), expected);
  }
}

// A hint changes nothing but the work: closest(p, hint) has closest(p)'s distance for any hint,
// and closestAndTies lists exactly within()'s triangles in within()'s order. Points off the
// surface (a coarse quad's centroid) and exact ties (the grid's vertices and edges, shared by
// up to six triangles) included.
TEST(TriangleBvh, HintsAndTiesMatchTheTwoQueries) {
  const int side = 30;
  const std::vector<Triangle3> tris = wavyGrid(side);
  const TriangleBvh bvh(tris);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.2, 1.2), h(-0.3, 0.3);
  std::uniform_int_distribution<Index> anyTriangle(0, bvh.size() - 1);
  std::vector<Index> ties, within;
  int multiple = 0;
  for (int q = 0; q < 400; ++q) {
    Vec3 p(u(rng), u(rng), h(rng));
    if (q % 4 == 0) p = tris[anyTriangle(rng)].a + Vec3(0, 0, h(rng));  // above a grid vertex
    const ClosestHit plain = bvh.closest(p);
    for (Index hint : {kInvalid, anyTriangle(rng), plain.triangle}) {
      EXPECT_EQ(bvh.closest(p, hint).distanceSquared, plain.distanceSquared);
      const double absTol = q % 2 ? 1e-12 : 1e-3;
      const ClosestHit hit = bvh.closestAndTies(p, 1e-10, absTol, ties, hint);
      EXPECT_EQ(hit.distanceSquared, plain.distanceSquared);
      bvh.within(p, plain.distanceSquared * (1 + 1e-10) + absTol, within);
      EXPECT_EQ(ties, within);
      multiple += ties.size() > 1;
    }
  }
  EXPECT_GT(multiple, 100);  // the order of several ties was compared, not only one
}

TEST(TriangleBvh, SmallTreeMatchesBruteForce) {
  expectMatchesBruteForce(40, 200);
}

TEST(TriangleBvh, TwoThreadBuildMatchesBruteForce) {
  expectMatchesBruteForce(230, 40);  // 105800 triangles: above the parallel build's threshold
}

}  // namespace
}  // namespace rmiq::verify
