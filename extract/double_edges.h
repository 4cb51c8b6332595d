// SPDX-License-Identifier: MIT
// Two grid edges between the same two grid points.
//
// Where a valid map's grid goes only two units around a handle, an iso-line closes after
// two edges: grid points a and b are joined by two distinct edges, each between two quads.
// The quads form a manifold cell complex, but an indexed mesh names an edge by its two
// vertices, so its 4 quads on {a, b} look non-manifold (measured in session 17 on fertility
// edge-rel 0.1, rolling_stage 0.05 and botijo 0.2: every quad the manifold filter dropped was
// in such a group). Instead of a grid sqrt 2 finer everywhere, one sheet of quads is inserted
// along the dual chord through one of the two edges: every quad the chord crosses is split in
// two at the midpoints of its crossed edges, so the edge gets a midpoint and the two edges
// between a and b are no longer a pair. The midpoints are the images of half-integer points
// of the map (the locator), so the new vertices lie on the grid's iso-lines on the surface.
//
// The decisions are combinatorial only. The 4 quads are paired into the two edges from the
// fan around a (or b): in the true complex the quads around an interior vertex form one
// cycle, and of the two possible pairings exactly one gives one cycle.
#pragma once
#include <array>
#include <functional>
#include <optional>
#include <vector>

#include "extract/grid_points.h"
#include "mesh/types.h"

namespace rmiq::extract {

// The surface point of quad `quad` at the combination of its 4 corners with `weights` (a
// point of its closed grid square, corners ccw), or nothing when it cannot be found.
using QuadPointLocator =
    std::function<std::optional<SurfacePoint>(Index quad, const std::array<double, 4>& weights)>;

struct DoubleEdgeSplit {
  bool ok = false;         // every pair split and the result manifold; else `quads` is empty
  Index doubledPairs = 0;  // vertex pairs joined by two edges
  Index sheets = 0;        // chords split
  Index addedQuads = 0;
  std::vector<std::array<Index, 4>> quads;  // the split quads (ccw, as the input)
  std::vector<SurfacePoint> newPoints;      // new vertex firstNewId + i (edge midpoints, centres)
};

// `quads` (vertex ids, ccw) must be manifold except for vertex pairs used by exactly 4
// distinct quads, 2 in each direction; anything else, or a pairing that cannot be decided
// (a and b both on the boundary or next to another such pair), or a point the locator cannot
// find, gives ok = false.
DoubleEdgeSplit splitDoubleEdges(const std::vector<std::array<Index, 4>>& quads, Index firstNewId,
                                 const QuadPointLocator& locate);

// Whether `quads` is edge-manifold: no directed edge twice, no vertex pair in more than 2 quads.
bool edgeManifold(const std::vector<std::array<Index, 4>>& quads);

}  // namespace rmiq::extract
