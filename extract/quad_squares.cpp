// SPDX-License-Identifier: MIT
#include "extract/quad_squares.h"

#include <algorithm>
#include <numeric>

#include "mesh/predicates.h"

namespace rmiq::extract {

QuadSquares::QuadSquares(const Cells& cells, RotationUnionFind& uf, const SanitizedMap& map,
                         const std::vector<int>& orientation,
                         std::vector<std::pair<std::array<Index, 4>, Index>> quadRoot)
    : cells_(cells), uf_(uf), map_(map), orientation_(orientation), quadRoot_(std::move(quadRoot)) {
  std::sort(quadRoot_.begin(), quadRoot_.end());
  cellStart_.assign(size_t(cells.size()) + 1, 0);
  std::vector<Index> rootOf(cells.size());
  for (Index c = 0; c < cells.size(); ++c) {
    int r = 0;
    rootOf[c] = uf.find(c, &r);
    ++cellStart_[rootOf[c] + 1];
  }
  std::partial_sum(cellStart_.begin(), cellStart_.end(), cellStart_.begin());
  cellOf_.resize(cells.size());
  std::vector<Index> fill(cellStart_.begin(), cellStart_.end() - 1);
  for (Index c = 0; c < cells.size(); ++c) cellOf_[fill[rootOf[c]]++] = c;
}

std::optional<QuadSquares::Chart> QuadSquares::find(const std::array<Index, 4>& quad,
                                                    const std::array<double, 4>& weights,
                                                    bool strict) {
  const auto it =
      std::lower_bound(quadRoot_.begin(), quadRoot_.end(), std::make_pair(quad, Index(-1)));
  if (it == quadRoot_.end() || it->first != quad) return std::nullopt;  // e.g. a fold-hole quad
  static constexpr int ou[4] = {0, 1, 1, 0}, ov[4] = {0, 0, 1, 1};      // square corner k
  const int bound = strict ? 1 : 0;
  for (Index i = cellStart_[it->second]; i < cellStart_[it->second + 1]; ++i) {
    const Index c = cellOf_[i], f = cells_.face(c);
    if (orientation_[f] <= 0) continue;
    int r = 0;
    uf_.find(c, &r);  // corner k of the cell is corner k + r of the quad
    Chart chart;
    chart.face = f;
    for (int k = 0; k < 4; ++k) {
      const int j = (k - r + 4) & 3;
      chart.corners[k] =
          Vec2(double(cells_.square(c).u + ou[j]), double(cells_.square(c).v + ov[j]));
      chart.point += weights[k] * chart.corners[k];
    }
    const Vec2 &t0 = map_.uv[3 * f], &t1 = map_.uv[3 * f + 1], &t2 = map_.uv[3 * f + 2];
    const Vec2& p = chart.point;
    if (orient2d(t0, t1, p) >= bound && orient2d(t1, t2, p) >= bound &&
        orient2d(t2, t0, p) >= bound)
      return chart;
  }
  return std::nullopt;
}

std::optional<SurfacePoint> QuadSquares::locate(const std::array<Index, 4>& quad,
                                                const std::array<double, 4>& weights) {
  const std::optional<Chart> chart = find(quad, weights, false);
  if (!chart) return std::nullopt;
  const Index f = chart->face;
  const Vec2 &t0 = map_.uv[3 * f], &t1 = map_.uv[3 * f + 1], &t2 = map_.uv[3 * f + 2];
  const Vec2& p = chart->point;
  auto cross = [](const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); };
  const Vec3 b(std::max(0.0, cross(t1 - p, t2 - p)), std::max(0.0, cross(t2 - p, t0 - p)),
               std::max(0.0, cross(t0 - p, t1 - p)));
  return SurfacePoint{f, b / b.sum()};
}

}  // namespace rmiq::extract
