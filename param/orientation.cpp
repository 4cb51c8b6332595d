// SPDX-License-Identifier: MIT
#include "param/orientation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mesh/error.h"

namespace rmiq::param {
namespace {

constexpr double kPi = 3.14159265358979323846;

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
Vec2 rot90(const Vec2& a) { return {-a.y(), a.x()}; }
double angleAt(const Vec2& p, const Vec2& q, const Vec2& r) {  // angle at p of (p, q, r)
  const Vec2 a = q - p, b = r - p;
  return std::atan2(std::fabs(cross2(a, b)), a.dot(b));
}

// Six rows for a (sub-)triangle whose corners are the combinations weights[i] (over the face's
// three corners) with reference positions ref[i].
void trisectorRows(const std::array<Eigen::Vector3d, 3>& weights, const std::array<Vec2, 3>& ref,
                   const Index cu[3], const Index cv[3], double epsilonRel, std::vector<solver::LinearRow>& out) {
  double minEdge = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) minEdge = std::min(minEdge, (ref[(i + 1) % 3] - ref[i]).norm());
  const double eps = epsilonRel * minEdge;  // 2 eps bounds the distance of two corners from below
  const Eigen::Vector3d lambda = fermatBarycentric(ref[0], ref[1], ref[2]);
  const Vec2 m = lambda[0] * ref[0] + lambda[1] * ref[1] + lambda[2] * ref[2];
  Eigen::Vector3d mu = Eigen::Vector3d::Zero();  // m as weights over the face corners
  for (int i = 0; i < 3; ++i) mu += lambda[i] * weights[i];
  Vec2 e[3];
  for (int i = 0; i < 3; ++i) e[i] = (ref[i] - m).normalized();
  for (int i = 0; i < 3; ++i) {
    const Vec2 s0 = -e[(i + 1) % 3], s1 = -e[(i + 2) % 3];  // the sector of corner i: from s0 ccw to s1
    const Vec2 normals[2] = {rot90(s0), -rot90(s1)};
    for (const Vec2& nrm : normals) {
      const double atRef = (ref[i] - m).dot(nrm) - eps;
      RMIQ_ASSERT(atRef > 0);
      const double delta = 1.0 / atRef;
      solver::LinearRow row;
      for (int k = 0; k < 3; ++k) {
        const double w = weights[i][k] - mu[k];
        if (w == 0) continue;
        row.terms.emplace_back(cu[k], delta * w * nrm.x());
        row.terms.emplace_back(cv[k], delta * w * nrm.y());
      }
      row.rhs = delta * eps;
      out.push_back(std::move(row));
    }
  }
}

}  // namespace

Eigen::Vector3d fermatBarycentric(const Vec2& a, const Vec2& b, const Vec2& c) {
  // Barycentric coordinates of X(13): (a csc(A + pi/3) : b csc(B + pi/3) : c csc(C + pi/3)),
  // with a, b, c the side lengths opposite the angles A, B, C.
  const double A = angleAt(a, b, c), B = angleAt(b, c, a), C = angleAt(c, a, b);
  const double la = (b - c).norm(), lb = (c - a).norm(), lc = (a - b).norm();
  Eigen::Vector3d w(la / std::sin(A + kPi / 3), lb / std::sin(B + kPi / 3), lc / std::sin(C + kPi / 3));
  return w / w.sum();
}

std::array<Vec2, 3> referenceTriangle(const TriMesh& mesh, const ParamVariables& vars, Index f, double h) {
  const auto& t = mesh.faces[f];
  const Vec3 p0 = mesh.positions[t[0]], e1 = mesh.positions[t[1]] - p0, e2 = mesh.positions[t[2]] - p0;
  const Vec3 n = e1.cross(e2);
  const Vec3 x = e1.normalized(), y = n.normalized().cross(x);
  const double phi = vars.chartAngle[f];
  const Vec2 du(std::cos(phi), std::sin(phi)), dv(-std::sin(phi), std::cos(phi));
  std::array<Vec2, 3> r;
  const Vec2 q[3] = {Vec2(0, 0), Vec2(e1.dot(x), e1.dot(y)), Vec2(e2.dot(x), e2.dot(y))};
  for (int i = 0; i < 3; ++i) r[i] = Vec2(q[i].dot(du), q[i].dot(dv)) / h;
  return r;
}

TriangleConstraints orientationConstraints(const TriMesh& mesh, const field::ChartLayout& layout,
                                           const ParamVariables& vars, Index f, double h,
                                           const OrientationOptions& options) {
  const std::array<Vec2, 3> ref = referenceTriangle(mesh, vars, f, h);
  std::array<Index, 3> cu, cv;
  for (int i = 0; i < 3; ++i) {
    const Index w = layout.cornerWedge[3 * f + i];
    cu[i] = vars.u(w), cv[i] = vars.v(w);
  }
  return orientationConstraints(ref, cu, cv, options);
}

TriangleConstraints orientationConstraints(const std::array<Vec2, 3>& ref, const std::array<Index, 3>& cuIn,
                                           const std::array<Index, 3>& cvIn, const OrientationOptions& options) {
  const Index cu[3] = {cuIn[0], cuIn[1], cuIn[2]}, cv[3] = {cvIn[0], cvIn[1], cvIn[2]};
  const double eps = options.epsilonRel;
  TriangleConstraints out;
  const Eigen::Vector3d unit[3] = {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1)};
  int big = -1;
  for (int i = 0; i < 3; ++i)
    if (angleAt(ref[i], ref[(i + 1) % 3], ref[(i + 2) % 3]) > options.splitAngleDeg * kPi / 180) big = i;
  if (big < 0) {
    trisectorRows({unit[0], unit[1], unit[2]}, ref, cu, cv, eps, out.rows);
    return out;
  }
  // Virtual split along the altitude from the large angle: d = (1 - beta) b + beta c.
  out.virtuallySplit = true;
  const int a = big, b = (big + 1) % 3, c = (big + 2) % 3;
  const Vec2 bc = ref[c] - ref[b];
  const double beta = (ref[a] - ref[b]).dot(bc) / bc.squaredNorm();
  const Vec2 d = ref[b] + beta * bc;
  const Eigen::Vector3d wd = (1 - beta) * unit[b] + beta * unit[c];
  trisectorRows({unit[a], unit[b], wd}, {ref[a], ref[b], d}, cu, cv, eps, out.rows);
  trisectorRows({unit[a], wd, unit[c]}, {ref[a], d, ref[c]}, cu, cv, eps, out.rows);
  return out;
}

double rowValue(const solver::LinearRow& row, const solver::Vector& x) {
  double v = -row.rhs;
  for (auto [k, a] : row.terms) v += a * x[k];
  return v;
}

}  // namespace rmiq::param
