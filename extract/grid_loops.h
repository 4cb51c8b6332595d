// SPDX-License-Identifier: MIT
// A closed grid line as a path of triangles.
//
// Where extraction finds two grid points joined by two edges (double_edges.h), the iso-line
// through them closes after two units around a handle. The search can forbid that by asking
// the translation of that loop to be at least 3 units (remesh.cpp), as it asks a separator to
// keep two cones apart: the loop's translation is the composition of the transitions it
// crosses, a linear expression in the integer variables (GridProblem::pathExpression). This
// file finds the triangles such a loop crosses, by walking a straight grid line of the map
// through the mesh with exact predicates.
#pragma once
#include <optional>
#include <vector>

#include "extract/sanitize.h"

namespace rmiq::extract {

struct GridLoop {
  Index face = kInvalid;       // the path starts and ends in this face
  std::vector<Index> crossed;  // halfedges crossed, each the one of the face being left
  // units x step: the start point plus this is the start point again after the loop
  Vec2 translation = Vec2::Zero();
};

// The path of the straight line from `start` (strictly inside `face`, in its chart) along
// `units` x `step` (an axis direction of length 1), if the line comes back to `start` there:
// nothing when it passes through a mesh vertex, reaches the boundary, crosses more than
// maxCrossings edges or ends elsewhere. All tests are exact (the points are dyadic).
std::optional<GridLoop> traceGridLoop(const Connectivity& conn, const SanitizedMap& map, Index face,
                                      const Vec2& start, const Vec2& step, int units,
                                      Index maxCrossings = 1000000);

}  // namespace rmiq::extract
