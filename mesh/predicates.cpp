// SPDX-License-Identifier: MIT
#include "mesh/predicates.h"

#include <gmpxx.h>

#include <cmath>

namespace rmiq {
namespace {

int sign(const mpq_class& x) {
  return sgn(x);
}

int orient2dExact(const Vec2& a, const Vec2& b, const Vec2& c) {
  const mpq_class ax(a.x()), ay(a.y()), bx(b.x()), by(b.y()), cx(c.x()), cy(c.y());
  const mpq_class det = (ax - cx) * (by - cy) - (ay - cy) * (bx - cx);
  return sign(det);
}

}  // namespace

int orient2d(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double l = (a.x() - c.x()) * (b.y() - c.y());
  const double r = (a.y() - c.y()) * (b.x() - c.x());
  const double det = l - r;
  // Error bound of Shewchuk's orient2d filter ((3 + 16 eps) eps): beyond it the sign is certain.
  const double bound = 3.3306690738754716e-16 * (std::fabs(l) + std::fabs(r));
  if (det > bound) return 1;
  if (-det > bound) return -1;
  // A non-finite coordinate (a diverged solve) has no orientation; GMP would trap on it.
  if (!(a.allFinite() && b.allFinite() && c.allFinite())) return 0;
  return orient2dExact(a, b, c);
}

bool collinear3d(const Vec3& a, const Vec3& b, const Vec3& c) {
  // Zero area iff all three coordinate projections are collinear.
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    if (orient2d(Vec2(a[i], a[j]), Vec2(b[i], b[j]), Vec2(c[i], c[j])) != 0) return false;
  }
  return true;
}

}  // namespace rmiq
