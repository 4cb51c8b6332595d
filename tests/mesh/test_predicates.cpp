// SPDX-License-Identifier: MIT
// Exact orientation: correct on inputs where plain double evaluation is wrong.
#include <gtest/gtest.h>

#include <limits>

#include "mesh/predicates.h"

using namespace rmiq;

TEST(Predicates, Orient2dBasicAndPermutations) {
  const Vec2 a(0, 0), b(1, 0), c(0, 1);
  EXPECT_EQ(orient2d(a, b, c), 1);
  EXPECT_EQ(orient2d(b, c, a), 1);
  EXPECT_EQ(orient2d(c, a, b), 1);
  EXPECT_EQ(orient2d(a, c, b), -1);
  EXPECT_EQ(orient2d(b, a, c), -1);
  EXPECT_EQ(orient2d(a, b, Vec2(2, 0)), 0);
}

TEST(Predicates, Orient2dNearDegenerate) {
  // Points on the line y = x, represented exactly: always collinear.
  for (int i = 1; i < 100; ++i) {
    const double t = i * 0.1;  // not exactly i/10, but exactly on y = x
    EXPECT_EQ(orient2d(Vec2(0.1, 0.1), Vec2(t, t), Vec2(7.3, 7.3)), 0);
  }
  // One ulp off the line: the sign is decided exactly.
  const double x = 0.5, y = std::nextafter(0.5, 1.0);
  EXPECT_EQ(orient2d(Vec2(12, 12), Vec2(24, 24), Vec2(x, y)), 1);
  EXPECT_EQ(orient2d(Vec2(12, 12), Vec2(24, 24), Vec2(y, x)), -1);
  // A grid of near-degenerate cases (Kettner et al.): the sign must be consistent under swaps.
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j) {
      const Vec2 p(0.5 + i * 0x1p-53, 0.5 + j * 0x1p-53), q(12, 12), r(24, 24);
      const int s = orient2d(p, q, r);
      EXPECT_EQ(orient2d(q, r, p), s);
      EXPECT_EQ(orient2d(q, p, r), -s);
      EXPECT_EQ(s, i == j ? 0 : (i < j ? 1 : -1));
    }
}

TEST(Predicates, Collinear3d) {
  EXPECT_TRUE(collinear3d(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(3, 3, 3)));
  EXPECT_FALSE(collinear3d(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(3, 3, std::nextafter(3.0, 4.0))));
}

// A diverged solve hands NaN or infinite corner coordinates to the flip count: no orientation
// (0) instead of a floating-point trap in GMP (Input_wheel --layout crashed with SIGFPE).
TEST(Predicates, Orient2dOfNonFiniteIsZero) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(orient2d(Vec2(nan, 0), Vec2(1, 0), Vec2(0, 1)), 0);
  EXPECT_EQ(orient2d(Vec2(0, 0), Vec2(inf, 0), Vec2(0, 1)), 0);
  EXPECT_EQ(orient2d(Vec2(0, 0), Vec2(1, 0), Vec2(-inf, inf)), 0);
  EXPECT_EQ(orient2d(Vec2(0, 0), Vec2(1, 0), Vec2(0, 1)), 1);
}
