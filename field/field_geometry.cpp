// SPDX-License-Identifier: MIT
#include "field/field_geometry.h"

#include <cmath>
#include <thread>

#include "mesh/two_threads.h"

namespace rmiq::field {

namespace {
constexpr Index kTwoThreadFaces = 20000;  // smaller meshes: one thread (a thread costs ~50 us)
}  // namespace

double wrapAngle(double x) {
  x = std::remainder(x, 2 * kPi);  // in [-pi, pi]
  return x <= -kPi ? x + 2 * kPi : x;
}

long nearestQuarter(double x) {
  return std::lround(x / kHalfPi);
}

Eigen::Matrix3d faceFrame(const TriMesh& mesh, Index f) {
  const auto& t = mesh.faces[f];
  const Vec3 a = mesh.positions[t[1]] - mesh.positions[t[0]],
             b = mesh.positions[t[2]] - mesh.positions[t[0]];
  const Vec3 c = a.cross(b);
  const Vec3 n = c / c.norm(), e1 = a.normalized();
  Eigen::Matrix3d F;
  F << e1, n.cross(e1), n;
  return F;
}

FieldGeometry computeFieldGeometry(const TriMesh& mesh, const Connectivity& conn) {
  const Index nf = mesh.numFaces(), nv = mesh.numVertices(), nh = 3 * nf;
  FieldGeometry g;
  g.e1.resize(nf);
  g.e2.resize(nf);
  g.normal.resize(nf);
  g.area.resize(nf);
  g.alpha.resize(nh);
  g.transport.assign(nh, 0.0);
  g.cornerAngle.resize(nh);
  // Per face and per halfedge on their own: two halves on two threads for large meshes, the
  // same values (botijo: 82k faces, computed for the sharp edges and again for the relaxed
  // stage's variables).
  auto faces = [&](Index begin, Index end) {
    for (Index f = begin; f < end; ++f) {
      const auto& t = mesh.faces[f];
      const Vec3 p[3] = {mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]};
      const Vec3 a = p[1] - p[0], b = p[2] - p[0];
      const Vec3 c = a.cross(b);
      const double c2 = c.norm();
      g.area[f] = 0.5 * c2;
      const Eigen::Matrix3d F = faceFrame(mesh, f);
      g.e1[f] = F.col(0);
      g.e2[f] = F.col(1);
      g.normal[f] = F.col(2);
      for (int i = 0; i < 3; ++i) {
        const Vec3 d = p[(i + 1) % 3] - p[i];
        g.alpha[3 * f + i] = std::atan2(d.dot(g.e2[f]), d.dot(g.e1[f]));
        // Corner angle at p[i] between the outgoing edge and the reversed incoming edge.
        const Vec3 u = p[(i + 1) % 3] - p[i], w = p[(i + 2) % 3] - p[i];
        g.cornerAngle[3 * f + i] = std::atan2(u.cross(w).norm(), u.dot(w));
      }
    }
  };
  auto transport = [&](Index begin, Index end) {
    for (Index h = begin; h < end; ++h) {
      const Index o = conn.opposite(h);
      if (o != kInvalid) g.transport[h] = wrapAngle(g.alpha[o] + kPi - g.alpha[h]);
    }
  };
  if (nf >= kTwoThreadFaces && std::thread::hardware_concurrency() > 1) {
    onTwoThreads([&] { faces(0, nf / 2); }, [&] { faces(nf / 2, nf); });
    onTwoThreads([&] { transport(0, nh / 2); }, [&] { transport(nh / 2, nh); });
  } else {
    faces(0, nf);
    transport(0, nh);
  }
  g.defect.assign(nv, 0.0);
  std::vector<double> sum(nv, 0.0);
  for (Index h = 0; h < nh; ++h) sum[conn.from(h)] += g.cornerAngle[h];
  for (Index v = 0; v < nv; ++v) g.defect[v] = (conn.isBoundaryVertex(v) ? kPi : 2 * kPi) - sum[v];
  return g;
}

}  // namespace rmiq::field
