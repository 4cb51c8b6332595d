// SPDX-License-Identifier: MIT
#include "mesh/meshes.h"

namespace rmiq {

PolyMesh toPolyMesh(const TriMesh& m) {
  PolyMesh p;
  p.positions = m.positions;
  p.corners.reserve(m.faces.size() * 3);
  p.faceStart.reserve(m.faces.size() + 1);
  for (const auto& f : m.faces) p.addFace(f.begin(), f.end());
  return p;
}

double boundingBoxDiagonal(const std::vector<Vec3>& positions) {
  if (positions.empty()) return 0.0;
  Vec3 lo = positions[0], hi = positions[0];
  for (const Vec3& p : positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

double meanEdgeLength(const TriMesh& m) {
  double sum = 0;
  for (const auto& f : m.faces)
    for (int i = 0; i < 3; ++i) sum += (m.positions[f[(i + 1) % 3]] - m.positions[f[i]]).norm();
  return m.faces.empty() ? 0 : sum / (3.0 * static_cast<double>(m.faces.size()));
}

double meanEdgeLength(const PolyMesh& q) {
  double sum = 0;
  Index count = 0;
  for (Index f = 0; f < q.numFaces(); ++f) {
    const Index* c = q.face(f);
    for (Index i = 0; i < q.degree(f); ++i)
      sum += (q.positions[c[i]] - q.positions[c[(i + 1) % q.degree(f)]]).norm(), ++count;
  }
  return count ? sum / count : 0;
}

}  // namespace rmiq

#include <map>

namespace rmiq {

PolyMesh splitIntoQuads(const PolyMesh& m) {
  PolyMesh q;
  q.positions = m.positions;
  std::map<std::pair<Index, Index>, Index> midpoint;
  auto mid = [&](Index a, Index b) {
    auto [it, inserted] = midpoint.emplace(std::minmax(a, b), q.numVertices());
    if (inserted) q.positions.push_back(0.5 * (m.positions[a] + m.positions[b]));
    return it->second;
  };
  for (Index f = 0; f < m.numFaces(); ++f) {
    const Index d = m.degree(f);
    const Index* v = m.face(f);
    Vec3 c = Vec3::Zero();
    for (Index i = 0; i < d; ++i) c += m.positions[v[i]];
    const Index centre = q.numVertices();
    q.positions.push_back(c / double(d));
    for (Index i = 0; i < d; ++i) {
      const Index prev = v[(i + d - 1) % d], cur = v[i], next = v[(i + 1) % d];
      q.addFace({cur, mid(cur, next), centre, mid(prev, cur)});
    }
  }
  return q;
}

}  // namespace rmiq
