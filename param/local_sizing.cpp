// SPDX-License-Identifier: MIT
#include "param/local_sizing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "mesh/union_find.h"

namespace rmiq::param {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The loop of every boundary vertex (kInvalid inside) and each loop's perimeter.
struct BoundaryLoops {
  std::vector<Index> vertexLoop;
  std::vector<double> perimeter;
};

BoundaryLoops findLoops(const TriMesh& mesh, const Connectivity& conn) {
  const Index nv = mesh.numVertices();
  UnionFind sets(nv);
  for (Index e = 0; e < conn.numEdges(); ++e) {
    if (!conn.isBoundaryEdge(e)) continue;
    const Index h = conn.edgeHalfedge(e);
    sets.unite(conn.from(h), conn.to(h));
  }
  BoundaryLoops out;
  out.vertexLoop.assign(nv, kInvalid);
  std::vector<Index> rootLoop(nv, kInvalid);
  for (Index e = 0; e < conn.numEdges(); ++e) {
    if (!conn.isBoundaryEdge(e)) continue;
    const Index h = conn.edgeHalfedge(e);
    const Index r = sets.find(conn.from(h));
    if (rootLoop[r] == kInvalid) {
      rootLoop[r] = static_cast<Index>(out.perimeter.size());
      out.perimeter.push_back(0);
    }
    const Index loop = rootLoop[r];
    out.vertexLoop[conn.from(h)] = out.vertexLoop[conn.to(h)] = loop;
    out.perimeter[loop] += (mesh.positions[conn.from(h)] - mesh.positions[conn.to(h)]).norm();
  }
  return out;
}

// Per vertex, the distances along mesh edges to its nearest and second-nearest loop (another
// loop than the nearest), with the loops: one Dijkstra whose labels are the loops, each vertex
// settled at most twice.
struct TwoNearest {
  std::vector<double> d[2];
  std::vector<Index> loop[2];
};

TwoNearest twoNearestLoops(const TriMesh& mesh, const Connectivity& conn,
                           const std::vector<Index>& vertexLoop) {
  const Index nv = mesh.numVertices();
  // Vertex adjacency (CSR) with edge lengths.
  std::vector<Index> start(nv + 1, 0);
  for (Index e = 0; e < conn.numEdges(); ++e) {
    const Index h = conn.edgeHalfedge(e);
    ++start[conn.from(h) + 1], ++start[conn.to(h) + 1];
  }
  for (Index v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<Index> next(start.begin(), start.end() - 1), adj(start[nv]);
  std::vector<double> len(start[nv]);
  for (Index e = 0; e < conn.numEdges(); ++e) {
    const Index h = conn.edgeHalfedge(e), a = conn.from(h), b = conn.to(h);
    const double l = (mesh.positions[a] - mesh.positions[b]).norm();
    adj[next[a]] = b, len[next[a]++] = l;
    adj[next[b]] = a, len[next[b]++] = l;
  }
  TwoNearest out;
  for (int k = 0; k < 2; ++k) out.d[k].assign(nv, kInf), out.loop[k].assign(nv, kInvalid);
  std::vector<char> settled(nv, 0);
  struct Item {
    double d;
    Index v, loop;
    bool operator>(const Item& o) const { return d > o.d; }
  };
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (Index v = 0; v < nv; ++v)
    if (vertexLoop[v] != kInvalid) queue.push({0.0, v, vertexLoop[v]});
  auto open = [&](Index v, Index loop) {
    return settled[v] == 0 || (settled[v] == 1 && out.loop[0][v] != loop);
  };
  while (!queue.empty()) {
    const Item it = queue.top();
    queue.pop();
    if (!open(it.v, it.loop)) continue;
    const int k = settled[it.v]++;
    out.d[k][it.v] = it.d, out.loop[k][it.v] = it.loop;
    for (Index i = start[it.v]; i < start[it.v + 1]; ++i)
      if (open(adj[i], it.loop)) queue.push({it.d + len[i], adj[i], it.loop});
  }
  return out;
}

}  // namespace

LocalSizing boundaryLoopSizing(const TriMesh& mesh, const Connectivity& conn, double uniform,
                               const LocalSizingOptions& o) {
  LocalSizing out;
  out.minEdgeLength = uniform;
  if (!o.enabled || !(uniform > 0)) return out;
  const BoundaryLoops loops = findLoops(mesh, conn);
  out.loops = static_cast<Index>(loops.perimeter.size());
  if (out.loops == 0) return out;
  // One loop: only its own term can bind, and only if the loop is short.
  if (out.loops == 1 && o.loopFraction * loops.perimeter[0] >= uniform) return out;
  const TwoNearest near = twoNearestLoops(mesh, conn, loops.vertexLoop);
  const Index nv = mesh.numVertices();
  std::vector<double> h(nv, uniform);
  for (Index v = 0; v < nv; ++v) {
    double t = uniform;
    if (near.loop[1][v] != kInvalid) t = std::min(t, o.gapFraction * (near.d[0][v] + near.d[1][v]));
    for (int k = 0; k < 2; ++k)
      if (near.loop[k][v] != kInvalid)
        t = std::min(t,
                     o.loopFraction * loops.perimeter[near.loop[k][v]] + o.growth * near.d[k][v]);
    h[v] = t;
  }
  for (Index v = 0; v < nv; ++v)
    if (h[v] < uniform * (1 - 1e-9)) ++out.refinedVertices;
  const double least = *std::min_element(h.begin(), h.end());
  if (out.refinedVertices == 0 || least >= o.minRatio * uniform) {
    out.refinedVertices = 0;
    return out;
  }
  out.minEdgeLength = least;
  out.vertexSizing = std::move(h);
  return out;
}

}  // namespace rmiq::param
