// SPDX-License-Identifier: MIT
#include "extract/grid_loops.h"

#include "mesh/predicates.h"

namespace rmiq::extract {

std::optional<GridLoop> traceGridLoop(const Connectivity& conn, const SanitizedMap& map, Index face,
                                      const Vec2& start, const Vec2& step, int units,
                                      Index maxCrossings) {
  GridLoop loop;
  loop.face = face, loop.translation = double(units) * step;
  Vec2 from = start, to = start + loop.translation;  // the segment, in the current face's chart
  Index f = face, entry = kInvalid;                  // entry: the halfedge of f crossed into it
  for (Index crossings = 0; crossings <= maxCrossings; ++crossings) {
    const Vec2* c[3] = {&map.uv[3 * f], &map.uv[3 * f + 1], &map.uv[3 * f + 2]};
    bool inside = true;
    for (int i = 0; i < 3; ++i) inside = inside && orient2d(*c[i], *c[(i + 1) % 3], to) > 0;
    if (inside) {
      if (f != face || to != start) return std::nullopt;  // the line does not close here
      return loop;
    }
    // The edge the segment leaves through: crossed by the line, the end beyond it.
    Index exit = kInvalid;
    for (int i = 0; i < 3; ++i) {
      const Index h = 3 * f + i;
      if (h == entry) continue;
      const int a = orient2d(from, to, *c[i]), b = orient2d(from, to, *c[(i + 1) % 3]);
      if (a == 0 || b == 0) return std::nullopt;  // through a vertex: not decided here
      if (a == b || orient2d(*c[i], *c[(i + 1) % 3], to) >= 0) continue;
      exit = h;
      break;
    }
    const Index o = exit == kInvalid ? kInvalid : conn.opposite(exit);
    if (o == kInvalid) return std::nullopt;  // the boundary, or the end on an edge
    loop.crossed.push_back(exit);
    const Transition& t = map.transition[exit];
    from = t.apply(from), to = t.apply(to);
    f = Connectivity::face(o), entry = o;
  }
  return std::nullopt;
}

}  // namespace rmiq::extract
