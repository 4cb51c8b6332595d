// SPDX-License-Identifier: MIT
// Stage 5: singularity separators (paper Sec. 3.3 "Singularity Separation").
//
// The paper grows a geodesic disc of radius sqrt(2) around every cone of the decimated map M_-
// and keeps the pairs of cones joined by a *straight* path (no other cone on it, not bent
// around a boundary corner or a cone of angle > 2 pi); each pair becomes one linear condition
// (5) on the difference vector expressed in a common chart. This stage finds those pairs.
//
// Method (heuristic, floating point with a relative tolerance; its output only guides the
// optimizer, validity is decided exactly elsewhere):
//  1. For every cone a and every face f incident to a (corner c at a, p = uv[c]), faces are
//     unfolded breadth first in the chart of f, composing the transitions: a face may be
//     unfolded several times at different positions (near cones the unfolding is not a
//     covering). Only edges that come within `radius` of p and meet the corner angle of a in f
//     are crossed. The budget `maxFaceVisits` is shared by all faces incident to one cone.
//  2. Every cone corner q of an unfolded face with 0 < |q - p| < radius whose direction lies in
//     the corner angle of a in f is a candidate. The angle is inclusive of its first edge
//     (a -> next corner) and of its second edge only on the boundary, so every direction at a
//     belongs to exactly one incident face.
//  3. A candidate is verified by a straight walk from p towards q through the faces (crossing
//     edges via the transitions). It succeeds when it arrives at cone b at q. It is rejected when
//     it runs into another cone (or another copy of b), leaves the domain through a boundary
//     edge, or disagrees with the unfolding. A walk through a regular (non-cone) vertex is
//     continued in the face of that vertex's ring that holds the direction (and rejected if
//     none does: the path would leave the domain at a boundary vertex); walks along edges are
//     followed too.
//  4. A straight path is determined by its start corner and direction, so paths are compared by
//     (corner, direction) at both ends: each geometric path is reported once, although it is
//     found from both of its ends (a path from a cone to a copy of itself too).
// Limitations: decisions within the tolerance (a vertex "on" the path, a direction "along" an
// edge) are not exact; a pair at exactly `radius` is not reported (strict <); a path of a
// shape the walk cannot follow through a degenerate or flipped face is dropped (rejectedOther)
// rather than repaired; when a cone's budget runs out its remaining candidates are not searched.
#pragma once
#include <array>
#include <cmath>
#include <vector>

#include "decimate/rigid.h"
#include "mesh/types.h"

namespace rmiq::separate {

// A seamless triangulation: each face has its own chart; across every interior edge the two
// charts differ by a rigid grid transformation (quarter-turn rotation + translation).
struct SeamlessMesh {
  std::vector<std::array<Index, 3>> faces;
  std::vector<Vec2> uv;  // per corner c = 3f+i, in the chart of face f
  // per halfedge h = 3f+i (from corner i to corner (i+1)%3); kInvalid on the boundary
  std::vector<Index> opposite;
  // per halfedge: chart(face h) -> chart(face opposite(h)); identity on the boundary
  std::vector<decimate::Rigid> transition;
  std::vector<char> cone;  // per vertex: 1 if the vertex is a cone (singularity)
};

struct ConePath {
  // vertices, coneA != coneB (or equal: a path from a cone to a copy of itself is allowed and
  // reported)
  Index coneA = kInvalid, coneB = kInvalid;
  Index startCorner = kInvalid;  // corner 3f+i at coneA: the straight path leaves coneA into face f
  Index endCorner = kInvalid;    // corner 3g+j at coneB of the face g the path arrives in
  // Halfedges crossed in order, each given as the halfedge of the face being left. Includes the
  // face changes while the path passes through a regular vertex (rotating in its ring), so
  // composing transition[crossed[0]], transition[crossed[1]], ... maps chart(f) to chart(g).
  std::vector<Index> crossed;
  Vec2 delta = Vec2::Zero();  // uv(coneB) - uv(coneA) expressed in the chart of the start face
  double length = 0;          // |delta|
};

struct SeparatorOptions {
  double radius = std::sqrt(2.0);  // pairs closer than this (parameter units) are reported
  // per cone: bound on unfolded faces (near other cones unfolding can repeat); shared by the
  // faces incident to the cone, and also the step cap of one straight walk
  Index maxFaceVisits = 20000;
  // Relative tolerance: two points closer than tolerance * (1 + max |uv| + radius) coincide
  // (a vertex on the path, a path along an edge, the arrival at the target).
  double tolerance = 1e-9;
};

// Counters of one run (for reports and tests).
struct SeparatorStats {
  Index cones = 0;             // vertices flagged as cones
  Index facesUnfolded = 0;     // face copies unfolded over all cones
  Index budgetExhausted = 0;   // cones whose unfolding stopped at maxFaceVisits
  Index candidates = 0;        // (start corner, cone copy) within the radius and the corner angle
  Index rejectedCone = 0;      // the straight walk ran into another cone
  Index rejectedBoundary = 0;  // the straight walk left the domain
  Index rejectedOther = 0;  // the walk disagreed with the unfolding, degenerate geometry, step cap
  Index duplicates = 0;     // paths found again (from their other end)
  Index paths = 0;          // paths reported
};

// Every pair of cones joined by a straight, obstacle-free path of length < radius inside the
// flat metric of the map (paper Sec. 3.3): the path is a straight segment in the unfolded
// charts, it does not pass through any other vertex that is a cone (those pairs are rejected),
// and it is reported once per unordered pair and homotopy class. A mesh without cones gives an
// empty result. Throws Error(Mismatch) when the array sizes or indices do not fit together.
std::vector<ConePath> closeConePairs(const SeamlessMesh& mesh,
                                     const SeparatorOptions& options = {});
std::vector<ConePath> closeConePairs(const SeamlessMesh& mesh, const SeparatorOptions& options,
                                     SeparatorStats* stats);

}  // namespace rmiq::separate
