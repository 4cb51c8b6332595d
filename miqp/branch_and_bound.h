// SPDX-License-Identifier: MIT
// Stage 6: the mixed-integer problem (P2) on M_- (paper Sec. 3.1, 3.4) by branch and bound
// with convex QP relaxations (energy E4, transitions, orientation constraints (4), the
// separators of stage 5). Every node is one interior-point solve; the search is depth first
// (nearest integer first, the variable closest to an integer, cones before iso-values before
// translations) with bound pruning, so the first dive is a greedy rounding that keeps every
// triangle valid, and later nodes improve it until the gap, node or time limit.
//
// A primal heuristic guarantees an incumbent: the problem scaled by s (the domain s times
// larger in grid units, i.e. s^2 times more quads) is rounded and re-solved, for
// s = 1, 2, 4, ... until the rounded map is valid, then once at s / sqrt 2. For s large enough
// rounding moves each integer by at most 1/2 while every triangle is s times larger, so this
// terminates. The result is never an invalid map: it is the best incumbent found, with its gap to
// the bound.
#pragma once
#include <atomic>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "miqp/grid_problem.h"
#include "miqp/relaxation.h"

namespace rmiq::miqp {

struct MiqpOptions {
  GridProblemOptions problem;
  double timeLimit = 30;        // seconds for the search after the first incumbent at scale 1
  Index nodeLimit = 1000;       // QP relaxations solved by the search at the requested size
  Index scaledNodeLimit = 100;  // ... and at each larger scale of the primal heuristic
  // Stop once this many relaxations since the last better incumbent found none (the gap is
  // still reported): the depth-first search rarely improves late (botijo edge-rel 0.05: its
  // one incumbent after 1 s, then 1000 nodes and 15 s without a better one). Measured with
  // 200 -> 50 on 24 runs of 11 meshes: the same map in 22 (fandisk edge-rel 0.1: E4 15.69 ->
  // 16.66; 3holes 0.2: 69 quads at scale 1 instead of 94 at 1.41), botijo 0.2 6.0 -> 4.8 s,
  // fertility 0.2 4.4 -> 2.1 s.
  Index stallNodes = 50;
  // ... and, while no incumbent exists at a scale, after this many relaxations or this
  // fraction of timeLimit, whichever comes first: the ladder's next scale (rounding valid in a
  // few solves) is cheaper than a long search for a first one (botijo edge-rel 0.1: 860 nodes,
  // 10 s at scale 1 without any, then valid at 2 and 1.41), but a cheap search does find one
  // late (hand_lowres 0.025: after about 150 nodes, 0.3 s; 1736 quads at scale 1.41 with a
  // cap of 50 nodes, 889 at scale 1 without).
  Index firstIncumbentNodes = 200;
  double firstIncumbentTimeFraction = 0.1;
  // The rounding heuristic's fallbacks (several relaxations each) stop at half a search's
  // time budget, but not before this many relaxations of the rounding (and at most timeLimit
  // after the root): the ladder's larger scales have a budget of about one relaxation.
  int roundingMinRelaxations = 64;
  // Relaxations start from the closest solved one of the search (miqp/warm_starts.h) while
  // the reduced problem has at most this many unknowns; 0: every one is solved cold.
  Index maxWarmStartUnknowns = 600;
  double relativeGap = 0.02;  // stop when (incumbent - bound) / incumbent is below this
  double batchFraction =
      0.25;  // dive: round this fraction of the open variables of a class together
  double batchMaxDistance = 0.3;  // ... those at most this far from an integer
  int maxScaleDoublings = 10;
  // A valid incumbent whose parametric area (its number of quads) exceeds this many times
  // the area the scale asks for (s^2 x the area of M_-) is poor: the rounding kept every
  // triangle valid by stretching the map (bunny edge-rel 0.1: 4257 quads for about 93 asked,
  // E4 6550 for a bound of 61). The ladder then climbs on, at most `poorIncumbentSteps`
  // doublings, until a result is not poor, and keeps the one of the least area.
  double poorAreaRatio = 4;
  int poorIncumbentSteps = 3;
  // The heuristic stops (no valid map, stats.scaleLimitReached) before a scale above this
  // (absolute, as problem.scale); the remesher's run with sharp features uses it.
  double maxScale = std::numeric_limits<double>::infinity();
  double maxQuads = 3e6;  // the heuristic stops (no valid map) before a scale needing more quads //
                          // primal heuristic: s = 2^k, k <= this
  // Run the ladder's scales 2 and 1.41 on a second thread while scale 1 searches (taken only
  // when scale 1 has no valid map or a poor one), for M_- up to this many vertices. The result
  // is the sequential ladder's wherever the searches end on node counts (the usual case on
  // such small problems; byte-identical on 36 sweep runs); a search that stops on its time
  // limit depends on the machine's speed either way, and slightly more with a second thread.
  bool parallelLadder = true;
  Index parallelLadderMaxVertices = 1000;
  // Other separators for a scale of the ladder (optional; nothing: none). The rows given are
  // those of the scale the ladder starts at: they keep apart every pair close on that grid,
  // also on a finer one where most of them are not, and can leave no valid rounding at any
  // scale (face edge-rel 0.2: 253 rows, valid at scale 8, 1127 quads; with the 146 rows of
  // scale 2's own relaxation valid there, 148 quads). They also keep the cones from meeting
  // where the finer grid's own rows do not (botijo 0.05: valid at 1.41 with them, not
  // without). So a scale whose search finds no valid map with them, or a poor one (see
  // poorAreaRatio), is rounded again with these (after a poor map also searched), and the valid
  // map of less area is kept.
  // Called on the thread that called solveIntegerGridMap.
  std::function<std::optional<std::vector<solver::LinearRow>>(double scale)> separatorsAt;
  std::function<void(const std::string&)>
      log;  // optional: one line per event of the search (rmiq -v)
  bool search =
      true;  // false: primal heuristic only (QuadCover-like rounding, kept valid by scaling)
  // Optional: once set (by another thread), the search stops as soon as it can and its result
  // is not to be used (valid or not). A search ahead of need is dropped so (remesh/).
  const std::atomic<bool>* cancel = nullptr;
  solver::QpOptions qp = [] {
    solver::QpOptions o;
    o.tolerance = 1e-9;
    return o;
  }();
};

struct MiqpStats {
  Index nodes = 0, infeasibleNodes = 0, prunedNodes = 0, incumbents = 0;
  Index integerVariables = 0, orientationRows = 0, separatorRows = 0;
  double rootBound = 0;  // E4 of the relaxation at scale 1
  double firstIncumbentSeconds = -1, seconds = 0;
  int scaleSteps = 0;           // 2^(k/2) is the scale of the result (1 = the requested size)
  int ownSeparatorRetries = 0;  // scales rounded or searched again with their own separators
  // Relaxations solved from kept states (MiqpOptions::warmStarts), and of those the ones that
  // started from a state with rows (not from the unconstrained minimizer).
  Index warmStartRelaxations = 0, warmStarted = 0;
  bool ownSeparators = false;      // the result is such a scale's map (MiqpOptions::separatorsAt)
  std::string stop = "none";       // optimal | gap | node_limit | time_limit | stall | heuristic
  bool scaleLimitReached = false;  // no valid map below MiqpOptions::maxScale
};

struct IntegerGridMap {
  GridProblem problem;  // at the scale of the result
  solver::Vector x;
  std::vector<Vec2> cornerUV;  // per corner of M_-, integer-grid map (consistent charts)
  double objective = 0;        // E4 of the result (in its scale)
  double bound = 0;    // lower bound on E4 at that scale (root relaxation or best open node)
  double gap = 0;      // (objective - bound) / objective
  bool valid = false;  // all integers integral and no flipped or degenerate triangle (exact)
  MiqpStats stats;
  std::string message;
};

// `separators`: extra inequalities (stage 5) in the variables of buildGridProblem(minus, ...),
// which do not depend on the scale.
IntegerGridMap solveIntegerGridMap(const decimate::DecimatedMap& minus,
                                   const std::vector<solver::LinearRow>& separators,
                                   const MiqpOptions& options = {});

}  // namespace rmiq::miqp
