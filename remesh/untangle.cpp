// SPDX-License-Identifier: MIT
#include "remesh/untangle.h"

#include <algorithm>

#include "verify/bvh.h"
#include "verify/quad_check.h"

namespace rmiq::remesh {

Index untangleFoldedQuads(PolyMesh& q, const TriMesh& surface, const UntangleOptions& opt) {
  auto folded = [&] {
    std::vector<Index> out;
    for (Index f = 0; f < q.numFaces(); ++f)
      if (q.degree(f) == 4 && !(verify::quadScaledJacobian(q, f) > 0)) out.push_back(f);
    return out;
  };
  std::vector<Index> bad = folded();
  if (bad.empty()) return 0;
  // vertex neighbours along quad edges, and the boundary vertices (kept fixed)
  const Index V = q.numVertices();
  std::vector<std::vector<Index>> nbr(V), faceOf(V);
  for (Index f = 0; f < q.numFaces(); ++f) {
    const Index* c = q.face(f);
    const Index d = q.degree(f);
    for (Index i = 0; i < d; ++i) {
      nbr[c[i]].push_back(c[(i + 1) % d]), nbr[c[i]].push_back(c[(i + d - 1) % d]);
      faceOf[c[i]].push_back(f);
    }
  }
  std::vector<char> boundary(V, 0);
  for (Index v = 0; v < V; ++v) {
    std::sort(nbr[v].begin(), nbr[v].end());
    // an interior vertex sees each neighbour twice (two quads per edge)
    for (size_t i = 0; i < nbr[v].size(); ++i) {
      const size_t j = i + 1;
      if (j < nbr[v].size() && nbr[v][j] == nbr[v][i]) {
        ++i;
        continue;
      }
      boundary[v] = 1;
    }
    nbr[v].erase(std::unique(nbr[v].begin(), nbr[v].end()), nbr[v].end());
  }
  std::vector<char> move(V, 0);
  for (Index f : bad)
    for (Index i = 0; i < q.degree(f); ++i) move[q.face(f)[i]] = 1;
  for (int r = 0; r < opt.ringGrowth; ++r) {
    std::vector<char> next = move;
    for (Index v = 0; v < V; ++v)
      if (move[v])
        for (Index w : nbr[v]) next[w] = 1;
    move.swap(next);
  }
  std::vector<verify::Triangle3> tris;
  for (const auto& t : surface.faces)
    tris.push_back({surface.positions[t[0]], surface.positions[t[1]], surface.positions[t[2]]});
  const verify::TriangleBvh bvh(std::move(tris));
  for (int it = 0; it < opt.iterations; ++it) {
    std::vector<Vec3> next = q.positions;
    for (Index v = 0; v < V; ++v) {
      if (!move[v] || boundary[v] || nbr[v].empty()) continue;
      Vec3 avg = Vec3::Zero();
      for (Index w : nbr[v]) avg += q.positions[w];
      next[v] = bvh.closest(avg / static_cast<double>(nbr[v].size())).point;
    }
    q.positions.swap(next);
  }
  return static_cast<Index>(folded().size());
}

}  // namespace rmiq::remesh
