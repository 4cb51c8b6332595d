// SPDX-License-Identifier: MIT
// Local untangling of quads folded on the surface. The integer-grid map is valid, but a coarse
// quad whose corners are the exact images of its grid points can still be folded in 3D (a
// corner with scaled Jacobian <= 0 where the map bends over a curved region or next to a cone)
// or turned against the surface. Vertices of such quads are moved, one at a time, to the best
// of a few candidate positions on the input surface (towards the average of their neighbours,
// projected), and a move is kept only if it raises the worst quality of the quads around the
// vertex: the search never makes a quad worse than the worst one it started from. The set of
// movable vertices grows by one ring while quads stay folded. The connectivity, and so the
// topology, does not change; stage 9 verifies the result as before.
#pragma once
#include "mesh/meshes.h"

namespace rmiq::remesh {

struct UntangleOptions {
  int sweeps = 60;              // passes over the movable vertices
  int ringGrowth = 3;           // at most this many extra rings around the bad quads become movable
  double targetQuality = 0.05;  // quads below this scaled Jacobian are "bad" (0 is folded)
};

struct UntangleResult {
  Index badBefore = 0, badAfter = 0;        // quads below the target quality
  Index foldedBefore = 0, foldedAfter = 0;  // folded (SJ <= 0) or turned against the surface
  Index moves = 0;
};

UntangleResult untangleFoldedQuads(PolyMesh& quads, const TriMesh& surface,
                                   const UntangleOptions& options = {});

}  // namespace rmiq::remesh
