// SPDX-License-Identifier: MIT
// Stage 1b: the smoothest 4-RoSy cross field, one cross per face.
//
// Method (Knoeppel, Crane, Pinkall, Schroeder 2013, "Globally optimal direction fields",
// Sec. 4-6): a cross of angle theta_f in the face frame (field/field_geometry.h) is
// represented by the complex number z_f = e^{4 i theta_f}, which is the same for all four
// directions of the cross. Smoothness is the quadratic Dirichlet energy
//     E(z) = sum over interior edges ij of w_ij |z_j - e^{4 i rho_ij} z_i|^2,
// rho_ij the Levi-Civita transport angle across the edge, w_ij = 3 |e|^2 / (A_i + A_j)
// (primal over dual edge length). Faces at a feature or boundary edge are hard-constrained
// to the edge direction (z fixed), the rest solves the SPD system A_FF z_F = -A_FC z_C once.
// A connected component without any constraint takes the smoothest field, the eigenvector of
// the smallest eigenvalue of A z = lambda M z (M = face areas), with solves by the same
// factorization: LOBPCG when no face of the mesh is constrained (a closed surface without
// features, CrossFieldOptions::lobpcg), else inverse iteration.
// Optionally a soft term  s * sum_f (A_f / mean A) |z_f - q_f|^2  pulls the field towards
// principal curvature directions (q_f = e^{4 i psi_f} times a confidence
// min(1, |k1-k2| / rms|k1-k2|) from a once-smoothed per-face shape operator; Knoeppel Sec. 6
// "alignment"). No integer rounding is involved, and the result is deterministic.
#pragma once
#include <string>
#include <vector>

#include "field/features.h"
#include "mesh/connectivity.h"
#include "mesh/meshes.h"
#include "solver/split_cholesky.h"

namespace rmiq::field {

struct CrossFieldOptions {
  bool alignToFeatures = true;  // hard constraints on faces at feature (incl. boundary) edges
  double curvatureWeight =
      0.0;  // soft alignment to principal curvature directions; 0 = off, ~0.1 moderate
  int maxInverseIterations = 30;  // unconstrained components (inverse iteration)
  // Stop when the Rayleigh quotient (the energy) changes by less (relative). Not looser: at
  // 1e-3 botijo stopped after 10 iterations instead of 30 (energy 0.7% higher, the same 68
  // cones), but rolling_stage's field (19 iterations, 48 cones instead of 50) folded on the
  // surface at edge-rel 0.01 until a 2x finer grid (42534 quads instead of 10172).
  double inverseIterationTol = 1e-5;
  // A closed surface without constraints: LOBPCG (field/smallest_eigenvector.h) instead of
  // inverse iteration, with the same limit and stopping rule (solves with A). It converges in
  // far fewer solves (botijo 11 instead of the limit of 30: field 1.03-1.30 -> 0.76-0.88 s;
  // igea 14 -> 8) to the actual smoothest field (botijo: energy 0.44% lower). Sweep of the 13
  // shared meshes x 6 sizes against inverse iteration: 78 of 78 valid either way; 6% fewer
  // quads (geometric mean over the 72 runs outside Input_wheel, 10% at edge-rel 0.1, 0.2 and
  // --layout: closer to the requested size), moving both ways (deckel 0.1 2996 -> 805,
  // fertility 0.05 1386 -> 411; botijo 0.2 234 -> 444, rolling_stage --layout 358 -> 1357);
  // irregular vertices rocker-arm 30 -> 24, botijo 68 -> 72. (With an earlier pipeline
  // Input_wheel failed at three sizes with this field; now it verifies at all six.)
  bool lobpcg = true;
  bool useCholmod = true;                 // CHOLMOD supernodal factorization when built with it
  solver::SplitCholeskyOptions cholesky;  // its two-way split on two threads for large meshes
};

struct CrossField {
  std::vector<double> angle;      // per face: one direction of the cross, in the face frame
  std::vector<char> constrained;  // per face: 1 if hard-constrained to a feature edge
  int inverseIterations = 0;      // solves for unconstrained components (0 if none)
  std::string eigenMethod;        // of those: "lobpcg" or "inverse-iteration" (empty if none)
  std::string solver;             // "cholmod-supernodal", "simplicial-ldlt", "user", ...
};

CrossField computeCrossField(const TriMesh& mesh, const Connectivity& conn,
                             const FeatureGraph& features, const CrossFieldOptions& options = {});
CrossField computeCrossField(const TriMesh& mesh, const Connectivity& conn,
                             const FieldGeometry& geo, const FeatureGraph& features,
                             const CrossFieldOptions& options = {});

// A user-supplied field (the paper's method takes the field as input): one 3D direction per
// face, projected into the face plane. Throws Error(Mismatch) if the count differs from the
// number of faces or a direction is (nearly) normal to its face.
CrossField crossFieldFromDirections(const TriMesh& mesh, const std::vector<Vec3>& directions);

// One unit 3D direction per face (the representative of angle[f]).
std::vector<Vec3> fieldDirections(const TriMesh& mesh, const CrossField& field);

// Largest deviation (radians, modulo quarter turns) between the cross of a face and its
// feature edges, over all faces that touch one. Default: the residual of the hard constraint,
// i.e. per face the best aligned of its feature edges (two feature edges of one triangle
// need not be orthogonal); with allEdges, every feature edge of every face counts.
double maxFeatureMisalignment(const TriMesh& mesh, const Connectivity& conn,
                              const FeatureGraph& features, const CrossField& field,
                              bool allEdges = false);

}  // namespace rmiq::field
