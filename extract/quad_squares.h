// SPDX-License-Identifier: MIT
// Points of an extracted quad's grid square, found in the triangles that hold its cells: the
// half-integer points where sheets split quads (double_edges.h) and the start of a grid loop
// (grid_loops.h). The inside tests are exact (the points are dyadic in the cell's chart).
#pragma once
#include <array>
#include <optional>
#include <utility>
#include <vector>

#include "extract/cells.h"
#include "extract/grid_points.h"

namespace rmiq::extract {

class QuadSquares {
 public:
  // quadRoot: each emitted quad (corners in its open face's order) with that open face's root cell.
  QuadSquares(const Cells& cells, RotationUnionFind& uf, const SanitizedMap& map,
              const std::vector<int>& orientation,
              std::vector<std::pair<std::array<Index, 4>, Index>> quadRoot);

  struct Chart {
    Index face = kInvalid;
    std::array<Vec2, 4> corners;  // the square's corners, in the quad's order, in face's chart
    Vec2 point = Vec2::Zero();    // the point asked for, in face's chart
  };
  // A positive triangle holding a cell of `quad` and the point sum_k weights[k] corner_k of its
  // square (in its interior if `strict`); nothing for a quad not emitted from one open face.
  std::optional<Chart> find(const std::array<Index, 4>& quad, const std::array<double, 4>& weights,
                            bool strict);
  // The same point as a surface point of the map's mesh.
  std::optional<SurfacePoint> locate(const std::array<Index, 4>& quad,
                                     const std::array<double, 4>& weights);

 private:
  const Cells& cells_;
  RotationUnionFind& uf_;
  const SanitizedMap& map_;
  const std::vector<int>& orientation_;
  std::vector<std::pair<std::array<Index, 4>, Index>> quadRoot_;  // sorted
  std::vector<Index> cellStart_, cellOf_;                         // cells per root (CSR)
};

}  // namespace rmiq::extract
