// SPDX-License-Identifier: MIT
// The data model: plain arrays, no hidden state.
//  - TriMesh: positions + triangles (what the pipeline works on).
//  - PolyMesh: positions + polygons in CSR form (quad meshes, raw input).
//  - ParamMesh: a TriMesh with one 2D parameter point per corner (a map,
//    seams appear as differing corner values on the two sides of an edge).
#pragma once
#include <array>
#include <vector>

#include "mesh/types.h"

namespace rmiq {

struct TriMesh {
  std::vector<Vec3> positions;
  std::vector<std::array<Index, 3>> faces;

  Index numVertices() const { return static_cast<Index>(positions.size()); }
  Index numFaces() const { return static_cast<Index>(faces.size()); }
};

struct PolyMesh {
  std::vector<Vec3> positions;
  std::vector<Index> faceStart{0};  // face f has corners [faceStart[f], faceStart[f+1])
  std::vector<Index> corners;       // vertex index per corner

  Index numVertices() const { return static_cast<Index>(positions.size()); }
  Index numFaces() const { return static_cast<Index>(faceStart.size()) - 1; }
  Index degree(Index f) const { return faceStart[f + 1] - faceStart[f]; }
  const Index* face(Index f) const { return corners.data() + faceStart[f]; }
  void addFace(std::initializer_list<Index> vs) { addFace(vs.begin(), vs.end()); }
  template <class It>
  void addFace(It begin, It end) {
    corners.insert(corners.end(), begin, end);
    faceStart.push_back(static_cast<Index>(corners.size()));
  }
};

// Corner c = 3f + i is corner i of face f; uv[c] is its parameter point.
struct ParamMesh {
  TriMesh mesh;
  std::vector<Vec2> uv;
};

PolyMesh toPolyMesh(const TriMesh& m);
double boundingBoxDiagonal(const std::vector<Vec3>& positions);
// Mean length of the face sides (an interior edge counted twice); 0 without faces.
double meanEdgeLength(const TriMesh& m);
double meanEdgeLength(const PolyMesh& q);

}  // namespace rmiq

namespace rmiq {
// Splits every polygon of degree d into d quads through its edge midpoints and
// centroid (the trivial quad subdivision; the surface is unchanged).
PolyMesh splitIntoQuads(const PolyMesh& m);
}  // namespace rmiq
