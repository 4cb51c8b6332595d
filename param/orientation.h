// SPDX-License-Identifier: MIT
// Convex consistent orientation (paper Sec. 3.1, Eq. (4)). Per triangle, a trisector centred
// at the first Fermat point m of its reference triangle (the shape the energy would give it:
// its 3D corners in the chart frame scaled by the sizing) splits the plane into three
// sectors; a triangle with each corner strictly inside its own sector, and m a fixed
// barycentric combination of the corners, has positive area. That is six linear
// inequalities, normalized to value 1 at the reference shape, with margin eps = 1% of the
// smallest reference edge. Reference angles above 100 degrees are split virtually along the
// altitude (the split point is a fixed combination of two corners), giving 12 inequalities.
#pragma once
#include <array>
#include <vector>

#include "param/energy.h"

namespace rmiq::param {

struct OrientationOptions {
  double splitAngleDeg = 100.0;  // virtual split above this reference angle
  double epsilonRel = 0.01;      // eps as a fraction of the smallest reference edge
};

struct TriangleConstraints {
  bool virtuallySplit = false;
  std::vector<solver::LinearRow> rows;  // 6, or 12 when split; sum a x >= rhs
};

// Barycentric coordinates of the first Fermat point of a triangle with all angles < 120 deg.
Eigen::Vector3d fermatBarycentric(const Vec2& a, const Vec2& b, const Vec2& c);

// The reference triangle of face f in grid units: chart-frame corners divided by h_f.
std::array<Vec2, 3> referenceTriangle(const TriMesh& mesh, const ParamVariables& vars, Index f, double edgeLength);

TriangleConstraints orientationConstraints(const TriMesh& mesh, const field::ChartLayout& layout,
                                           const ParamVariables& vars, Index f, double edgeLength,
                                           const OrientationOptions& options = {});

// The same for any triangle given by its reference shape `ref` (ccw, in grid units) and the
// variables of its corners' u and v (used on M_- by the integer stage).
TriangleConstraints orientationConstraints(const std::array<Vec2, 3>& ref, const std::array<Index, 3>& cu,
                                           const std::array<Index, 3>& cv, const OrientationOptions& options = {});

// Normalized value of a row at x (>= 0 feasible; 1 at the reference shape).
double rowValue(const solver::LinearRow& row, const solver::Vector& x);

}  // namespace rmiq::param
