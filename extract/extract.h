// SPDX-License-Identifier: MIT
// Stage 8: quad mesh extraction from an integer-grid map (QEx, Ebke, Bommes,
// Campen, Kobbelt 2013; the paper's Fig. 2 and step 6).
//
// Input: a triangle mesh with one UV per corner (seams are corners of one vertex
// with different UVs; transitions R90^r a + t, t in Z^2, are recovered from them).
// Output: the quad mesh whose vertices are the integer grid points of the map and
// whose edges are the unit pieces of integer iso-lines; each vertex carries its
// location on the input triangle (barycentric), its position is interpolated there.
//
// Pipeline (one file each): sanitize.h makes the map exactly consistent;
// grid_points.h finds the grid points on vertices, edges and in triangles;
// cells.h merges the pieces of each open grid square across triangles into open
// quads; extract.cpp names their 4 corners and writes the quads. All
// inside/on-edge/on-vertex/which-side decisions are exact (exact_geometry.h).
//
// Imperfect maps (flipped or degenerate triangles, as MIQ and QuadCover produce)
// never make it crash or loop: whatever closes is returned, what does not is
// counted and located in ExtractStats.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "extract/double_edges.h"
#include "extract/fold_holes.h"
#include "extract/grid_loops.h"
#include "extract/grid_points.h"
#include "extract/sanitize.h"
#include "mesh/meshes.h"

namespace rmiq::extract {

struct ExtractOptions {
  SanitizeOptions sanitize;  // noise snapping of the input (see sanitize.h)
  double maxGridSquares =
      2e8;  // resource limit on the squares the triangles' UV boxes cover;
            // beyond it Error(Unsupported) is thrown instead of running out of memory
  FoldHoleOptions foldHoles;  // closing open faces that cover their square several times
  // Where a grid point goes when its merged copies (inside a fold-over) include exactly one
  // copy C on a cone vertex and the kept copy F is another one: (1 - w) F + w C. 0 keeps F
  // (on the surface, = vertexLocation). QEx's reference outputs (shared/qex-suite) show
  // w = 0.4; that point is off the surface in general, vertexLocation stays F.
  double coneCopyWeight = 0.0;
  // Two grid edges between the same two grid points (a grid two units around a handle): a
  // sheet of quads is inserted along the chord through one of them (double_edges.h) instead
  // of dropping their 4 quads as non-manifold.
  bool splitDoubleEdges = true;
  Index maxReported = 64;  // unclosed faces listed with their location
};

// An open quad (preimage of one grid square) that did not get 4 distinct corners.
struct UnclosedFace {
  Index triangle = kInvalid;      // a triangle holding a piece of it
  Vec3 position = Vec3::Zero();   // centroid of that triangle
  IPoint square;                  // the grid square, lower-left corner, in that triangle's chart
  int cornersFound = 0;           // grid points found at its 4 corners
  bool rotationConflict = false;  // its pieces close up with a rotation (a cone inside the face)
};

struct ExtractStats {
  // the map
  Index triangles = 0, flippedTriangles = 0, degenerateTriangles = 0;  // exact UV orientation
  Index seamEdges = 0;
  std::array<Index, 4> rotationHistogram{};  // seam edges per quarter-turn rotation
  Index undeterminedRotations = 0;           // seam edges of zero UV length
  Index cones = 0, nonIntegerCones = 0;      // interior vertices with rotating holonomy
  Index inconsistentVertices = 0;            // holonomy a non-zero translation
  Index snappedBoundaryCoords = 0;
  double quantum = 0;  // UVs were rounded to multiples of this power of two
  // the grid
  Index gridPoints = 0, gridPointsOnVertices = 0, gridPointsOnEdges = 0, gridPointsInFaces = 0;
  Index cells = 0;                // (open square ∩ open triangle) pieces
  Index openFaces = 0;            // connected unions of cells
  Index unbridgedDegenerate = 0;  // edges between two degenerate triangles (not bridged)
  // the result
  Index quads = 0;
  Index unclosedFaces = 0;     // open faces without 4 distinct corners, or with a rotation conflict
  Index duplicateQuads = 0;    // closed faces repeating an emitted quad (dropped)
  Index nonManifoldQuads = 0;  // closed faces on an edge used twice in one direction or by
                               // more than two quads (overlaps at fold-overs; dropped)
  Index mergedGridPoints = 0;  // grid points identified with another one at the same quad corner
                               // (several copies of one grid point inside a fold-over)
  Index foldFlaps = 0;         // open faces with flipped pieces covering their square 0 times
                               // (dissolved into the quads around them)
  Index closedFoldGroups = 0;  // open faces covering their square n >= 1 times that did not close
                               // on their own, closed from the quads around them (fold_holes.h)
  Index foldQuads = 0;         // the quads they gave
  Index dissolvedDoublets =
      0;  // valence-2 vertices of those tilings, their two quads merged into one
  Index blendedVertices = 0;   // vertices placed by ExtractOptions::coneCopyWeight
  Index unusedGridPoints = 0;  // grid points no quad uses (dropped)
  Index doubledEdgePairs =
      0;                 // grid point pairs joined by two edges (ExtractOptions::splitDoubleEdges)
  Index sheetQuads = 0;  // quads the sheets split into two added (0 if none or it failed)
  std::vector<UnclosedFace> unclosed;  // up to ExtractOptions::maxReported
  // True when every open face closed into a quad.
  bool complete() const { return unclosedFaces == 0 && nonManifoldQuads == 0; }
};

struct ExtractResult {
  PolyMesh quads;                            // ccw in the map's orientation
  std::vector<SurfacePoint> vertexLocation;  // per quad vertex: triangle + barycentric coordinates
  // Per grid point pair joined by two edges: the loop of its grid line (2 units around a handle)
  // as a path of the map's triangles, for the search to make longer (grid_loops.h).
  std::vector<GridLoop> doubledEdgeLoops;
  ExtractStats stats;
};

// `map.uv` holds one UV per corner (3f+i) of `map.mesh`, which must be a valid
// manifold, oriented triangle mesh (prepareParamMesh). The map is not modified.
ExtractResult extractQuadMesh(const ParamMesh& map, const ExtractOptions& options = {});

}  // namespace rmiq::extract
