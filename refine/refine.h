// SPDX-License-Identifier: MIT
// Stage 7: refinement of the integer-grid map (paper Sec. 3.4 "Refinement"). The map of
// stage 6 is linear on the few large triangles of M_-; where neighbouring triangles are
// distorted differently the quads crossing their edge bend. Here M_int is subdivided 1:4
// until its edges are shorter than `maxEdge` grid units, and E4 is minimised again on the
// finer triangulation with everything integer kept (cones and feature corners, feature
// iso-values, the transitions of M_int) and the orientation constraints lazily enforced.
// The result is an integer-grid map on the finer triangulation, or nothing (the caller keeps
// M_int) when the solve fails or a triangle would flip.
#pragma once
#include <array>
#include <vector>

#include "miqp/branch_and_bound.h"

namespace rmiq::refine {

struct RefineOptions {
  double maxEdge = 1.0;     // grid units
  int maxLevels = 3;        // 1:4 subdivisions at most
  Index maxFaces = 200000;  // stop subdividing before this many triangles
  double alpha = 0.5;
  solver::QpOptions qp;
};

struct RefinedMap {
  bool ok = false;
  int levels = 0;
  ParamMesh map;                  // the finer triangulation with its integer-grid map
  std::vector<Index> parentFace;  // per face: its triangle of M_-
  std::vector<std::array<Vec3, 3>>
      parentBary;     // per face: its corners in barycentric coordinates of the parent
  double energy = 0;  // E4 after the re-optimisation
  std::string message;
};

// `integer` must be valid (solveIntegerGridMap); its problem must still be set.
RefinedMap refineMap(const decimate::DecimatedMap& minus, const miqp::IntegerGridMap& integer,
                     const RefineOptions& options = {});

}  // namespace rmiq::refine
