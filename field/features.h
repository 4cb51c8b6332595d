// SPDX-License-Identifier: MIT
// Stage 1a: the feature graph. Feature edges are the curves the cross field must follow
// exactly (hard constraints) and that later map to integer iso-lines (paper Sec. 3.4,
// "features"): every boundary edge, plus sharp edges (dihedral angle above a threshold)
// or edges given by the user. Feature vertices are the points of the feature graph that
// the later map keeps fixed like cones: chain ends, corners and junctions.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "field/field_geometry.h"
#include "mesh/connectivity.h"
#include "mesh/meshes.h"

namespace rmiq::field {

struct FeatureOptions {
  bool detectSharpEdges = true;   // false = only boundary edges (and user edges) are features
  double featureAngleDeg = 35.0;  // an interior edge is sharp if its face normals differ by more
  // Sharp edges whose connected component (of sharp edges only) has fewer edges than this are
  // dropped as noise (scans have isolated creased edges). 1 keeps every sharp edge.
  Index minSharpComponentEdges = 1;
  // A feature vertex with two feature edges is a corner when one of the two sectors between
  // them has an angle sum differing from 180 degrees by more than this.
  double cornerAngleDeg = 35.0;
};

enum class FeatureVertexKind : std::uint8_t {
  None = 0,      // not on a feature curve
  OnCurve = 1,   // interior point of a feature chain (two feature edges, no corner)
  ChainEnd = 2,  // exactly one feature edge
  Corner = 3,    // two feature edges meeting at a sharp turn
  Junction = 4,  // three or more feature edges
};

struct FeatureGraph {
  std::vector<char> isFeatureEdge;      // per edge of the Connectivity
  std::vector<Index> edges;             // feature edges, ascending
  std::vector<Index> valence;           // per vertex: number of incident feature edges
  std::vector<FeatureVertexKind> kind;  // per vertex
  std::vector<Index> featureVertices;   // ascending: ChainEnd, Corner and Junction vertices
  Index boundaryEdges = 0, sharpEdges = 0,
        userEdges = 0;          // how the edges were found (overlaps counted once, in this order)
  Index droppedSharpEdges = 0;  // sharp edges in components below options.minSharpComponentEdges

  bool isFeatureVertex(Index v) const {
    return kind[v] == FeatureVertexKind::ChainEnd || kind[v] == FeatureVertexKind::Corner ||
           kind[v] == FeatureVertexKind::Junction;
  }
};

// Boundary edges plus (if options.detectSharpEdges) edges whose dihedral angle exceeds
// options.featureAngleDeg, plus `userEdges` given as vertex pairs of `mesh` (an unknown pair
// throws Error(Mismatch) naming it).
FeatureGraph detectFeatures(const TriMesh& mesh, const Connectivity& conn,
                            const FeatureOptions& options = {},
                            const std::vector<std::array<Index, 2>>& userEdges = {});
// The same with the mesh's field geometry computed once by the caller (it is needed by every
// field stage: computeCrossField, computeMatchingsAndCones take it too).
FeatureGraph detectFeatures(const TriMesh& mesh, const Connectivity& conn, const FieldGeometry& geo,
                            const FeatureOptions& options = {},
                            const std::vector<std::array<Index, 2>>& userEdges = {});

// How broken the detected sharp edges are: chain ends (vertices with one feature edge) per sharp
// edge (of a graph detected without user edges, whose open polylines would count); 0 without
// sharp edges. Creases of a CAD model run from corner to corner; on scans the
// "sharp" edges are noise in short broken pieces. With every sharp edge kept
// (minSharpComponentEdges 1, default angle): the CAD meshes of ../shared/meshes 0 to 0.004 and
// plane_holes 0.13; the scans 0.45 to 1.3 (botijo, bunny, igea, rocker-arm, ...).
double sharpFragmentation(const FeatureGraph& graph);

// Feature edge file: one edge per line as two vertex indices (0-based), `#` starts a comment;
// an OBJ file instead contributes its `l` elements (1-based in the file, returned 0-based).
// Throws Error(Unreadable) with file and line on malformed input.
std::vector<std::array<Index, 2>> readFeatureEdgeFile(const std::string& path);

// Maps vertex pairs given in file numbering to the prepared mesh (PreparedMesh::fileVertex);
// pairs that touch a dropped vertex throw Error(Mismatch).
std::vector<std::array<Index, 2>> mapFileVertexPairs(const std::vector<std::array<Index, 2>>& pairs,
                                                     const std::vector<Index>& fileVertex);

}  // namespace rmiq::field
