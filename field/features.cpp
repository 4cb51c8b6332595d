// SPDX-License-Identifier: MIT
#include "field/features.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "field/field_geometry.h"
#include "mesh/error.h"
#include "mesh/io.h"

namespace rmiq::field {
namespace {

// Halfedge of the edge {a, b}, or kInvalid.
Index findEdge(const Connectivity& conn, Index a, Index b) {
  Index found = kInvalid;
  conn.forEachOutgoing(a, [&](Index h) {
    if (conn.to(h) == b) found = conn.edge(h);
    // the incoming boundary edge of a is not an outgoing halfedge of a: check prev(h)
    const Index p = Connectivity::prev(h);
    if (conn.from(p) == b) found = conn.edge(p);
  });
  return found;
}

FeatureVertexKind classify(const Connectivity& conn, const FieldGeometry& geo,
                           const FeatureGraph& g, Index v, double cornerTol) {
  const Index val = g.valence[v];
  if (val == 0) return FeatureVertexKind::None;
  if (val == 1) return FeatureVertexKind::ChainEnd;
  if (val >= 3) return FeatureVertexKind::Junction;
  // Two feature edges: the sectors between them. Outgoing halfedges ccw; the spoke edge(hs[k])
  // lies between face(hs[k-1]) and face(hs[k]).
  std::vector<Index> hs;
  conn.forEachOutgoing(v, [&](Index h) { hs.push_back(h); });
  const bool boundary = conn.isBoundaryVertex(v);
  const size_t n = hs.size();
  size_t start = 0;
  if (!boundary)
    while (start < n && !g.isFeatureEdge[conn.edge(hs[start])]) ++start;
  if (start == n) return FeatureVertexKind::OnCurve;  // cannot happen with valence 2
  double sector = 0;
  for (size_t k = 0; k < n; ++k) {
    const Index h = hs[(start + k) % n];
    if (k > 0 && g.isFeatureEdge[conn.edge(h)]) {
      if (std::abs(sector - kPi) > cornerTol) return FeatureVertexKind::Corner;
      sector = 0;
    }
    sector += geo.cornerAngle[h];
  }
  if (std::abs(sector - kPi) > cornerTol) return FeatureVertexKind::Corner;
  return FeatureVertexKind::OnCurve;
}

}  // namespace

FeatureGraph detectFeatures(const TriMesh& mesh, const Connectivity& conn,
                            const FeatureOptions& options,
                            const std::vector<std::array<Index, 2>>& userEdges) {
  return detectFeatures(mesh, conn, computeFieldGeometry(mesh, conn), options, userEdges);
}

FeatureGraph detectFeatures(const TriMesh& mesh, const Connectivity& conn, const FieldGeometry& geo,
                            const FeatureOptions& options,
                            const std::vector<std::array<Index, 2>>& userEdges) {
  const Index ne = conn.numEdges(), nv = mesh.numVertices();
  FeatureGraph g;
  g.isFeatureEdge.assign(ne, 0);
  const double sharp = options.featureAngleDeg * kPi / 180.0;
  for (Index e = 0; e < ne; ++e) {
    const Index h = conn.edgeHalfedge(e), o = conn.opposite(h);
    if (o == kInvalid) {
      g.isFeatureEdge[e] = 1;
      ++g.boundaryEdges;
      continue;
    }
    if (!options.detectSharpEdges) continue;
    const Vec3& a = geo.normal[Connectivity::face(h)];
    const Vec3& b = geo.normal[Connectivity::face(o)];
    if (std::atan2(a.cross(b).norm(), a.dot(b)) > sharp) {
      g.isFeatureEdge[e] = 1;
      ++g.sharpEdges;
    }
  }
  if (options.minSharpComponentEdges > 1 && g.sharpEdges > 0) {
    // Union-find over vertices joined by sharp edges; count edges per component.
    std::vector<Index> parent(nv);
    for (Index v = 0; v < nv; ++v) parent[v] = v;
    auto find = [&](Index v) {
      while (parent[v] != v) v = parent[v] = parent[parent[v]];
      return v;
    };
    auto sharpEdge = [&](Index e) { return g.isFeatureEdge[e] && !conn.isBoundaryEdge(e); };
    for (Index e = 0; e < ne; ++e) {
      if (!sharpEdge(e)) continue;
      const Index h = conn.edgeHalfedge(e);
      const Index a = find(conn.from(h)), b = find(conn.to(h));
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
    std::vector<Index> count(nv, 0);
    for (Index e = 0; e < ne; ++e)
      if (sharpEdge(e)) ++count[find(conn.from(conn.edgeHalfedge(e)))];
    for (Index e = 0; e < ne; ++e) {
      if (!sharpEdge(e) ||
          count[find(conn.from(conn.edgeHalfedge(e)))] >= options.minSharpComponentEdges)
        continue;
      g.isFeatureEdge[e] = 0;
      --g.sharpEdges;
      ++g.droppedSharpEdges;
    }
  }
  for (const auto& p : userEdges) {
    if (p[0] < 0 || p[1] < 0 || p[0] >= nv || p[1] >= nv)
      throw Error(ErrorCode::Mismatch,
                  "feature edge " + std::to_string(p[0]) + " " + std::to_string(p[1]) +
                      ": vertex index out of range (mesh has " + std::to_string(nv) + " vertices)");
    const Index e = findEdge(conn, p[0], p[1]);
    if (e == kInvalid)
      throw Error(ErrorCode::Mismatch, "feature edge " + std::to_string(p[0]) + " " +
                                           std::to_string(p[1]) +
                                           ": the two vertices are not joined by a mesh edge");
    if (!g.isFeatureEdge[e]) {
      g.isFeatureEdge[e] = 1;
      ++g.userEdges;
    }
  }
  g.valence.assign(nv, 0);
  for (Index e = 0; e < ne; ++e) {
    if (!g.isFeatureEdge[e]) continue;
    g.edges.push_back(e);
    const Index h = conn.edgeHalfedge(e);
    ++g.valence[conn.from(h)];
    ++g.valence[conn.to(h)];
  }
  g.kind.assign(nv, FeatureVertexKind::None);
  const double cornerTol = options.cornerAngleDeg * kPi / 180.0;
  for (Index v = 0; v < nv; ++v) {
    g.kind[v] = classify(conn, geo, g, v, cornerTol);
    if (g.isFeatureVertex(v)) g.featureVertices.push_back(v);
  }
  return g;
}

std::vector<std::array<Index, 2>> readFeatureEdgeFile(const std::string& path) {
  std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".obj") return readMeshFile(path).lines;
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::Unreadable, path + ": cannot open feature edge file");
  std::vector<std::array<Index, 2>> edges;
  std::string line;
  for (long lineNo = 1; std::getline(in, line); ++lineNo) {
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ss(line);
    long a, b;
    if (!(ss >> a)) continue;  // blank or comment line
    std::string rest;
    if (!(ss >> b) || (ss >> rest) || a < 0 || b < 0 || a > INT32_MAX || b > INT32_MAX)
      throw Error(ErrorCode::Unreadable,
                  path + ": line " + std::to_string(lineNo) + ": expected two vertex indices >= 0");
    edges.push_back({static_cast<Index>(a), static_cast<Index>(b)});
  }
  return edges;
}

double sharpFragmentation(const FeatureGraph& graph) {
  if (graph.sharpEdges == 0) return 0;
  const auto ends = std::count(graph.kind.begin(), graph.kind.end(), FeatureVertexKind::ChainEnd);
  return static_cast<double>(ends) / static_cast<double>(graph.sharpEdges);
}

std::vector<std::array<Index, 2>> mapFileVertexPairs(const std::vector<std::array<Index, 2>>& pairs,
                                                     const std::vector<Index>& fileVertex) {
  Index maxFile = -1;
  for (Index fv : fileVertex) maxFile = std::max(maxFile, fv);
  std::vector<Index> toMesh(static_cast<size_t>(maxFile + 1), kInvalid);
  for (Index v = 0; v < static_cast<Index>(fileVertex.size()); ++v)
    if (toMesh[fileVertex[v]] == kInvalid) toMesh[fileVertex[v]] = v;
  std::vector<std::array<Index, 2>> out;
  out.reserve(pairs.size());
  for (const auto& p : pairs) {
    std::array<Index, 2> q{};
    for (int k = 0; k < 2; ++k) {
      if (p[k] < 0 || p[k] > maxFile || toMesh[p[k]] == kInvalid)
        throw Error(ErrorCode::Mismatch, "feature edge " + std::to_string(p[0]) + " " +
                                             std::to_string(p[1]) + ": file vertex " +
                                             std::to_string(p[k]) + " is not in the mesh");
      q[k] = toMesh[p[k]];
    }
    out.push_back(q);
  }
  return out;
}

}  // namespace rmiq::field
