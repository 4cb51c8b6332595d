// SPDX-License-Identifier: MIT
// The full overlay of M_- and M_relaxed (paper Sec. 3.2, Eq. (E3)): every piece s ∩ f(t).
//
// Per M_- triangle s a flood fill over M_relaxed: Psi_s gives the first relaxed triangle and
// the chart change chart(s) -> chart(t) (its image of s's barycenter lies in t, so the first
// piece is not empty); a piece with an edge of positive length on a relaxed edge continues
// into the triangle behind it, through that edge's transition. s has no cone inside and is
// convex in its chart, so the pieces are convex, tile s, and the fill (a walk through s in
// its own chart) needs no development of several relaxed triangles in one chart. All clipping
// happens in the chart of s, so s keeps its exact stored corners; t is brought there by the
// inverse chart change (quarter turns exact, translations rounded).
#include <algorithm>
#include <cmath>

#include "decimate/decimate.h"
#include "mesh/predicates.h"

namespace rmiq::decimate {

namespace {

// Polygon vertex with the label of the edge that starts at it: 0..2 = edge line of the
// relaxed triangle t (halfedge 3t+j), 3.. = edge of s.
struct PolyVertex {
  Vec2 p;
  int label;
};
constexpr int kEdgeOfS = 3;

double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}
double orientedTwiceArea(const Vec2* p) {
  return cross(p[1] - p[0], p[2] - p[0]);
}

// Sutherland-Hodgman against the left half-plane of a -> b (label j). Vertices are kept or
// cut by the exact sign of orient2d; only the intersection points are constructed.
void clipHalfPlane(const std::vector<PolyVertex>& in, const Vec2& a, const Vec2& b, int j,
                   std::vector<PolyVertex>& out) {
  out.clear();
  const std::size_t n = in.size();
  if (n == 0) return;
  thread_local std::vector<int> side;
  side.resize(n);
  for (std::size_t i = 0; i < n; ++i) side[i] = orient2d(a, b, in[i].p);
  const Vec2 d = b - a;
  for (std::size_t i = 0; i < n; ++i) {
    const PolyVertex& p = in[i];
    const PolyVertex& q = in[(i + 1) % n];
    const int sp = side[i], sq = side[(i + 1) % n];
    if (sp >= 0) {
      // the edge leaving p stays on p's edge unless p is on the line and q is cut away
      out.push_back({p.p, (sp == 0 && sq < 0) ? j : p.label});
      if (sp > 0 && sq < 0) {
        const double fp = cross(d, p.p - a), fq = cross(d, q.p - a);
        const double lambda = fp - fq != 0 ? std::clamp(fp / (fp - fq), 0.0, 1.0) : 0.5;
        out.push_back({p.p + lambda * (q.p - p.p), j});  // exit: along the clip line
      }
    } else if (sq > 0) {
      const double fp = cross(d, p.p - a), fq = cross(d, q.p - a);
      const double lambda = fp - fq != 0 ? std::clamp(fp / (fp - fq), 0.0, 1.0) : 0.5;
      out.push_back({p.p + lambda * (q.p - p.p), p.label});  // entry: on p's edge again
    }
  }
}

// Drops repeated vertices (an edge of zero length keeps the label of the edge after it).
void dropRepeats(std::vector<PolyVertex>& poly) {
  std::size_t m = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    if (m > 0 && poly[m - 1].p == poly[i].p) {
      poly[m - 1].label = poly[i].label;
      continue;
    }
    poly[m++] = poly[i];
  }
  while (m > 1 && poly[m - 1].p == poly[0].p) --m;  // zero-length closing edge
  poly.resize(m);
}

struct Visit {
  Index face;  // relaxed triangle
  Rigid change;
  Index next;  // next visit of the same triangle by this s, or kInvalid
};

}  // namespace

OverlayPieces buildOverlayPieces(const DecimatedMap& map, const OverlayOptions& options) {
  const RelaxedDomain& d = map.relaxed;
  const Index F = map.numFaces();
  OverlayPieces ov;
  ov.faceStart.assign(F + 1, 0);
  ov.pieces.reserve(static_cast<std::size_t>(d.numFaces()) * 2);
  if (options.polygons) ov.polygonStart.push_back(0);
  // firstVisit[t]: index into `visits` of s's first visit of t, valid if visitOwner[t] == s
  std::vector<Index> firstVisit(d.numFaces(), kInvalid), visitOwner(d.numFaces(), kInvalid);
  std::vector<Visit> visits;
  std::vector<Index> queue;
  std::vector<PolyVertex> poly, tmp;
  auto sameChange = [&](const Rigid& a, const Rigid& b) {
    return a.r == b.r && (a.t - b.t).norm() <= options.sheetTolerance * (1 + a.t.norm());
  };
  // Queues (t, change) unless s already visited t with the same chart change.
  auto visit = [&](Index s, Index t, const Rigid& change) {
    if (visitOwner[t] == s) {
      Index k = firstVisit[t], last = kInvalid;
      for (; k != kInvalid; last = k, k = visits[k].next)
        if (sameChange(visits[k].change, change)) return;
      visits[last].next = static_cast<Index>(visits.size());
      ++ov.extraSheets;
    } else {
      visitOwner[t] = s;
      firstVisit[t] = static_cast<Index>(visits.size());
    }
    visits.push_back({t, change, kInvalid});
    queue.push_back(static_cast<Index>(visits.size()) - 1);
  };
  for (Index s = 0; s < F; ++s) {
    ov.faceStart[s] = ov.numPieces();
    visits.clear();
    queue.clear();
    const Vec2* S = &map.mesh.uv[3 * s];
    visit(s, map.chart[s].relaxedFace, map.chart[s].psi);
    for (std::size_t k = 0; k < queue.size(); ++k) {
      const Index t = visits[queue[k]].face;
      const Rigid change = visits[queue[k]].change;
      const Rigid back = change.inverse();
      Vec2 T[3];
      for (int i = 0; i < 3; ++i) T[i] = back(d.uv[3 * t + i]);
      poly.assign({{S[0], kEdgeOfS}, {S[1], kEdgeOfS + 1}, {S[2], kEdgeOfS + 2}});
      for (int j = 0; j < 3 && !poly.empty(); ++j) {
        clipHalfPlane(poly, T[j], T[(j + 1) % 3], j, tmp);
        std::swap(poly, tmp);
      }
      dropRepeats(poly);
      if (poly.size() < 3) {
        ov.startFailures += k == 0;
        continue;
      }
      // area and centroid relative to the first vertex (the chart may be far from the origin)
      double twoA = 0;
      Vec2 c = Vec2::Zero();
      for (std::size_t i = 1; i + 1 < poly.size(); ++i) {
        const Vec2 a = poly[i].p - poly[0].p, b = poly[i + 1].p - poly[0].p;
        const double w = cross(a, b);
        twoA += w;
        c += w * (a + b);
      }
      if (!(twoA > 0)) {
        ov.startFailures += k == 0;
        continue;
      }
      ov.pieces.push_back({s, t, change, 0.5 * twoA, poly[0].p + c / (3 * twoA)});
      if (options.polygons) {
        for (const PolyVertex& v : poly) ov.polygonVertices.push_back(v.p);
        ov.polygonStart.push_back(static_cast<Index>(ov.polygonVertices.size()));
      }
      // Continue through every relaxed edge the piece touches along a segment. Segments shorter
      // than minCrossing x the edge are rounding contacts: where an edge of s runs along a
      // relaxed edge, the transformed corners put a sliver of s on the far side, and at a cone
      // vertex of s such slivers would lead the fill around the cone onto another sheet, where
      // the chart shows a false overlap. A genuine piece behind such a segment is a cap of
      // relative area below minCrossing^2.
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const int j = poly[i].label;
        if (j >= kEdgeOfS) continue;
        const double contact = (poly[(i + 1) % poly.size()].p - poly[i].p).norm();
        if (!(contact > options.minCrossing * (T[(j + 1) % 3] - T[j]).norm())) continue;
        const Index h = 3 * t + j, o = d.opposite[h];
        if (o == kInvalid) {
          ++ov.boundaryContacts;
          continue;
        }
        visit(s, o / 3, d.transition[h].after(change));
      }
    }
  }
  ov.faceStart[F] = ov.numPieces();
  // the area checks: the pieces tile both meshes
  std::vector<double> relaxedSum(d.numFaces(), 0.0);
  for (Index s = 0; s < F; ++s) {
    double sum = 0;
    for (Index p = ov.faceStart[s]; p < ov.faceStart[s + 1]; ++p) {
      sum += ov.pieces[p].area;
      relaxedSum[ov.pieces[p].relaxedFace] += ov.pieces[p].area;
    }
    const double a = 0.5 * orientedTwiceArea(&map.mesh.uv[3 * s]);
    ov.minusAreaError = std::max(ov.minusAreaError, std::abs(sum - a) / std::abs(a));
  }
  for (Index t = 0; t < d.numFaces(); ++t) {
    const double a = 0.5 * orientedTwiceArea(&d.uv[3 * t]);
    ov.relaxedAreaError = std::max(ov.relaxedAreaError, std::abs(relaxedSum[t] - a) / std::abs(a));
  }
  return ov;
}

}  // namespace rmiq::decimate
