// SPDX-License-Identifier: MIT
// Local untangling of quads folded on the surface. The integer-grid map is valid, but a coarse
// quad whose corners are the exact images of its grid points can still be folded in 3D (a
// corner with scaled Jacobian <= 0 where the map bends over a curved region or next to a cone)
// or turned against the surface. Vertices of such quads are moved, one at a time, to the best
// of a few candidate positions on the input surface (towards the average of their neighbours,
// and a pattern search in the plane of its quads, projected), and a move is kept only if it
// raises the worst quality of the quads around the vertex (counted up to targetQuality), or
// keeps it and lowers their corner energy (UntangleOptions::energyQuality), so neighbours of a
// folded quad can make room for it: the worst quad around a moved vertex never gets worse than
// min(its quality, targetQuality). Vertices of two quads are not moved. The set of movable
// vertices grows by one ring while quads stay folded. The connectivity, and so the topology,
// does not change; stage 9 verifies the result as before.
#pragma once
#include <functional>

#include "mesh/meshes.h"
#include "verify/reference_surface.h"

namespace rmiq::remesh {

struct UntangleOptions {
  int sweeps = 60;              // passes over the movable vertices
  int ringGrowth = 3;           // at most this many extra rings around the bad quads become movable
  double targetQuality = 0.05;  // quads below this scaled Jacobian are "bad" (0 is folded)
  // Once the worst quad around a vertex is at targetQuality, moves may still lower the energy
  // sum over corners of max(0, energyQuality - corner value)^2 of its quads (without letting the
  // worst one drop): the neighbours of a folded quad make room for it.
  double energyQuality = 0.3;
  double minEnergyDecrease = 1e-3;  // a sweep whose moves lower the energy less has converged
  // This many sweeps without fewer folded quads count as converged too (the energy can keep
  // falling slowly around a fold that stays: botijo edge-rel 0.2, 5 folded quads left after
  // 60 sweeps and 1.3 s, the same 5 from the 4th sweep on).
  int stallSweeps = 8;
  // A vertex that found no better position is not tried again until a vertex of its quads has
  // moved (it would find none again: the same result, fewer closest-point queries).
  bool skipUnchanged = true;
  // A candidate's surface tests stop once one quad turned against the surface leaves it no
  // better than the best so far (the scores only fall with more tests: the same choice).
  bool stopAtRejection = true;
  // Also without folded quads: then the moves raise the quads below targetQuality (nearly
  // degenerate ones of a valid result), the worst around each moved vertex never lower.
  bool alsoWithoutFolds = false;
  // Optional: called after each sweep with the sweeps made and the quads still folded (or
  // turned against the surface).
  std::function<void(int sweeps, Index folded)> afterSweep;
};

struct UntangleResult {
  Index badBefore = 0, badAfter = 0;        // quads below the target quality
  Index foldedBefore = 0, foldedAfter = 0;  // folded (SJ <= 0) or turned against the surface
  Index moves = 0;
  Index visits = 0;        // vertices whose candidate positions were scored (moved or not)
  Index surfaceTests = 0;  // candidates' quads tested against the surface (closest points)
  int sweeps = 0;          // passes made over the movable vertices
};

UntangleResult untangleFoldedQuads(PolyMesh& quads, const TriMesh& surface,
                                   const UntangleOptions& options = {});
UntangleResult untangleFoldedQuads(PolyMesh& quads, const verify::ReferenceSurface& surface,
                                   const UntangleOptions& options = {});

// `passes` Jacobi passes of Laplacian smoothing on the surface: every interior vertex moves
// by `lambda` towards the average of its edge neighbours and is projected back onto the
// surface (closest point); boundary vertices stay. For quads placed on an inspection surface
// (paper Fig. 7: "mapped back onto the sphere and smoothed"), not for the quads on the input.
void smoothOnSurface(PolyMesh& quads, const verify::ReferenceSurface& surface, int passes,
                     double lambda = 0.5);

}  // namespace rmiq::remesh
