// SPDX-License-Identifier: MIT
// Stage 3: the relaxed parametrization M_relaxed (paper Sec. 3, 3.1, 3.4): minimize E2 over
// the chart layout subject to the transitions (translations relaxed), features and boundaries
// on iso-lines, one anchor per component, and, lazily, the orientation constraints (4):
// solve without them, add every constraint with value < 0.5 of each triangle that flipped
// (exact test), re-solve, until no triangle flips.
#pragma once
#include <string>
#include <vector>

#include "param/energy.h"
#include "param/orientation.h"

namespace rmiq::param {

struct SizingOptions {
  double edgeLength = 0;             // absolute target quad edge length; 0 = use edgeRel
  double edgeRel = 0.025;            // fraction of the bounding-box diagonal
  std::vector<double> vertexSizing;  // optional: per-vertex target edge length (overrides both)
};

struct RelaxedOptions {
  SizingOptions sizing;
  EnergyOptions energy;
  VariableOptions variables;
  bool orientationConstraints = true;  // false: the plain seamless map (flips possible)
  bool lazy = true;                    // false: all constraints on every triangle from the start
  int maxLazyRounds = 40;              // then every triangle gets its constraints
  // Once the rows exceed the interior point's low-rank limit (QpOptions::maxLowRankRows), every
  // round solves a sparse system whose cost hardly depends on their number: the faces around the
  // flipped ones (sharing a vertex) get their violated rows too, the flips they would show in the
  // next round. Input_wheel --layout: 7 rounds (3968 -> 5713 rows) in 28 s -> 4 rounds in 19 s.
  bool lazyRingAboveLowRank = true;
  // When more than this fraction of the sharp-feature lines make triangles impossible to orient
  // (dropped before the solve), the detected sharp edges are taken for noise: their lines are
  // all released and they only guide the field (measured at edge-rel 0.025: fandisk 1%, deckel
  // 0%, Input_wheel 12% of all lines; scans and noisy models 27-50%). Boundaries stay.
  double maxSharpConflictFraction = 0.2;
  // Return right after that release, without solving (RelaxedMap::solved false): a caller that then
  // runs without sharp edges anyway skips a whole relaxed solve (botijo 0.05: 4.1 s).
  bool stopWhenSharpLinesReleased = false;
  OrientationOptions orientation;
  solver::QpOptions qp;
};

// The convex problem of the stage without orientation constraints: energy + equalities.
struct ParamProblem {
  ParamVariables vars;
  Energy energy;
  EnergyOptions energyOptions;
  solver::QuadraticProblem qp;         // equalities: transitions, feature lines, anchors
  bool sharpLinesReleased = false;     // by maxSharpConflictFraction
  std::vector<double> faceEdgeLength;  // h_t per face, world units
};

ParamProblem buildParamProblem(const TriMesh& mesh, const Connectivity& conn,
                               const field::FeatureGraph& features, const field::CrossField& field,
                               const field::Singularities& singularities,
                               const field::ChartLayout& layout, const RelaxedOptions& options);

struct FlipCount {
  Index flipped = 0, degenerate = 0;  // exact signs of the corner-UV triangles
  std::vector<Index> faces;           // flipped or degenerate faces
};
FlipCount countFlips(const std::vector<Vec2>& cornerUV);

// Per vertex: the angle sum of the corner UVs around it, rounded to quarter turns (4 at a regular
// interior vertex of a map without flips); corner c = 3f+i belongs to vertex cornerVertex[c].
std::vector<int> vertexQuarterTurns(const std::vector<Vec2>& cornerUV,
                                    const std::vector<Index>& cornerVertex, Index numVertices);

// The faces around interior vertices whose angle sum in the map (corner UVs) is not the one of
// the field's index (4 - quarters quarter turns); `vertices` counts those vertices. A map
// without flipped triangles can still wind twice around a vertex (angle sum 4 pi: a branch
// point, an extra cone of index -1 balanced by another cone's changed winding), which the
// lazy loop, looking at flips only, would not see; such a map has no valid integer rounding.
std::vector<Index> wrongWindingFaces(const TriMesh& mesh, const Connectivity& conn,
                                     const field::Singularities& singularities,
                                     const std::vector<Vec2>& cornerUV, Index& vertices);

struct RelaxedMap {
  ParamProblem problem;
  solver::Vector x;
  ParamMesh map;                                   // mesh + corner UVs
  std::vector<solver::LinearRow> orientationRows;  // the active orientation constraints
  std::vector<Index> orientationRowFace;           // the triangle of each of them
  solver::Vector orientationDuals;                 // their multipliers in the last solve
  Index constrainedFaces = 0, virtualSplits = 0;
  int lazyRounds = 0;
  int interiorPointIterations = 0;  // summed over the lazy rounds
  Index flippedUnconstrained = -1;  // flipped + degenerate before any constraint
  Index releasedFaces = 0;          // triangles whose feature lines were released
  std::string featuresReleased =
      "none";       // "sharp" / "all": feature lines given up to stay feasible
  FlipCount flips;  // of the result
  Index wrongWindingVertices =
      0;              // of the result: interior vertices whose angle sum is not the field's
  double energy = 0;  // E2 of the result
  solver::QpStatus status = solver::QpStatus::Optimal;
  bool solved = true;  // false: stopped before solving (RelaxedOptions::stopWhenSharpLinesReleased)
  std::string message;
};

RelaxedMap computeRelaxedMap(const TriMesh& mesh, const Connectivity& conn,
                             const field::FeatureGraph& features, const field::CrossField& field,
                             const field::Singularities& singularities,
                             const field::ChartLayout& layout, const RelaxedOptions& options = {});

}  // namespace rmiq::param
