// SPDX-License-Identifier: MIT
#include "verify/reference_surface.h"

namespace rmiq::verify {
namespace {

std::vector<Triangle3> trianglesOf(const TriMesh& m) {
  std::vector<Triangle3> t;
  t.reserve(m.faces.size());
  for (const auto& f : m.faces)
    t.push_back({m.positions[f[0]], m.positions[f[1]], m.positions[f[2]]});
  return t;
}

}  // namespace

ReferenceSurface::ReferenceSurface(const TriMesh& mesh)
    : bvh(trianglesOf(mesh)),
      positions(mesh.positions),
      diagonal(boundingBoxDiagonal(mesh.positions)),
      topology(analyzeTopology(toPolyMesh(mesh))) {}

}  // namespace rmiq::verify
