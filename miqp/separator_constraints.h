// SPDX-License-Identifier: MIT
// Stage 5 in the variables of stage 6 (paper Sec. 3.3): the close cone pairs of the current
// solution (separate/separators.h) become sign-fixed separators |du| >= 1 or |dv| >= 1 (the
// larger component of the current difference; both for diagonal neighbours), with the
// difference expressed in the chart of the first cone through the transitions along the path
// (translations are variables).
#pragma once
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "miqp/branch_and_bound.h"
#include "separate/separators.h"

namespace rmiq::miqp {

// M_- under solution x as the separator search sees it.
separate::SeamlessMesh seamlessMesh(const decimate::DecimatedMap& minus, const GridProblem& problem,
                                    const solver::Vector& x);

struct Separator {
  separate::ConePath path;
  solver::LinearRow row;  // s * (delta_axis) >= 1
  std::string key;  // pair, homotopy class of the path and separated component (add each once)
};
// One row per path on its larger component; a second on the smaller one when that is at least
// `diagonalThreshold` (grid units) in x: the pair is then a diagonal neighbour, and rounding
// one axis alone can swap its order on the other, which flips the thin triangles between
// the two (botijo edge-rel 0.2: Farkas certificates of two orientation rows of such a
// triangle). Measured with 0.5: botijo 0.2 88478 -> 471 quads, fandisk --layout 2975 -> 94,
// deckel 0.05 11016 -> 5461, face 0.05 2399 -> 811, fertility 0.05 734 -> 402; but hand 0.05
// 1088 -> 1750 and random sphere 2 (quads checked on the sphere) folded at every scale, so it
// is off by default (infinity).
std::vector<Separator> separatorConstraints(
    const GridProblem& problem, const solver::Vector& x,
    const std::vector<separate::ConePath>& paths,
    double diagonalThreshold = std::numeric_limits<double>::infinity());

// A grid loop's length bound (paper Sec. 3.3's separator idea for a handle instead of a cone
// pair): the loop that leaves corner `corner`'s face, crosses the halfedges `crossed` and comes
// back to it (extract::GridLoop) is translated by the transitions it crosses; where its grid
// line closes after 2 units, two grid edges join the same two grid points and the quad mesh is
// not manifold there. The row sign * (translation on its larger axis) >= minUnits, or nothing
// when the loop also rotates, or its translation under x is shorter than 1. `key` (optional)
// receives the translation's expression (the same loop in any round has the same key).
std::optional<solver::LinearRow> gridLoopRow(const GridProblem& problem, const solver::Vector& x,
                                             Index corner, const std::vector<Index>& crossed,
                                             double minUnits, std::string* key = nullptr);

struct SeparatorStageOptions {
  separate::SeparatorOptions search;
  int maxRounds = 8;
  // A separated configuration has few close partners per singular vertex (on the grid, 8
  // within distance sqrt 2). When round 0 finds more close pairs per singular vertex than
  // this, the requested grid is too coarse for the singularities: the stage stops and names
  // the scale at which the pairs of round 0 would be few enough (Input_wheel edge-rel 0.05:
  // 7269 pairs for 693 singular vertices, one relaxation with their rows did not end in
  // 100 s). Measured: 4 started fertility 0.1 / 0.2, bunny 0.2 and face 0.2 at needlessly
  // large scales (735 / 749 / 242 / 171 quads; with 8: 373 / 400 / 120 / 87).
  double maxPairsPerSingular = 8.0;
  // ... and at most this many in all: every row is dense in the reduced variables of a large
  // problem (Input_wheel edge-rel 0.05: 11504 rows of round 0 at start scale 2.83, each of
  // hundreds of terms; the separator stage then took 80 s and a relaxation of the search
  // over 15 s). plane_holes 0.05 has 2501, the other meshes of the corpus fewer than 700.
  Index maxPairs = 3000;
  // Round 0 first searches a quarter of the radius (1/16 of the area to unfold): when that
  // already finds more pairs than the budget, their shortest name the same scale as all pairs
  // would (Input_wheel edge-rel 0.1 with its sharp edges: 1.8 -> 0.3 s for scale 22.6).
  bool quarterRadiusFirst = true;
  // separatorConstraints: rows on both axes from this smaller component (off by default)
  double diagonalThreshold = std::numeric_limits<double>::infinity();
  std::function<void(const std::string&)> log;  // optional: one line per round (rmiq -v)
};
struct SeparatorStage {
  std::vector<solver::LinearRow> rows;
  Index pairs = 0;
  int rounds = 0;
  bool relaxationFeasible =
      true;  // false: the last relaxation failed (the rows of that round are dropped)
  // > 1: round 0 found too many close pairs (maxPairsPerSingular); at `scale` times the
  // problem's scale few enough are left, and `rows` is empty. Powers of sqrt 2.
  double scale = 1;
};
// Solve the relaxation, add separators for the close pairs, re-solve, until no new pair.
SeparatorStage computeSeparators(const decimate::DecimatedMap& minus, const GridProblem& problem,
                                 const SeparatorStageOptions& options, const solver::QpOptions& qp);

}  // namespace rmiq::miqp
