// SPDX-License-Identifier: MIT
// Target edge lengths refined around small or close boundary loops (holes).
//
// A grid of one edge length must resolve every hole: a boundary loop lies on grid lines, so
// it needs some grid edges around it, and the strip between two holes at least one quad
// across. With a uniform size the whole surface then gets the grid of its narrowest gap:
// plane_holes (27 windows 0.9% of the diagonal apart) gave 21759-27793 quads at every
// edge-rel from 0.01 to 0.2 (about 7 quads asked at 0.2). Refining only near the holes keeps
// the rest of the surface at the requested size.
//
// With d1 <= d2 the distances (along mesh edges) from a vertex to its two nearest boundary
// loops and P1, P2 their perimeters, the target at the vertex is
//   min(uniform, gapFraction (d1 + d2), loopFraction P_k + growth d_k for k = 1, 2).
// d1 + d2 is the width of the strip between the two loops where the vertex lies in it, so the
// first term puts 1 / gapFraction quads across every gap; the others at least
// 1 / loopFraction edges around every loop. Both grow away from the loops, so the sizing is
// graded (E3 of stage 6 follows it, paper Sec. 3.2).
#pragma once
#include <vector>

#include "mesh/connectivity.h"
#include "mesh/types.h"

namespace rmiq::param {

struct LocalSizingOptions {
  bool enabled = true;         // rmiq remesh --no-local-sizing turns it off
  double gapFraction = 0.5;    // 2 quads across the strip between two loops
  double loopFraction = 0.25;  // at least 4 edges around a loop
  double growth = 0.5;         // of the loop term, per unit of distance from the loop
  // Only a sizing that goes below this x the uniform size somewhere is returned: a milder one
  // is within what the scale ladder absorbs anyway (hand_lowres edge-rel 0.2, its wrist 26%
  // finer: 160 quads uniform, 202 with it).
  double minRatio = 0.5;
};

struct LocalSizing {
  std::vector<double> vertexSizing;  // per vertex; empty if the uniform size holds (see minRatio)
  Index loops = 0;                   // boundary loops of the mesh
  Index refinedVertices = 0;         // vertices whose target is below the uniform size
  double minEdgeLength = 0;          // the smallest target (the uniform size if none)
};

// `uniform` > 0 is the requested edge length (world units).
LocalSizing boundaryLoopSizing(const TriMesh& mesh, const Connectivity& conn, double uniform,
                               const LocalSizingOptions& options = {});

}  // namespace rmiq::param
