// SPDX-License-Identifier: MIT
// Stage 4: decimation in parameter space (paper Sec. 3.2 "Complexity Reduction", Sec. 3.4
// "Features and Boundaries", Sec. 4 "Importance of Decimation").
//
// Input: the relaxed map M_relaxed (input triangles, one uv per corner, seamless: across every
// edge the two charts differ by p -> R90^r p + t). The domain is flat except at the cones, so
// every regular vertex can be removed without changing the domain: M_- is a re-tessellation
// of the same flat domain with as few vertices as possible.
//  - Halfedge collapses a -> b, shortest first (one sorted pass after another), then Delaunay
//    edge flips, iterated until nothing changes. Cones and feature vertices never move; a vertex
//    on a feature curve (or the boundary) is only collapsed along its curve where the curve is
//    straight in the map, so curves stay on their iso-lines and collapses between different
//    feature lines cannot happen; every operation keeps all triangles positively oriented
//    (exact orient2d on the stored corner coordinates).
//  - Each triangle of M_- keeps its own chart (corner uv); per halfedge a transition to the
//    chart of the opposite triangle. An operation expresses its neighbourhood in one chart by
//    composing transitions (the paper's g), so it works across seams like anywhere else.
//  - The map back f_deci: M_- -> M_relaxed: per triangle i a chart map Psi_i = (t_j, psi_i),
//    psi_i rigid (R90^r p + t) from the chart of i to the chart of relaxed triangle t_j, with
//    the invariant psi_i(barycenter of i) in t_j. After an operation the barycenter moves along
//    a straight segment inside the operation's flat neighbourhood; it is followed by a straight
//    walk over M_relaxed, composing the transitions of the edges crossed (paper Sec. 3.2).
//  - Integer-critical edges: afterwards every edge of a triangle with three singular vertices
//    whose opposite angle exceeds criticalAngleDeg is split at its midpoint, longest first.
#pragma once
#include <array>
#include <vector>

#include "decimate/rigid.h"
#include "mesh/meshes.h"

namespace rmiq::param {
struct RelaxedMap;
struct Energy;
}  // namespace rmiq::param
namespace rmiq::field {
struct FeatureGraph;
struct Singularities;
}  // namespace rmiq::field
namespace rmiq {
class Connectivity;
}

namespace rmiq::decimate {

struct DecimateOptions {
  bool collapses = true;      // halfedge collapses (false: M_- = M_relaxed, maps are identities)
  bool delaunayFlips = true;  // intrinsic Delaunay flips between the collapse passes
  // Paper Sec. 3.4: feature vertices are fixed, collapses between different feature lines are
  // forbidden; a vertex inside a feature curve may be collapsed into its neighbour along the
  // curve. false: every vertex on a feature curve or the boundary is kept.
  bool collapseAlongFeatures = true;
  // A curve vertex is removed only where its two curve edges are straight in the map to this
  // angle (radians): the curve stays on its iso-line up to rounding.
  double straightCurveTolerance = 1e-7;
  // A vertex is removed only if the angle sum of its ring is 2 pi (pi per curve side) to this
  // tolerance: a regular vertex of the flat domain, not a branch point.
  double flatAngleTolerance = 1e-6;
  // A collapse or flip is refused if a triangle it makes is flatter than this (twice its area
  // over its longest edge squared), however exactly positive: collapses along a straight
  // boundary made a triangle of three boundary vertices on one iso-line (the disk at edge-rel
  // 0.1, height 4e-16 over length 1.85), whose barycenter then lay on the boundary and left the
  // relaxed domain by one ulp.
  double minTriangleFlatness = 1e-10;
  // Flip when the two opposite angles sum to more than pi + this (terminates on cocircular sets).
  double delaunayTolerance = 1e-10;
  int maxRounds = 200;               // collapse + flip rounds
  Index maxCollapses = -1;           // stop after this many collapses (-1: no limit; for tests)
  bool splitIntegerCritical = true;  // Sec. 3.2 "Splitting Integer-critical Edges"
  // The paper splits the edges opposite angles above 110 degrees. Any triangle with three
  // cones (off the feature curves) is fully determined once they are rounded, and many such
  // triangles make rounding infeasible for a depth-first search (botijo edge-rel 0.05: no valid map
  // at the requested size with 110, one within 1 s with 0). 0: one edge of every such triangle.
  double criticalAngleDeg = 0.0;
  double featureCriticalAngleDeg = 110.0;  // triangles with a feature vertex (the paper's)
  // Singular vertices for integer-critical triangles: cones, and (true) feature vertices too,
  // since both are snapped to integer points.
  bool featureVerticesSingular = true;
};

// The relaxed domain as decimation and location see it: the input triangles, their corner
// uv, and per halfedge (3f+i) the opposite halfedge and the transition chart(f) -> chart(opp).
struct RelaxedDomain {
  std::vector<Vec3> positions;
  std::vector<std::array<Index, 3>> faces;
  std::vector<Vec2> uv;         // per corner
  std::vector<Index> opposite;  // per halfedge, kInvalid on the boundary
  std::vector<Rigid> transition;
  Index numFaces() const { return static_cast<Index>(faces.size()); }
};
RelaxedDomain buildRelaxedDomain(const ParamMesh& relaxed);

// Psi_i = (t_j, psi_i): triangle of M_relaxed and the chart change into its chart.
struct ChartMap {
  Index relaxedFace = kInvalid;
  Rigid psi;
};

struct DecimateStats {
  Index relaxedVertices = 0, relaxedFaces = 0;
  Index cones = 0, featureVertices = 0, curveVertices = 0;  // fixed and curve vertices of the input
  Index collapses = 0, flips = 0, rounds = 0;
  Index rejectedOrientation = 0, rejectedLink = 0;  // collapse attempts refused
  Index integerCriticalSplits = 0;
  Index walkFailures = 0;  // barycenter walks that ended on the boundary or ran out of steps
  double relaxedArea = 0, decimatedArea = 0;  // total parametric (signed) area
  Index flippedOrDegenerate = 0;              // of M_- (exact), 0 by construction
  struct Seconds {
    double setup = 0;      // relaxed domain (connectivity, transitions), fixed vertices, curves
    double collapses = 0;  // the sorted collapse passes, Psi walks included
    double flips = 0;      // Delaunay flip passes
    double splits = 0;     // integer-critical splits
    double output = 0;     // compaction, split vertices located, exact orientation check
  } seconds;
};

struct DecimatedMap {
  ParamMesh mesh;  // M_-: vertex positions on the input surface, corner uv per face chart
  std::vector<Index> inputVertex;  // per M_- vertex: its input vertex, kInvalid for split vertices
  std::vector<Index> minusVertex;  // per input vertex: its M_- vertex or kInvalid (removed)
  std::vector<char> singular;      // per M_- vertex: cone or feature vertex
  std::vector<char> cone;          // per M_- vertex: cone
  std::vector<char> feature;       // per M_- vertex: feature vertex
  std::vector<Index> opposite;     // per halfedge of M_-
  std::vector<Rigid>
      transition;  // per halfedge: chart(face h) -> chart(face opp h); identity on the boundary
  std::vector<char> featureHalfedge;  // per halfedge: on a feature curve or the boundary
  std::vector<ChartMap> chart;        // Psi per face
  RelaxedDomain relaxed;              // what the chart maps point into
  DecimateStats stats;
  Index numVertices() const { return mesh.mesh.numVertices(); }
  Index numFaces() const { return mesh.mesh.numFaces(); }
};

// Generic entry: fixed = cones and feature vertices (input vertex ids), cones a subset of it
// (for the singular flags), featureEdges = vertex pairs on feature curves (boundary edges are
// always curves).
DecimatedMap decimate(const ParamMesh& relaxed, const std::vector<Index>& cones,
                      const std::vector<Index>& featureVertices,
                      const std::vector<std::array<Index, 2>>& featureEdges,
                      const DecimateOptions& options = {});

// From the front stages: cones and feature vertices of `singularities`, curves of `features`.
DecimatedMap decimate(const param::RelaxedMap& relaxed, const Connectivity& conn,
                      const field::FeatureGraph& features,
                      const field::Singularities& singularities,
                      const DecimateOptions& options = {});

// ---- the map back (locate.cpp) ----

struct RelaxedPoint {
  Index face = kInvalid;         // triangle of M_relaxed (= input triangle)
  Vec3 bary = Vec3::Zero();      // barycentric coordinates in it (clamped to the triangle)
  Vec2 uv = Vec2::Zero();        // the point in that triangle's chart
  Vec3 position = Vec3::Zero();  // on the input surface
  bool ok = false;               // false if the walk failed
};

// Straight walk on M_relaxed from `start` (inside face `face`, its chart) to `target` (same
// chart): the face containing target and the chart change into it. Returns false if the walk
// left the domain through the boundary or ran out of steps (the last face is returned then).
// The walk's decisions are exact; only where they lead out through a boundary edge is a target
// on that edge to 1e-12 of the coordinates taken as reached (round-off of a point computed in
// another chart), and a segment along the boundary past a vertex goes on through the face's
// other edge there.
bool walkRelaxed(const RelaxedDomain& domain, Index& face, Rigid& change, Vec2 start, Vec2 target);

// A point of M_- (face, barycentric coordinates) on the input surface.
RelaxedPoint locateOnInput(const DecimatedMap& map, Index face, const Vec3& bary);

// The inverse map M_relaxed -> M_- (paper Sec. 3.2): per relaxed triangle t a seed, one point
// of t with its exact counterpart in M_- and the chart change chart(t) -> chart(minusFace);
// a point of t is located by a straight walk over M_- from the seed (locate.cpp). And every
// input vertex located.
struct Overlay {
  struct Seed {
    Index minusFace = kInvalid;      // triangle of M_- containing the seed point
    Rigid toMinus;                   // chart of the relaxed triangle -> chart of minusFace
    Vec2 anchor = Vec2::Zero();      // the seed point in the relaxed triangle's chart
    Vec2 minusPoint = Vec2::Zero();  // the same point in the chart of minusFace
  };
  std::vector<Seed> seed;  // per relaxed triangle
  struct Location {
    Index face = kInvalid;  // triangle of M_-
    Vec3 bary = Vec3::Zero();
  };
  std::vector<Location> inputVertex;  // per input vertex
  Index unlocatedVertices = 0;
  Index seedFailures = 0;  // seed walks that ran out of steps (0 expected)
};
Overlay buildOverlay(const DecimatedMap& map);

struct MinusPoint {
  Index face = kInvalid;
  Vec3 bary = Vec3::Zero();
  Vec2 uv = Vec2::Zero();  // in the chart of `face`
  bool ok = false;
};
// A point of the input (relaxed triangle, barycentric coordinates) in M_-.
MinusPoint locateInMinus(const DecimatedMap& map, const Overlay& overlay, Index relaxedFace,
                         const Vec3& bary);

// ---- energies on M_- (energy.cpp) ----

// E4 (paper Sec. 3.2): sum_s A_s ||grad g_s - I||^2_alpha for a map g of M_- given by new
// corner positions `cornerUV` (c = 3f+i, each face in its chart), with
// ||M||^2_alpha = alpha (M00^2 + M11^2) + (1 - alpha)(M01^2 + M10^2) as in E2 (param/energy.h).
double energyE4(const DecimatedMap& map, const std::vector<Vec2>& cornerUV, double alpha = 0.5);

// The per-face gradient operator of E4: row 0/1 = d/du, d/dv of the corner values in the
// face's own chart (so that grad g_s = [G u; G v] for corner coordinates u, v).
Eigen::Matrix<double, 2, 3> faceGradient(const DecimatedMap& map, Index face);

// ---- the full overlay of both meshes (overlay.cpp) ----

// One piece s ∩ f(t) of the overlay (paper Sec. 3.2, Eq. (E3)): the part of M_- triangle s that
// relaxed triangle t covers, on one sheet. A triangle s contains no cone inside, so every piece
// is convex and has one chart change chart(s) -> chart(t); s meets t in two pieces only where
// s and t together wind around a cone (different sheets, different chart changes).
struct OverlayPiece {
  Index minusFace = kInvalid;    // s, triangle of M_-
  Index relaxedFace = kInvalid;  // t, triangle of M_relaxed (= input triangle)
  Rigid toRelaxed;               // chart(s) -> chart(t) on this piece
  double area = 0;               // parametric area (the same in both charts)
  Vec2 centroid = Vec2::Zero();  // in the chart of s
};

struct OverlayOptions {
  bool polygons = false;  // keep the piece polygons (chart of s, ccw); costs ~5 Vec2 per piece
  // Two visits of (s, t) are the same piece if their chart changes have the same rotation and
  // translations closer than this x (1 + |t|): they differ only by rounding along different
  // paths inside s; different sheets differ by a cone's holonomy.
  double sheetTolerance = 1e-8;
  // The fill crosses a relaxed edge only where the piece touches it along more than this x the
  // edge's length (overlay.cpp: shorter contacts are rounding slivers along edges of s).
  double minCrossing = 1e-7;
};

struct OverlayPieces {
  std::vector<OverlayPiece> pieces;   // grouped by M_- face
  std::vector<Index> faceStart;       // pieces of s: [faceStart[s], faceStart[s + 1])
  std::vector<Index> polygonStart;    // with options.polygons: vertices of piece k are
  std::vector<Vec2> polygonVertices;  //   [polygonStart[k], polygonStart[k + 1])
  // Piece edges on the relaxed boundary that are not edges of s: M_- boundary edges are straight
  // only to DecimateOptions::straightCurveTolerance, so s may stick out by a sliver (diagnostic).
  Index boundaryContacts = 0;
  Index startFailures = 0;  // faces whose Psi triangle gave an empty first piece (0 expected)
  Index extraSheets = 0;    // (s, t) met on more than one sheet
  // Worst relative difference between the pieces' total and the parametric area, over the M_-
  // triangles and over the relaxed triangles: a missed or false piece shows here.
  double minusAreaError = 0, relaxedAreaError = 0;
  Index numPieces() const { return static_cast<Index>(pieces.size()); }
};

// Every piece s ∩ f(t): per face s, a flood fill over M_relaxed that starts at Psi_s's
// triangle (it contains the image of s's barycenter) and crosses a relaxed edge wherever the
// current piece has an edge on it (longer than options.minCrossing), composing the transitions.
// Each piece is s clipped by the three edge lines of t brought into the chart of s; every
// inside/outside decision is an exact orient2d on those coordinates. Pieces of zero area are
// dropped. Checks (tests/decimate): the pieces of each relaxed triangle sum to its parametric area
// and the pieces of each M_- triangle to its area, to 1e-9 relative.
OverlayPieces buildOverlayPieces(const DecimatedMap& map, const OverlayOptions& options = {});

// ---- E3: the energy of a map of M_- through the overlay (energy_e3.cpp) ----

// What E3 needs per relaxed triangle t (paper Eq. (E2), (E3), k = 2): the relaxed map's
// Jacobian J_t = R_t^T grad f_t (rows u, v of t's chart, columns the cross-field frame R_t of
// the input triangle, as param::faceJacobian), the surface area A_t and the target edge length
// h_t (H_t = I / h_t; the per-triangle sizing).
struct E3Sizing {
  std::vector<Eigen::Matrix2d> jacobian;
  std::vector<double> area;
  std::vector<double> edgeLength;
};
// From stage 3: `energy` = RelaxedMap::problem.energy, `edgeLength` = problem.faceEdgeLength,
// J_t evaluated on the relaxed corner uv of `map.relaxed`.
E3Sizing buildE3Sizing(const DecimatedMap& map, const param::Energy& energy,
                       const std::vector<double>& edgeLength);

// E3 of a map g of M_- (new corner positions `cornerUV`, c = 3s+i, each face in its chart):
//   E3(g) = sum_pieces A_{t∩f(s)} || R grad g_s R^T J_t - H_t ||^2_alpha,
// ||M||^2_alpha = alpha (M00^2 + M11^2) + (1 - alpha)(M01^2 + M10^2) (the 1/2 of E2 folded in,
// as in energyE4), R the rotation of the piece's chart change chart(s) -> chart(t): the chain
// rule of surface -> chart(t) -> chart(s) -> g, measured in t's frame (conjugation by a quarter
// turn leaves ||.||_alpha unchanged). A_{t∩f(s)} = piece area x A_t / (parametric area of t).
// For g = identity this is E2 of the relaxed map; for J_t = H_t it is E4.
double energyE3(const DecimatedMap& map, const OverlayPieces& overlay,
                const std::vector<Vec2>& cornerUV, const E3Sizing& sizing, double alpha = 0.5);

// E3 of one face s as a quadratic form in its corner positions x = (u0, v0, u1, v1, u2, v2)
// (the face's own M_- chart): E3_s(x) = 1/2 x^T hessian x + gradient^T x + constant, and
// E3 = sum_s E3_s. The form only sees grad g_s, so it is invariant to a common translation of
// the three corners (hessian and gradient vanish on it).
struct E3FaceTerm {
  Eigen::Matrix<double, 6, 6> hessian = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> gradient = Eigen::Matrix<double, 6, 1>::Zero();
  double constant = 0;
  // Evaluated at the corners minus their mean (the same value, translation invariance): charts
  // far from the origin would otherwise cancel ~|x|^2 terms down to rounding.
  double value(const Eigen::Matrix<double, 6, 1>& x) const {
    const Vec2 mean = (x.segment<2>(0) + x.segment<2>(2) + x.segment<2>(4)) / 3.0;
    Eigen::Matrix<double, 6, 1> y = x;
    for (int c = 0; c < 3; ++c) y.segment<2>(2 * c) -= mean;
    return 0.5 * y.dot(hessian * y) + gradient.dot(y) + constant;
  }
};
std::vector<E3FaceTerm> e3FaceTerms(const DecimatedMap& map, const OverlayPieces& overlay,
                                    const E3Sizing& sizing, double alpha = 0.5);
// The same term for variables in another chart of the face, x' = scale * change(x) per corner
// (e.g. the MIQP's consistent chart and domain scale): value'(x') = scale^2 value(x), which is
// E3 of the problem scaled to `scale` x the grid density, as E4 scales on a scaled domain.
// In miqp::GridProblem terms: inChart(terms[f], g.chartChange[f], g.scale) over the variables
// (g.u(w_i), g.v(w_i)), w_i = g.cornerWedge[3f + i], is the E3 block of face f, in place of the
// E4 block that assembleFaceTerms adds (same 1/2 x^T Q x + c^T x + constant convention).
E3FaceTerm inChart(const E3FaceTerm& term, const Rigid& change, double scale = 1.0);

}  // namespace rmiq::decimate
