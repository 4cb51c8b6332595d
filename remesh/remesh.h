// SPDX-License-Identifier: MIT
// The whole pipeline as one call (paper Fig. 2; DESIGN.md stages 1-9): a triangle mesh in,
// a verified quad mesh out.
//   1 features  2 cross field, cones, cut graph  3 relaxed map with orientation constraints
//   4 decimation M_-  5 singularity separators  6 branch and bound on (P2)
//   7 the integer-grid map M_int  8 extraction, quad vertices placed on the input surface
//   through the decimation maps  9 verification of the map and of the quad mesh.
// The result is never invalid silently: `valid` is the verdict of stage 9, and `message`
// says what failed when it is false.
#pragma once
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "decimate/decimate.h"
#include "extract/extract.h"
#include "field/cross_field.h"
#include "field/cut_graph.h"
#include "field/features.h"
#include "field/singularities.h"
#include "miqp/branch_and_bound.h"
#include "param/local_sizing.h"
#include "param/relaxed.h"
#include "refine/refine.h"
#include "separate/separators.h"
#include "verify/map_check.h"
#include "verify/quad_check.h"

namespace rmiq::remesh {

// The coarse quad layout preset (`rmiq remesh --layout`, Python `layout=True`): this edge-rel,
// and this alpha unless the caller asks for another.
inline constexpr double kLayoutEdgeRel = 0.2;
inline constexpr double kLayoutAlpha = 0.1;

struct RemeshOptions {
  // Size: quad edge length `sizing.edgeLength` (absolute) or `sizing.edgeRel` x the bounding-box
  // diagonal (default 0.025), or per-vertex `sizing.vertexSizing`; `targetQuads` > 0 overrides
  // them with sqrt(area / targetQuads).
  param::SizingOptions sizing;
  double targetQuads = 0;
  // Without a per-vertex sizing, the target is refined around boundary loops (holes) too
  // small or too close together for the requested size (param/local_sizing.h; stage 6 then
  // minimizes E3). If that run gives no valid result, the uniform size follows.
  param::LocalSizingOptions localSizing;
  // ... and when that result needs a grid more than this many times finer than its target,
  // once more with the target's uniform part that much finer (the holes' part as it was); the
  // result with fewer quads is returned.
  double localSizingRetryAboveScale = 2.0;
  // A valid result whose first attempt failed only by a few folded or flipped quads (at most
  // foldRefinementMaxQuads) and that took a grid at least twice as fine as that attempt's is
  // tried once more with the target refined around those quads only: there it is half the
  // failed attempt's grid, growing by foldRefinementGrowth per unit of distance; the result with
  // fewer quads is returned (deckel edge-rel 0.1: one quad flipped over a thin rim at scale 2,
  // then 2939 quads at scale 4 -> ...).
  bool refineAroundFolds = true;
  Index foldRefinementMaxQuads = 16;
  double foldRefinementMinClimb = 2.0;  // "at least twice as fine"
  double foldRefinementGrowth = 0.5;
  // A result of the uniform target valid only on a grid s >= this many times finer is tried
  // once more with the target sqrt(s) times finer, whose own search starts from its own
  // relaxed map and separators, with the result's choice about the detected sharp edges (one
  // run, not both: Input_wheel's relaxed stage takes 10 s); replacementQuadBudget applies. A
  // coarse target's ladder scales the whole grid of a map made for that target, so a coarser
  // request could give more quads than a finer one (Input_wheel edge-rel 0.05 at scale 16:
  // 114367 quads, 0.025: 30953). 0: never.
  double finerTargetAboveScale = 4.0;
  // ... and its result returned only with fewer than this fraction of the quads: a run that
  // costs as much again must give clearly fewer (deckel --layout: 1558 -> 1393 quads, scaled
  // Jacobian min 0.24 -> 0.02, is not taken; fertility 0.2 368 -> 235 and Input_wheel 0.05
  // 114367 -> 15772 are).
  double finerTargetMaxQuadRatio = 0.75;
  double alpha = 0.5;                                  // anisotropy of E2 and E4
  field::FeatureOptions features;                      // sharp-edge detection (angle, noise filter)
  std::vector<std::array<Index, 2>> userFeatureEdges;  // extra feature edges (vertex pairs)
  std::vector<Vec3> userField;  // optional: one direction per face replaces the smooth cross field
  field::CrossFieldOptions field;
  // Cones of valence <= 0, and here also of valence 1 and 2, are split into cones of valence
  // >= 3 (field/singularities.h). A valence-1 vertex is the corner of one quad whose two edges
  // there coincide (a repeated corner: extraction cannot close it). A valence-2 vertex is the
  // corner of two quads sharing both its edges, so one of the two corners is at least 180
  // degrees wherever the surface is flat at the scale of the quads: folded (scaled Jacobian
  // <= 0) for the quad check. Measured on randomSphere(1..3) at edge-rel 0.05 on the sphere
  // (minValence 2, no smoothing): 3-4 quads per seed stayed folded after untangling, 7 of the
  // 10 at a valence-2 vertex.
  // Opposite cones at most 2 edges apart cancel (dipoleEdges; not for a user field, whose
  // cones are the input): on the corpus 20-50% of the cones of the smoothest field are such
  // pairs at needle or noisy triangles (Input_wheel without sharp edges 693 -> 361 cones, igea
  // 38 -> 20, rocker-arm 40 -> 30, bunny 44 -> 34, botijo 74 -> 68).
  field::SingularityOptions singularities = [] {
    field::SingularityOptions s;
    s.minValence = 3;
    s.dipoleEdges = 2;
    return s;
  }();
  // Opposite cones closer than this fraction of the target edge length cancel too: the path
  // limit becomes max(dipoleEdges, round(fraction x target / mean input edge length)) edges
  // (the target: the uniform size, or the smallest of a per-vertex sizing). Cones closer than
  // half a quad need separators and distort a coarse map; the smoothest field has the same
  // cones at every size. Measured over 11 meshes at edge-rel 0.05, 0.1, 0.2 and `--layout`
  // (44 runs, all valid): 0.714x the irregular vertices, 0.784x the quads, 1.10x the Hausdorff
  // distance (face 0.2: 32 -> 6 cones, 148 -> 19 quads; igea 0.1: 20 -> 10, 192 -> 91); with
  // 1: 0.565x, 0.763x, 1.25x. 0: only dipoleEdges.
  double dipoleTargetFraction = 0.5;
  field::CutGraphOptions cut;
  param::RelaxedOptions relaxed;       // sizing and alpha are taken from above
  decimate::DecimateOptions decimate;  // ablations: collapses = false, splitIntegerCritical = false
  bool separators = true;              // stage 5 (ablation: false)
  // Energy of stage 6: E3 (overlay of M_- and the input, against each triangle's own target
  // size, paper Sec. 3.2) or E4 (against the relaxed map, exact for uniform sizing).
  // Auto: E3 when per-vertex sizing is given.
  enum class Energy { Auto, E3, E4 } energy = Energy::Auto;
  separate::SeparatorOptions separatorSearch;
  int maxSeparatorRounds = 8;  // re-solve and search again while new close pairs appear
  // More close pairs than this per singular vertex: the search starts at a larger scale
  // (miqp::SeparatorStageOptions::maxPairsPerSingular)
  double maxSeparatorPairsPerSingular = 8.0;
  Index maxSeparatorPairs = 3000;  // ... and in all (SeparatorStageOptions::maxPairs)
  // Separators on both axes for pairs whose smaller component is at least this (grid units;
  // miqp::SeparatorStageOptions::diagonalThreshold, off by default)
  double diagonalSeparators = std::numeric_limits<double>::infinity();
  // A larger scale of the first attempt's ladder (not of the attempts after folds) that has no
  // valid map with the starting scale's separators, or a stretched one, is rounded again with
  // those of its own relaxation (miqp::MiqpOptions::separatorsAt), for M_- up to this many
  // vertices (each costs a separator stage: Input_wheel's, 1070 vertices, take 1-40 s).
  bool separatorsPerScale = true;
  Index maxSeparatorsPerScaleVertices = 1000;
  miqp::MiqpOptions miqp;
  // Stage 7 (opt-in): measured, it does not remove the few folded quads seen on rocker-arm and
  // face and makes the disk need a finer grid, so it is off by default.
  bool refine = false;
  refine::RefineOptions refineOptions;
  bool untangle = true;  // move the vertices around quads folded on the surface (remesh/untangle.h)
  // A valid attempt with quads below the untangling's target quality (scaled Jacobian 0.05, none
  // folded): the same moves raise them (UntangleOptions::alsoWithoutFolds); kept only if the
  // quads still verify and their worst is better.
  bool improvePoorQuads = true;
  // Re-solve at sqrt 2 x the density while the quads fold on the surface.
  int maxRefinementAttempts = 6;
  // The next attempt's search starts on the second thread while this attempt's quads are
  // untangled and checked (on one core), for the scale and rows that attempt would ask for if
  // this one fails; it is taken when they are the ones asked for, else cancelled. The same
  // result, sooner (botijo edge-rel 0.2: 4 attempts).
  bool searchAhead = true;
  // ... after a search that took at most this long: a cancelled search stops at its next node
  // or rounding step, not inside a relaxation (Input_wheel: roots of 7-15 s), so an attempt
  // that verifies does not wait long for the one it no longer needs.
  double searchAheadMaxSeconds = 1;
  // It starts before the untangling when the attempt found grid loops to lengthen (the next
  // attempt follows whatever this one gives), else once the untangling has made this many
  // sweeps with quads still folded (0: before it too). Attempts that verify are untangled in
  // 1-2 sweeps on botijo, failing ones keep folds for 20-30; a search cancelled in its set-up
  // still costs 10-40 ms of waiting there.
  int searchAheadAfterSweeps = 2;
  // Where extraction finds a grid line that closes after 2 units around a handle (two edges
  // between the same two grid points), the same scale is solved again with that loop at least
  // minGridLoopUnits long (miqp::gridLoopRow), up to this many times per run, before the grid is
  // made finer. 0: only finer grids (and extraction's sheets, ExtractOptions::splitDoubleEdges).
  int maxGridLoopRounds = 3;
  double minGridLoopUnits = 3;
  // A result valid through extraction's sheets (no loop row left to add) is returned when the
  // sheets added at most this fraction of quads; otherwise finer grids are tried too and the
  // valid result with fewer quads is returned (fertility edge-rel 0.2: one sheet of 430 quads
  // at scale 2 against 233 quads at scale 2.83 without sheets).
  double maxSheetQuadFraction = 0.25;
  // When the result does not verify with detected sharp edges, run once more without them
  // (stats.sharpFeaturesDropped tells).
  bool dropFeaturesOnFailure = true;
  // ... and also when the result with them would need a grid more than this many times
  // finer than requested, or has more than its square times the requested quads (then the
  // coarser valid result of the two runs is returned); the run with them stops at that scale
  // (miqp.maxScale), the run without them follows, and only if that fails too the run with them
  // continues past it (Input_wheel: 1170 feature vertices, no valid rounding with them up to scale
  // 11 after 120 s).
  double maxScaleWithFeatures = 4.0;
  // A run that can only replace a valid result of Q quads (the run without sharp edges after a
  // valid one with them, the retries with the target refined around folds or holes) is kept
  // only with fewer quads: its search stops at a scale needing more than this x Q quads
  // (miqp.maxQuads), and its attempts where the next one would. A crumpled sphere at edge-rel
  // 0.45, valid with 658 quads: without the budget the run without sharp edges climbed to
  // 30186 quads and the fold retry to 2M, 8 min of untangling for the same result.
  double replacementQuadBudget = 2;
  // When the relaxed stage released the sharp lines as noise, go straight to the run without
  // sharp edges (their vertices would only be extra integer points); if that run fails, the
  // run with them follows after all.
  bool skipNoisySharpEdges = true;
  // ... and before any field, when the detected sharp edges are this broken
  // (field::sharpFragmentation: chain ends per sharp edge; CAD meshes 0-0.13, scans 0.45-1.3):
  // then the run with them is not started at all (igea edge-rel 0.05: its field and relaxed
  // stage, 3.1 of 12.3 s). Infinity: only the relaxed stage's test.
  double noisySharpFragmentation = 0.3;
  // Inspection surface (paper Fig. 7: "the quad mesh is mapped back onto the sphere to better
  // inspect the result"): a mesh with the SAME faces (vertex indices) as the input but other
  // vertex positions. When given, stages 1-7 still run on the input, and stages 8-9 use it:
  // each quad vertex keeps its input triangle and barycentric coordinates, evaluated on these
  // positions; untangling and the quad check (folds, orientation, distances, topology) take it
  // as the surface. For inputs whose own geometry makes 3D quad checks meaningless (the
  // self-intersecting random sphere). Not owned; must outlive the call. Error(Mismatch) if the
  // faces differ.
  const TriMesh* inspectionSurface = nullptr;
  // Laplacian passes on the inspection surface before untangling (remesh/untangle.h
  // smoothOnSurface; the paper smooths its Fig. 7 too). The placement through a map made for
  // another geometry squeezes the quads wherever the two surfaces differ most; a few passes
  // even that out. 0: the quads stay at the images of their grid points until untangling.
  int inspectionSmoothing = 3;
  extract::ExtractOptions extract;
  verify::QuadCheckOptions check;  // stage 9 (distances sampled with check.samples)
  std::uint64_t seed = 1;          // only where randomness enters (sampling in the check)
  // Called after every stage with its name and seconds (progress lines of the command line).
  std::function<void(const std::string& stage, double seconds)> onStage;
};

struct RemeshStats {
  Index inputVertices = 0, inputFaces = 0;
  Index cones = 0, featureVertices = 0, featureEdges = 0;
  Index sharpEdges = 0;  // of featureEdges, those detected by the dihedral angle
  Index splitCones = 0, coneQuarterMoves = 0;  // field::Singularities::splitCones / quarterMoves
  Index cancelledDipoles = 0;                  // field::Singularities::cancelledDipoles
  Index relaxedFlipsUnconstrained = 0, relaxedOrientationRows = 0;
  Index decimatedVertices = 0, decimatedFaces = 0, integerCriticalSplits = 0;
  Index separators = 0;  // separator inequalities added
  int separatorRounds = 0;
  // scale at which stages 5-6 started (> 1: the singular vertices were too dense for the
  // requested size, SeparatorStageOptions::maxPairsPerSingular)
  double separatorStartScale = 1;
  double requestedEdgeLength = 0;  // world units: the mean target of the faces
  double achievedEdgeLength = 0;   // mean quad edge length
  double requestedQuads = 0;       // area / h^2 (h: requestedEdgeLength)
  // The edge length asked for (edge, edge-rel or quads; 0 with a per-vertex sizing), and, if
  // the result is the run with options.localSizing, the vertices whose target it refined below
  // that, down to this length (0: the result has the uniform target).
  double uniformEdgeLength = 0;
  bool localSizingTried = false;  // a run with the refined target was made (its result or not)
  Index localSizingVertices = 0;
  double localSizingMinEdgeLength = 0;
  // ... and its target away from the loops: uniformEdgeLength, or that / scale after the retry
  // of RemeshOptions::localSizingRetryAboveScale.
  double localSizingBaseEdgeLength = 0;
  Index placementWalkFailures = 0;  // quad vertices whose walk to the input surface ended early
  Index foldedBeforeUntangling =
      0;                      // folded quads of the last attempt before untangle.h moved them
  int refineLevels = 0;       // 1:4 subdivisions of M_int by stage 7 (0: not refined)
  std::string energy = "E4";  // of stage 6
  bool sharpFeaturesDropped = false;  // the result is from the run without detected sharp edges
  // The run stopped at options.miqp.maxScale without a valid result (the run with detected
  // sharp edges is limited to maxScaleWithFeatures before the run without them).
  bool scaleLimitReached = false;
  bool onInspectionSurface = false;  // quads placed and checked on options.inspectionSurface
  Index gridLoopRows = 0;  // rows making handle loops at least RemeshOptions::minGridLoopUnits long
  int attempts = 0;        // stage 6-9 runs (more than 1: the quads folded on the surface)
  // Searches started ahead of their attempt (RemeshOptions::searchAhead), and of those the ones
  // an attempt took; the others were cancelled.
  int searchesAhead = 0, searchesAheadTaken = 0;
  // The centroids of the folded or flipped quads of the first attempt that failed only by
  // them, and its scale (empty, 0: none did); with foldRefined, those of the run it replaced.
  std::vector<Vec3> foldedAt;
  double foldedAtScale = 0;
  bool foldRefined = false;  // the result is the run with the target refined around foldedAt
  // The retry of RemeshOptions::finerTargetAboveScale: its target's factor (0: not tried), and
  // whether the result is that run (then `scale` is its grid relative to the requested target).
  double finerTargetFactor = 0;
  bool finerTargetTaken = false;
  Index finerTargetQuads = 0;  // that run's quads (0: no valid result)
  double scale = 1;            // 2^k of the primal heuristic (1 = the requested size)
  std::vector<std::pair<std::string, double>> stageSeconds;
};

struct RemeshResult {
  PolyMesh quads;        // vertices on the input surface (on the inspection surface if given)
  ParamMesh integerMap;  // M_int: M_- with its integer-grid map (corner uv)
  verify::QuadCheckReport quadCheck;
  verify::MapCheckReport mapCheck;
  extract::ExtractStats extractStats;
  miqp::IntegerGridMap integer;  // objective, bound, gap, search statistics (problem cleared)
  RemeshStats stats;
  bool valid = false;   // quad mesh and map verified
  std::string message;  // why not, when !valid
};

// The defaults of the front ends (`rmiq remesh`, the Python module): the options above,
// except that connected sets of fewer than 8 sharp edges are dropped as scan noise (the
// library keeps every sharp edge for the built-in meshes of the tests).
RemeshOptions frontEndDefaults();

// `mesh` must be a valid manifold oriented triangle mesh (mesh/prepare.h).
RemeshResult remesh(const TriMesh& mesh, const RemeshOptions& options = {});

}  // namespace rmiq::remesh
