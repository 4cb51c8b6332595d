// SPDX-License-Identifier: MIT
// Exact geometric predicates on double inputs: a floating-point filter decides
// the easy cases, GMP rationals decide the rest. No tolerance anywhere.
#pragma once
#include "mesh/types.h"

namespace rmiq {

// Sign of the signed area of (a, b, c): +1 counter-clockwise, -1 clockwise, 0 collinear
// (and 0 when a coordinate is NaN or infinite: no orientation, never a trap).
int orient2d(const Vec2& a, const Vec2& b, const Vec2& c);

// True iff the three points are exactly collinear (the triangle has zero area).
bool collinear3d(const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace rmiq
