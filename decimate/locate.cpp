// SPDX-License-Identifier: MIT
// The map back f_deci: M_- -> M_relaxed and its inverse (paper Sec. 3.2, "Maintaining the
// Map"): straight walks over M_relaxed through the transitions, and the overlay of both meshes.
#include <algorithm>
#include <cmath>

#include "decimate/decimate.h"
#include "mesh/predicates.h"

namespace rmiq::decimate {

namespace {

Vec3 barycentric(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
  const double det = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  const double l1 = ((p - a).x() * (c - a).y() - (p - a).y() * (c - a).x()) / det;
  const double l2 = ((b - a).x() * (p - a).y() - (b - a).y() * (p - a).x()) / det;
  return Vec3(1 - l1 - l2, l1, l2);
}

Vec3 clampBary(Vec3 b) {
  for (int i = 0; i < 3; ++i) b[i] = std::max(0.0, b[i]);
  const double s = b.sum();
  return s > 0 ? Vec3(b / s) : Vec3(1.0 / 3, 1.0 / 3, 1.0 / 3);
}

}  // namespace

namespace {

enum class Walk { Reached, Boundary, Steps };

// Whether q lies on the segment ab up to round-off: at most 1e-12 of the coordinates' magnitude
// off its line, and between its end points to the same tolerance. A target computed in another
// chart or as a barycenter of a triangle along a straight boundary can be an ulp outside.
bool onSegmentWithinRoundoff(const Vec2& a, const Vec2& b, const Vec2& q) {
  constexpr double kRel = 1e-12;
  const Vec2 e = b - a, d = q - a;
  const double len2 = e.squaredNorm();
  if (!(len2 > 0)) return false;
  const double scale =
      std::max({1.0, a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff(), q.cwiseAbs().maxCoeff()});
  const double len = std::sqrt(len2), tol = kRel * scale;
  const double off = std::abs(e.x() * d.y() - e.y() * d.x()) / len;
  const double along = e.dot(d) / len;
  return off <= tol && along >= -tol && along <= len + tol;
}

// Straight walk over a triangle mesh with per-corner chart coordinates and per-halfedge
// transitions (M_relaxed or M_-): from s (in `face`, its chart) towards q. Every decision is an
// exact orient2d on the current chart's stored corners and the transformed target.
Walk walkCharts(const std::vector<Vec2>& uv, const std::vector<Index>& opposite,
                const std::vector<Rigid>& transition, Index& face, Rigid& change, Vec2 s, Vec2 q) {
  change = Rigid{};
  Index entry = kInvalid;  // halfedge of the current face we came in through
  const Index maxSteps = 4 * static_cast<Index>(opposite.size() / 3) + 16;
  for (Index step = 0; step < maxSteps; ++step) {
    const Vec2* p = &uv[3 * face];
    int out[3], nOut = 0;
    for (int i = 0; i < 3; ++i) {
      if (3 * face + i == entry) continue;
      if (orient2d(p[i], p[(i + 1) % 3], q) < 0) out[nOut++] = i;
    }
    if (nOut == 0) return Walk::Reached;
    int e = out[0], other = -1;
    // q beyond two edges: which side of their shared vertex does the segment pass?
    if (nOut == 2) {
      int i = out[0], j = out[1];
      if ((i + 1) % 3 != j) std::swap(i, j);  // edge i ends where edge j starts
      const int o = orient2d(s, q, p[j]);
      e = o > 0 ? i : j;
      other = o > 0 ? j : i;
    }
    Index h = 3 * face + e, o = opposite[h];
    if (o == kInvalid) {
      // The exact decisions lead out of the domain. Only round-off can have put the target there
      // if it is on this boundary edge (then this face is its face), or if the segment runs
      // along the boundary past the shared vertex (then the other edge goes on).
      if (onSegmentWithinRoundoff(p[e], p[(e + 1) % 3], q)) return Walk::Reached;
      if (other < 0 || opposite[3 * face + other] == kInvalid) return Walk::Boundary;
      e = other;
      h = 3 * face + e, o = opposite[h];
    }
    const Rigid& g = transition[h];
    s = g(s), q = g(q);
    change = g.after(change);
    face = o / 3;
    entry = o;
  }
  return Walk::Steps;
}

}  // namespace

bool walkRelaxed(const RelaxedDomain& d, Index& face, Rigid& change, Vec2 s, Vec2 q) {
  return walkCharts(d.uv, d.opposite, d.transition, face, change, s, q) == Walk::Reached;
}

RelaxedPoint locateOnInput(const DecimatedMap& map, Index f, const Vec3& bary) {
  RelaxedPoint r;
  const Vec2* c = &map.mesh.uv[3 * f];
  const Vec2 p = bary[0] * c[0] + bary[1] * c[1] + bary[2] * c[2];
  const Vec2 m = (c[0] + c[1] + c[2]) / 3.0;
  const ChartMap& cm = map.chart[f];
  Index face = cm.relaxedFace;
  Rigid change;
  r.ok = walkRelaxed(map.relaxed, face, change, cm.psi(m), cm.psi(p));
  const Rigid total = change.after(cm.psi);
  r.face = face;
  r.uv = total(p);
  const Vec2* t = &map.relaxed.uv[3 * face];
  r.bary = clampBary(barycentric(r.uv, t[0], t[1], t[2]));
  const auto& fv = map.relaxed.faces[face];
  r.position = r.bary[0] * map.relaxed.positions[fv[0]] + r.bary[1] * map.relaxed.positions[fv[1]] +
               r.bary[2] * map.relaxed.positions[fv[2]];
  return r;
}

// The inverse map M_relaxed -> M_- by the same straight walks, now over M_- (paper Sec. 3.2).
// Every relaxed triangle t gets a seed: a point a of t (its chart) with its exact counterpart
// in M_- (face, point in that face's chart) and the chart change chart(t) -> chart(face). Any
// point q of t is then found by walking M_- from the counterpart of a towards toMinus(q): the
// segment a -> q lies in the closed triangle t, so it is straight on the flat domain and passes
// no cone (cones are vertices of t and a is never one), and the walk through the transitions of
// M_- composes exactly the chart change along it. Seeds:
//  - t = Psi_s's relaxed face: a = psi_s(barycenter of s), counterpart the barycenter of s
//    (the invariant of the forward map);
//  - breadth first over the edges of M_relaxed: from the seed of t walk to the midpoint of the
//    edge t|t' (a segment inside t), and that midpoint, seen from t', is the seed of t'.
// No development of several relaxed triangles in one chart is ever needed, so the sheets around
// negative cones cannot be confused.
Overlay buildOverlay(const DecimatedMap& map) {
  const RelaxedDomain& d = map.relaxed;
  Overlay ov;
  ov.seed.assign(d.numFaces(), {});
  std::vector<Index> queue;
  queue.reserve(d.numFaces());
  for (Index s = 0; s < map.numFaces(); ++s) {
    const ChartMap& cm = map.chart[s];
    Overlay::Seed& sd = ov.seed[cm.relaxedFace];
    if (sd.minusFace != kInvalid) continue;
    const Vec2* P = &map.mesh.uv[3 * s];
    sd.minusFace = s;
    sd.minusPoint = (P[0] + P[1] + P[2]) / 3.0;
    sd.toMinus = cm.psi.inverse();
    sd.anchor = cm.psi(sd.minusPoint);
    queue.push_back(cm.relaxedFace);
  }
  for (std::size_t k = 0; k < queue.size(); ++k) {
    const Index t = queue[k];
    const Overlay::Seed sd = ov.seed[t];
    for (int i = 0; i < 3; ++i) {
      const Index h = 3 * t + i, o = d.opposite[h];
      if (o == kInvalid) continue;
      const Index tn = o / 3;
      if (ov.seed[tn].minusFace != kInvalid) continue;
      const Vec2 mid = 0.5 * (d.uv[h] + d.uv[3 * t + (i + 1) % 3]);
      Index face = sd.minusFace;
      Rigid change;
      const Vec2 target = sd.toMinus(mid);
      const Walk w = walkCharts(map.mesh.uv, map.opposite, map.transition, face, change,
                                sd.minusPoint, target);
      if (w == Walk::Steps) {
        ++ov.seedFailures;
        continue;
      }
      Overlay::Seed& next = ov.seed[tn];
      next.minusFace = face;
      next.minusPoint = change(target);
      next.toMinus = change.after(sd.toMinus).after(d.transition[h].inverse());
      next.anchor =
          0.5 * (d.uv[o] + d.uv[3 * tn + (o + 1) % 3]);  // the same midpoint in the chart of t'
      queue.push_back(tn);
    }
  }
  // every input vertex through one of its triangles
  ov.inputVertex.assign(d.positions.size(), {});
  std::vector<char> done(d.positions.size(), 0);
  for (Index t = 0; t < d.numFaces(); ++t)
    for (int i = 0; i < 3; ++i) {
      const Index v = d.faces[t][i];
      if (done[v]) continue;
      Vec3 b = Vec3::Zero();
      b[i] = 1;
      const MinusPoint m = locateInMinus(map, ov, t, b);
      if (!m.ok) continue;
      done[v] = 1;
      ov.inputVertex[v] = {m.face, clampBary(m.bary)};
    }
  // vertices of M_- are located exactly at their corner
  for (Index f = 0; f < map.numFaces(); ++f)
    for (int i = 0; i < 3; ++i) {
      const Index v = map.inputVertex[map.mesh.mesh.faces[f][i]];
      if (v == kInvalid) continue;
      Vec3 b = Vec3::Zero();
      b[i] = 1;
      ov.inputVertex[v] = {f, b};
      done[v] = 1;
    }
  for (char x : done) ov.unlocatedVertices += !x;
  return ov;
}

MinusPoint locateInMinus(const DecimatedMap& map, const Overlay& ov, Index t, const Vec3& bary) {
  MinusPoint r;
  const Overlay::Seed& sd = ov.seed[t];
  if (sd.minusFace == kInvalid) return r;
  const Vec2* c = &map.relaxed.uv[3 * t];
  const Vec2 q = bary[0] * c[0] + bary[1] * c[1] + bary[2] * c[2];
  Index face = sd.minusFace;
  Rigid change;
  const Vec2 target = sd.toMinus(q);
  const Walk w =
      walkCharts(map.mesh.uv, map.opposite, map.transition, face, change, sd.minusPoint, target);
  r.face = face;
  r.uv = change(target);
  const Vec2* P = &map.mesh.uv[3 * face];
  r.bary = barycentric(r.uv, P[0], P[1], P[2]);
  // A target on the boundary of M_- may round to just outside it: the walk stops at the
  // boundary edge, and the point is accepted if it is within rounding of the last triangle.
  r.ok = w == Walk::Reached || (w == Walk::Boundary && r.bary.minCoeff() > -1e-9);
  return r;
}

}  // namespace rmiq::decimate
