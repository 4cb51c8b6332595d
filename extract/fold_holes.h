// SPDX-License-Identifier: MIT
// Closing the open faces that cover their grid square more than once (fold-overs).
//
// Around a cone inside a fold-over, the preimage of one open grid square can be a
// single connected union of cells covering the square n >= 2 times: n quads of the
// reference (QEx traces the iso-line between them; merging open cells cannot see
// it, the fold connects the sheets). Such a group is closed afterwards, from the
// quads already emitted around it: its n sheets are the n quads, one grid point
// copy per square corner each, that fill the hole the group leaves, i.e. whose
// every edge is either an existing boundary edge reversed or an edge shared by two
// of the n quads. Decisions are combinatorial only (vertex ids and edges).
#pragma once
#include <array>
#include <vector>

#include "mesh/types.h"

namespace rmiq::extract {

struct FoldHoleOptions {
  int maxSheets = 3;              // groups covering their square more often are left open
  int maxCandidateQuads = 256;    // per group: corner-choice products beyond this are left open
  int maxOpenEdges = 2;           // a tiling may leave this many edges to neighbouring open groups
};

// One open face to close: `sheets` quads, corner k of each taken from corners[k]
// (output vertex ids: representatives of the grid point copies seen there).
struct FoldHoleGroup {
  int sheets = 1;
  std::array<std::vector<Index>, 4> corners;
};

// Appends the quads closing the groups to `quads` (ccw corner order 0..3); closed[i]
// tells whether group i was closed. Groups are closed greedily, fewest open edges first
// (a group next to another open group leaves the edges between them open until that one
// closes). Returns the number of quads added.
// filledBy (optional) receives, per added quad, the index of its group.
Index closeFoldHoles(const std::vector<FoldHoleGroup>& groups, const FoldHoleOptions& options,
                     std::vector<std::array<Index, 4>>& quads, std::vector<bool>& closed,
                     std::vector<Index>* filledBy = nullptr);

// Dissolves the doublets the tilings above create: a vertex v used by exactly two quads
// (v, a, x, c) and (v, c, y, a), which share both of its edges (valence 2), at least one
// of them a fold quad (index >= firstFold), becomes the one quad (a, x, c, y) covering the
// same region. Repeated until none is left (the merged quad counts as a fold quad). Only
// doublets of our own tilings are touched: elsewhere the quads are the map's, and a doublet
// there is the map's (QEx keeps those too). Returns the number of vertices dissolved.
Index dissolveFoldDoublets(std::vector<std::array<Index, 4>>& quads, size_t firstFold);

}  // namespace rmiq::extract
