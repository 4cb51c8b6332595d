// SPDX-License-Identifier: MIT
#include "mesh/topology.h"
#include "mesh/union_find.h"

#include <algorithm>
#include <numeric>
#include <queue>

namespace rmiq {

EdgeTable buildEdgeTable(const std::vector<Index>& from, const std::vector<Index>& to) {
  // Counting sort by the smaller endpoint, then each (short) bucket by the larger one: the
  // order of sorting the pairs (min, max, h), without a global sort of 64-bit keys.
  const Index nh = static_cast<Index>(from.size());
  Index nv = 0;
  for (Index h = 0; h < nh; ++h) nv = std::max({nv, from[h] + 1, to[h] + 1});
  std::vector<Index> bucketStart(nv + 1, 0);
  for (Index h = 0; h < nh; ++h)
    if (from[h] != to[h]) ++bucketStart[std::min(from[h], to[h]) + 1];
  std::partial_sum(bucketStart.begin(), bucketStart.end(), bucketStart.begin());
  std::vector<std::pair<Index, Index>> entries(bucketStart[nv]);  // (larger endpoint, h)
  {
    std::vector<Index> fill(bucketStart.begin(), bucketStart.end() - 1);
    for (Index h = 0; h < nh; ++h)
      if (from[h] != to[h])
        entries[fill[std::min(from[h], to[h])]++] = {std::max(from[h], to[h]), h};
  }
  for (Index a = 0; a < nv; ++a)
    std::sort(entries.begin() + bucketStart[a], entries.begin() + bucketStart[a + 1]);

  EdgeTable t;
  t.edgeOf.assign(nh, kInvalid);
  t.halfedges.reserve(entries.size());
  t.edgeStart.reserve(entries.size() / 2 + 2);
  for (Index a = 0; a < nv; ++a)
    for (Index i = bucketStart[a]; i < bucketStart[a + 1]; ++i) {
      if (i == bucketStart[a] || entries[i].first != entries[i - 1].first)
        t.edgeStart.push_back(static_cast<Index>(t.halfedges.size()));
      t.edgeOf[entries[i].second] = static_cast<Index>(t.edgeStart.size()) - 1;
      t.halfedges.push_back(entries[i].second);
    }
  t.edgeStart.push_back(static_cast<Index>(t.halfedges.size()));
  return t;
}

TopologyStats analyzeTopology(const PolyMesh& mesh, EdgeTable* edges) {
  TopologyStats s;
  const Index nv = mesh.numVertices(), nf = mesh.numFaces();
  const Index nh = static_cast<Index>(mesh.corners.size());
  s.vertices = nv;
  s.faces = nf;

  // Halfedge h is corner h of the CSR array: from corners[h] to the next corner of its face.
  std::vector<Index> from(nh), to(nh), faceOf(nh);
  std::vector<char> referenced(nv, 0);
  for (Index f = 0; f < nf; ++f) {
    const Index b = mesh.faceStart[f], d = mesh.degree(f);
    bool repeated = false;
    for (Index i = 0; i < d; ++i) {
      from[b + i] = mesh.corners[b + i];
      to[b + i] = mesh.corners[b + (i + 1) % d];
      faceOf[b + i] = f;
      referenced[from[b + i]] = 1;
      if (from[b + i] == to[b + i]) ++s.selfLoopHalfedges;
      for (Index j = 0; j < i && !repeated; ++j)
        repeated = mesh.corners[b + j] == mesh.corners[b + i];
    }
    if (repeated) ++s.repeatedVertexFaces;
  }
  s.referencedVertices = static_cast<Index>(std::count(referenced.begin(), referenced.end(), 1));

  EdgeTable localEdges;
  EdgeTable& et = edges ? *edges : localEdges;
  et = buildEdgeTable(from, to);
  s.edges = et.numEdges();

  // Corner at the start of halfedge h is h; the corner at its end is the next one in the face.
  auto nextCorner = [&](Index h) {
    const Index f = faceOf[h];
    return h + 1 < mesh.faceStart[f + 1] ? h + 1 : mesh.faceStart[f];
  };
  UnionFind fans(nh);
  UnionFind vertexSets(nv);
  // Face adjacency across interior edges, (neighbour, same direction), as CSR.
  std::vector<Index> adjStart(nf + 1, 0);
  for (Index e = 0; e < s.edges; ++e)
    if (et.multiplicity(e) == 2) {
      ++adjStart[faceOf[et.halfedges[et.edgeStart[e]]] + 1];
      ++adjStart[faceOf[et.halfedges[et.edgeStart[e] + 1]] + 1];
    }
  std::partial_sum(adjStart.begin(), adjStart.end(), adjStart.begin());
  std::vector<std::pair<Index, char>> faceAdj(adjStart[nf]);
  std::vector<Index> adjFill(adjStart.begin(), adjStart.end() - 1);
  for (Index e = 0; e < s.edges; ++e) {
    const Index k = et.multiplicity(e);
    const Index h0 = et.halfedges[et.edgeStart[e]];
    vertexSets.unite(from[h0], to[h0]);
    if (k == 1) {
      ++s.boundaryEdges;
    } else if (k == 2) {
      ++s.interiorEdges;
      const Index h1 = et.halfedges[et.edgeStart[e] + 1];
      const bool same = from[h0] == from[h1];
      if (same) {
        ++s.inconsistentEdges;
        fans.unite(h0, h1);
        fans.unite(nextCorner(h0), nextCorner(h1));
      } else {
        fans.unite(h0, nextCorner(h1));
        fans.unite(nextCorner(h0), h1);
      }
      faceAdj[adjFill[faceOf[h0]]++] = {faceOf[h1], same};
      faceAdj[adjFill[faceOf[h1]]++] = {faceOf[h0], same};
    } else {
      ++s.nonManifoldEdges;
      if (s.nonManifoldEdgeSamples.size() < 16) {
        s.nonManifoldEdgeSamples.push_back(std::min(from[h0], to[h0]));
        s.nonManifoldEdgeSamples.push_back(std::max(from[h0], to[h0]));
      }
    }
  }

  // Fans per vertex: a manifold vertex has exactly one.
  std::vector<Index> fanOfVertex(nv, kInvalid);
  std::vector<char> multiFan(nv, 0);
  for (Index h = 0; h < nh; ++h) {
    const Index v = from[h], r = fans.find(h);
    if (fanOfVertex[v] == kInvalid)
      fanOfVertex[v] = r;
    else if (fanOfVertex[v] != r)
      multiFan[v] = 1;
  }
  for (Index v = 0; v < nv; ++v)
    if (multiFan[v]) {
      ++s.nonManifoldVertices;
      if (s.nonManifoldVertexSamples.size() < 8) s.nonManifoldVertexSamples.push_back(v);
    }

  // Boundary loops: fans joined along boundary edges.
  UnionFind loops(nh);
  std::vector<char> onBoundary(nh, 0);
  for (Index e = 0; e < s.edges; ++e) {
    if (et.multiplicity(e) != 1) continue;
    const Index h = et.halfedges[et.edgeStart[e]];
    const Index a = fans.find(h), b = fans.find(nextCorner(h));
    loops.unite(a, b);
    onBoundary[a] = onBoundary[b] = 1;
  }

  // Components of the vertex-edge graph, restricted to referenced vertices.
  std::vector<Index> compId(nv, kInvalid);
  for (Index v = 0; v < nv; ++v) {
    if (!referenced[v]) continue;
    const Index r = vertexSets.find(v);
    if (compId[r] == kInvalid) compId[r] = s.components++;
    compId[v] = compId[r];
  }
  std::vector<long> chi(s.components, 0), loopsPerComp(s.components, 0);
  for (Index v = 0; v < nv; ++v)
    if (referenced[v]) ++chi[compId[v]];
  for (Index e = 0; e < s.edges; ++e) --chi[compId[from[et.halfedges[et.edgeStart[e]]]]];
  s.faceComponent.assign(nf, kInvalid);
  for (Index f = 0; f < nf; ++f) {
    if (mesh.degree(f) == 0) continue;
    s.faceComponent[f] = compId[mesh.corners[mesh.faceStart[f]]];
    ++chi[s.faceComponent[f]];
  }
  for (Index h = 0; h < nh; ++h)
    if (onBoundary[h] && loops.find(h) == h) {
      ++s.boundaryLoops;
      ++loopsPerComp[compId[from[h]]];
    }

  // Orientability: 2-colour faces, flipping across edges traversed in the same direction.
  std::vector<signed char> colour(nf, -1);
  for (Index seed = 0; seed < nf && s.orientable; ++seed) {
    if (colour[seed] != -1) continue;
    colour[seed] = 0;
    std::queue<Index> q;
    q.push(seed);
    while (!q.empty() && s.orientable) {
      const Index f = q.front();
      q.pop();
      for (Index a = adjStart[f]; a < adjStart[f + 1]; ++a) {
        const auto [g, same] = faceAdj[a];
        const signed char want = static_cast<signed char>(colour[f] ^ same);
        if (colour[g] == -1) {
          colour[g] = want;
          q.push(g);
        } else if (colour[g] != want) {
          s.orientable = false;
        }
      }
    }
  }

  for (Index c = 0; c < s.components; ++c) {
    s.eulerCharacteristic += chi[c];
    const long twoG = 2 - chi[c] - loopsPerComp[c];
    if (twoG < 0 || twoG % 2 != 0) s.genusWellDefined = false;
    s.genus += twoG / 2;
  }
  if (!s.orientable || !s.manifold()) s.genusWellDefined = false;
  return s;
}

}  // namespace rmiq
