// SPDX-License-Identifier: MIT
// The integer problem (P2) of the paper (Sec. 3.1, 3.4) on the decimated mesh M_-:
//   minimize E4(g) = sum_s A_s ||grad g_s - I||^2_alpha over the corner positions g of M_-,
//   subject to the transitions (1) with integer translations, cones and feature vertices on
//   integer points (2), feature curves and boundaries on integer iso-lines, and the
//   orientation constraints (4) of every triangle, plus the separators (5) of stage 5.
//
// Variables: the faces of M_- are brought into consistent charts along a dual spanning tree;
// edges whose transition is then the identity are inner edges, the others are cut edges
// with a translation variable per arc (a chain of cut edges through regular vertices).
//   x[2w], x[2w+1]       u, v of wedge w (corners of one vertex joined by inner edges)
//   x[2W+2a], x[2W+2a+1] translation of arc a
// The domain is M_- in those charts, scaled by `scale` (grid units; the primal heuristic
// scales up until rounding stays feasible).
#pragma once
#include <array>
#include <vector>

#include "decimate/decimate.h"
#include "param/orientation.h"
#include "solver/qp.h"

namespace rmiq::miqp {

struct GridProblemOptions {
  double alpha = 0.5;  // anisotropy of E4 (as in E2)
  double scale = 1.0;  // domain scale: the map aims at scale x the requested grid density
  param::OrientationOptions orientation;
  double featureAxisTolerance =
      1e-6;  // a feature edge is on an iso-line if its minor uv extent is below this x the major
  double identityTolerance =
      1e-9;  // a transition closer than this (relative) to the identity is an inner edge
  // Optional: E3 (paper Sec. 3.2, the overlay energy against the input's sizing; per M_- face,
  // decimate::e3FaceTerms) in place of E4, for non-uniform sizing. Not owned; must outlive the
  // problem's construction.
  const std::vector<decimate::E3FaceTerm>* e3 = nullptr;
};

// One 2D quantity as linear expressions of the variables: (u-row, v-row), rhs = constant part.
struct LinearVec2 {
  solver::LinearRow u, v;
};

struct GridProblem {
  Index numWedges = 0, numArcs = 0;
  Index numVariables() const { return 2 * numWedges + 2 * numArcs; }
  Index u(Index w) const { return 2 * w; }
  Index v(Index w) const { return 2 * w + 1; }
  Index tu(Index a) const { return 2 * numWedges + 2 * a; }
  Index tv(Index a) const { return 2 * numWedges + 2 * a + 1; }

  double scale = 1;
  std::vector<decimate::Rigid> chartChange;  // per face: its M_- chart -> the consistent chart
  std::vector<Vec2> domainUV;                // per corner: M_- in the consistent chart, x scale
  std::vector<Index> cornerWedge;            // per corner
  std::vector<Index> wedgeVertex;            // per wedge
  // Per halfedge: kInvalid for inner and boundary edges, else the arc whose translation
  // enters its transition; transition(h) maps face(h)'s chart to face(opp h)'s chart as
  //   p -> R90^{arcRotation} p + t_arc  (arcForward) or its inverse.
  std::vector<Index> halfedgeArc;
  std::vector<char> arcForward;
  std::vector<int> arcRotation;      // per arc
  std::vector<Vec2> arcTranslation;  // per arc: the value in M_- (x scale)

  solver::QuadraticProblem qp;  // E4 + equalities (transitions, features, anchors)
  std::vector<solver::LinearRow> orientationRows;  // (4) of every triangle, >= form
  std::vector<Index> orientationFaceStart;         // rows of face f: [start[f], start[f+1])
  std::vector<Index> integerVariables;             // ascending
  std::vector<int> integerClass;  // 0 cone / feature vertex, 1 feature iso-value, 2 translation
  solver::Vector domainX;         // the variables of M_- itself (x scale): E4 = 0 there
  bool e3 = false;                // the energy is E3 (options.e3), whose minimum is not M_-
  double energyConstant = 0;      // E4 = 1/2 x'Qx + c'x + energyConstant
  Index cutEdges = 0, virtualSplits = 0, featureEdges = 0;

  // Per vertex of M_-: the angle sum of M_- in quarter turns (4 at a regular interior vertex),
  // -1 on the boundary. A map without flipped triangles can still wind around a vertex twice
  // (angle sum 4 pi: a branch point the orientation constraints do not see); an integer map is
  // only valid if every interior vertex keeps the angle sum of the domain.
  std::vector<int> interiorQuarterTurns;
  // Whether the corner positions keep interiorQuarterTurns (cornerUV without flipped triangles).
  bool keepsVertexAngles(const std::vector<Vec2>& cornerUV) const;
  // Per corner: its vertex of M_- (wedgeVertex[cornerWedge[c]]).
  std::vector<Index> cornerVertex() const;

  // The transition of halfedge h under solution x.
  decimate::Rigid transition(Index h, const solver::Vector& x) const;
  // The corner positions of a solution x (each face in its consistent chart).
  std::vector<Vec2> cornerUV(const solver::Vector& x) const;
  // E4 of a solution.
  double energy(const solver::Vector& x) const;
  // The position of corner c of face(c) expressed in the chart of face(h0) after crossing the
  // halfedges `crossed` backwards (crossed[k] leaves the k-th face of a path starting at face(h0)).
  LinearVec2 pathExpression(Index corner, const std::vector<Index>& crossed) const;
};

GridProblem buildGridProblem(const decimate::DecimatedMap& minus,
                             const GridProblemOptions& options = {});

// E4 and the orientation constraints of every face from g.domainUV and g.cornerWedge (sets
// qp.Q, qp.c, energyConstant, orientationRows, orientationFaceStart); used by buildGridProblem
// and by the refinement stage on its own triangulation.
void assembleFaceTerms(GridProblem& g, double alpha, const param::OrientationOptions& orientation,
                       const std::vector<decimate::E3FaceTerm>* e3 = nullptr);

}  // namespace rmiq::miqp
