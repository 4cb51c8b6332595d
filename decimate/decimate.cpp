// SPDX-License-Identifier: MIT
// Stage 4: collapses, Delaunay flips and integer-critical splits in parameter space with the
// chart maps Psi maintained (paper Sec. 3.2). See decimate.h for the contract.
#include "decimate/decimate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "field/features.h"
#include "field/singularities.h"
#include "mesh/connectivity.h"
#include "mesh/predicates.h"
#include "param/relaxed.h"

namespace rmiq::decimate {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Adds the seconds since the last call to `slot` (the stage timing breakdown in DecimateStats).
struct Lap {
  std::chrono::steady_clock::time_point last = std::chrono::steady_clock::now();
  void operator()(double& slot) {
    const auto now = std::chrono::steady_clock::now();
    slot += std::chrono::duration<double>(now - last).count();
    last = now;
  }
};

inline Index nxt(Index h) {
  return h % 3 == 2 ? h - 2 : h + 1;
}
inline Index prv(Index h) {
  return h % 3 == 0 ? h + 2 : h - 1;
}
inline Index fc(Index h) {
  return h / 3;
}

double cornerAngle(const Vec2& p, const Vec2& a, const Vec2& b) {  // angle at p from a to b
  const Vec2 u = a - p, v = b - p;
  return std::atan2(u.x() * v.y() - u.y() * v.x(), u.dot(v));
}

// Positively oriented (exactly) and not flatter than `flatness`: twice the area over the
// longest edge squared (DecimateOptions::minTriangleFlatness).
bool properTriangle(const Vec2& a, const Vec2& b, const Vec2& c, double flatness) {
  if (orient2d(a, b, c) <= 0) return false;
  const Vec2 u = b - a, v = c - a, w = c - b;
  const double longest = std::max({u.squaredNorm(), v.squaredNorm(), w.squaredNorm()});
  return u.x() * v.y() - u.y() * v.x() >= flatness * longest;
}

// M_- under construction: face slots with corner vertices and uv, per halfedge the opposite
// and the transition, per face the chart map.
struct Work {
  const RelaxedDomain& rel;
  const DecimateOptions& opt;
  std::vector<std::array<Index, 3>> fv;
  std::vector<std::array<Vec2, 3>> uv;
  std::vector<Index> opp;
  std::vector<Rigid> tr;
  std::vector<char> feat;   // per halfedge
  std::vector<char> alive;  // per face
  std::vector<ChartMap> psi;
  std::vector<Index> vhe;   // per vertex: some outgoing halfedge, kInvalid if removed
  std::vector<char> fixed;  // per vertex
  std::vector<Index> mark;  // scratch stamps per vertex
  Index stamp = 0;
  DecimateStats& st;

  Work(const RelaxedDomain& r, const DecimateOptions& o, DecimateStats& s)
      : rel(r), opt(o), st(s) {}

  Index from(Index h) const { return fv[fc(h)][h % 3]; }
  Index to(Index h) const { return fv[fc(h)][(h + 1) % 3]; }
  const Vec2& uvAt(Index h) const { return uv[fc(h)][h % 3]; }  // uv of from(h) in chart of face(h)

  Index newVertex(bool isFixed) {
    vhe.push_back(kInvalid);
    fixed.push_back(isFixed);
    mark.push_back(0);
    return static_cast<Index>(vhe.size()) - 1;
  }
  Index newFace() {
    fv.push_back({kInvalid, kInvalid, kInvalid});
    uv.push_back({Vec2::Zero(), Vec2::Zero(), Vec2::Zero()});
    for (int i = 0; i < 3; ++i) opp.push_back(kInvalid), tr.push_back({}), feat.push_back(0);
    alive.push_back(1);
    psi.push_back({});
    return static_cast<Index>(fv.size()) - 1;
  }
  void touchFace(Index f) {
    for (int i = 0; i < 3; ++i) vhe[fv[f][i]] = 3 * f + i;
  }

  // Outgoing halfedges of v counter-clockwise; for a boundary vertex starting at the one whose
  // opposite is missing. Returns true for a boundary vertex.
  bool ring(Index v, std::vector<Index>& out) const {
    out.clear();
    Index h = vhe[v], start = h;
    // rotate clockwise to the boundary (or all the way round)
    while (opp[h] != kInvalid) {
      h = nxt(opp[h]);
      if (h == start) break;
    }
    const bool boundary = opp[h] == kInvalid;
    start = h;
    do {
      out.push_back(h);
      h = opp[prv(h)];
    } while (h != kInvalid && h != start);
    return boundary;
  }

  // Psi update (paper Sec. 3.2): the barycenter of face f moved from mOld to mNew (both in the
  // chart of f); follow the segment over M_relaxed.
  void moveBarycenter(Index f, const Vec2& mOld, const Vec2& mNew) {
    ChartMap& c = psi[f];
    Index face = c.relaxedFace;
    Rigid change;
    if (!walkRelaxed(rel, face, change, c.psi(mOld), c.psi(mNew))) ++st.walkFailures;
    c.relaxedFace = face;
    c.psi = change.after(c.psi);
  }
  Vec2 barycenter(Index f) const { return (uv[f][0] + uv[f][1] + uv[f][2]) / 3.0; }

  bool isFeatureEdge(Index h) const { return feat[h] || opp[h] == kInvalid; }

  // ---------------- halfedge collapse a -> b ----------------
  std::vector<Index> ringA, ringB;
  std::vector<Rigid> G;
  std::vector<Vec2> curveDirs;
  bool collapse(Index a, Index b) {
    if (fixed[a] || (opt.maxCollapses >= 0 && st.collapses >= opt.maxCollapses)) return false;
    const bool boundary = ring(a, ringA);
    const size_t n = ringA.size();
    // charts: G[k] maps the chart of face(ringA[0]) to the chart of face(ringA[k])
    G.assign(n, Rigid{});
    for (size_t k = 1; k < n; ++k) G[k] = tr[prv(ringA[k - 1])].after(G[k - 1]);
    // faces with edge ab and curve edges at a
    int withB = 0, curveEdges = 0;
    Index bk = kInvalid;  // ring index where b's uv is read
    Vec2 bLocal = Vec2::Zero();
    bool abFeature = false, abBoundary = false;
    Index others[2] = {kInvalid, kInvalid};  // the third vertices of the removed faces
    curveDirs.clear();
    for (size_t k = 0; k < n; ++k) {
      const Index h = ringA[k], hp = prv(h);
      if (isFeatureEdge(h))
        ++curveEdges, curveDirs.push_back(G[k].inverse()(uv[fc(h)][(h + 1) % 3]));
      if (boundary && k + 1 == n && isFeatureEdge(hp))
        ++curveEdges, curveDirs.push_back(G[k].inverse()(uvAt(hp)));
      if (to(h) == b) {
        if (withB < 2) others[withB] = from(hp);
        ++withB, bk = static_cast<Index>(k), bLocal = uv[fc(h)][(h + 1) % 3];
        abFeature |= isFeatureEdge(h) != 0, abBoundary |= opp[h] == kInvalid;
      }
      if (from(hp) == b) {
        if (withB < 2) others[withB] = to(h);
        ++withB, bk = static_cast<Index>(k), bLocal = uvAt(hp);
        abFeature |= isFeatureEdge(hp) != 0, abBoundary |= opp[hp] == kInvalid;
      }
    }
    if (withB == 0) return false;
    if (withB != (abBoundary ? 1 : 2)) {
      ++st.rejectedLink;
      return false;
    }
    const Vec2 aStart = uvAt(ringA[0]);
    // the feature rules: a curve vertex only along its straight curve
    if (curveEdges > 0) {
      if (!opt.collapseAlongFeatures || curveEdges != 2 || !abFeature) return false;
      const Vec2 d0 = (curveDirs[0] - aStart).normalized(),
                 d1 = (curveDirs[1] - aStart).normalized();
      const double bend = std::abs(std::atan2(d0.x() * d1.y() - d0.y() * d1.x(), d0.dot(d1)));
      if (kPi - bend > opt.straightCurveTolerance) return false;
    }
    // flat vertex: the ring's angle sum is 2 pi (or pi on the boundary)
    double angleSum = 0;
    for (size_t k = 0; k < n; ++k) {
      const Index h = ringA[k];
      angleSum += cornerAngle(uvAt(h), uv[fc(h)][(h + 1) % 3], uv[fc(h)][(h + 2) % 3]);
    }
    if (std::abs(angleSum - (boundary ? kPi : 2 * kPi)) > opt.flatAngleTolerance) return false;
    // link condition: the common neighbours of a and b are exactly the removed faces' apexes
    ++stamp;
    for (size_t k = 0; k < n; ++k) {
      mark[to(ringA[k])] = stamp;
      if (boundary && k + 1 == n) mark[from(prv(ringA[k]))] = stamp;
    }
    const bool bBoundary = ring(b, ringB);
    if (boundary && bBoundary && !abFeature) return false;
    int common = 0;
    for (size_t k = 0; k < ringB.size(); ++k) {
      auto test = [&](Index v) {
        if (mark[v] == stamp) {
          ++common;
          if (v != others[0] && v != others[1]) common += 100;
        }
      };
      test(to(ringB[k]));
      if (bBoundary && k + 1 == ringB.size()) test(from(prv(ringB[k])));
    }
    if (common != withB) {
      ++st.rejectedLink;
      return false;
    }
    // orientation of every changed triangle, exactly, in its own chart
    const Vec2 bStart = G[bk].inverse()(bLocal);
    std::vector<Vec2>& bIn = scratchUV;
    bIn.assign(n, Vec2::Zero());
    for (size_t k = 0; k < n; ++k) {
      const Index h = ringA[k], f = fc(h);
      if (to(h) == b || from(prv(h)) == b) continue;
      bIn[k] = static_cast<Index>(k) == bk ? bLocal : G[k](bStart);
      if (!properTriangle(bIn[k], uv[f][(h + 1) % 3], uv[f][(h + 2) % 3],
                          opt.minTriangleFlatness)) {
        ++st.rejectedOrientation;
        return false;
      }
    }
    // removed faces: both open edges must not be boundary at once
    for (size_t k = 0; k < n; ++k) {
      const Index h = ringA[k];
      if (to(h) != b && from(prv(h)) != b) continue;
      if (to(h) == b && opp[nxt(h)] == kInvalid && opp[prv(h)] == kInvalid) return false;
      if (from(prv(h)) == b && opp[h] == kInvalid && opp[nxt(h)] == kInvalid) return false;
    }
    // ---- execute ----
    for (size_t k = 0; k < n; ++k) {  // moved triangles
      const Index h = ringA[k], f = fc(h);
      if (to(h) == b || from(prv(h)) == b) continue;
      const Vec2 mOld = barycenter(f);
      uv[f][h % 3] = bIn[k];
      fv[f][h % 3] = b;
      moveBarycenter(f, mOld, barycenter(f));
    }
    for (size_t k = 0; k < n; ++k) {  // removed triangles: glue their two open edges
      const Index h = ringA[k], f = fc(h);
      // face (a, b, c): kept edge b->c = nxt(h), vanishing edge c->a = prv(h);
      // face (a, c, b): kept edge c->b = nxt(h), vanishing edge a->c = h
      Index e2;
      if (to(h) == b)
        e2 = prv(h);
      else if (from(prv(h)) == b)
        e2 = h;
      else
        continue;
      const Index e1 = nxt(h);
      const Index o1 = opp[e1], o2 = opp[e2];
      const char f12 = feat[e1] || feat[e2] || (o1 == kInvalid) || (o2 == kInvalid);
      if (o1 != kInvalid) {
        opp[o1] = o2;
        tr[o1] = o2 == kInvalid ? Rigid{} : tr[e2].after(tr[o1]);
        feat[o1] = f12;
      }
      if (o2 != kInvalid) {
        opp[o2] = o1;
        tr[o2] = o1 == kInvalid ? Rigid{} : tr[e1].after(tr[o2]);
        feat[o2] = f12;
      }
      alive[f] = 0;
      for (int i = 0; i < 3; ++i) opp[3 * f + i] = kInvalid;
      if (o1 != kInvalid) touchFace(fc(o1));
      if (o2 != kInvalid) touchFace(fc(o2));
    }
    vhe[a] = kInvalid;
    for (size_t k = 0; k < n; ++k)
      if (alive[fc(ringA[k])]) touchFace(fc(ringA[k]));
    ++st.collapses;
    return true;
  }
  std::vector<Vec2> scratchUV;

  // ---------------- Delaunay flip ----------------
  bool flipIfNonDelaunay(Index h) {
    const Index g = opp[h];
    if (g == kInvalid || isFeatureEdge(h) || isFeatureEdge(g)) return false;
    const Index f0 = fc(h), f1 = fc(g);
    if (f0 == f1) return false;
    const Index a = from(h), b = to(h), c = from(prv(h)), d = from(prv(g));
    if (c == d) return false;
    const Vec2 &a0 = uvAt(h), &b0 = uvAt(nxt(h)), &c0 = uvAt(prv(h));
    const Vec2 &b1 = uvAt(g), &a1 = uvAt(nxt(g)), &d1 = uvAt(prv(g));
    const double angC = cornerAngle(c0, a0, b0), angD = cornerAngle(d1, b1, a1);
    if (angC + angD <= kPi + opt.delaunayTolerance) return false;
    // c and d already adjacent?
    ++stamp;
    ring(c, ringB);
    for (Index x : ringB) mark[to(x)] = stamp;
    if (mark[d] == stamp) return false;
    const Vec2 d0 = tr[g](d1), c1 = tr[h](c0);
    if (!properTriangle(c0, a0, d0, opt.minTriangleFlatness) ||
        !properTriangle(d1, b1, c1, opt.minTriangleFlatness))
      return false;
    // save the old halfedges
    const Index hb = nxt(h), hc = prv(h), ga = nxt(g), gd = prv(g);
    const Index oHb = opp[hb], oHc = opp[hc], oGa = opp[ga], oGd = opp[gd];
    const Rigid tHb = tr[hb], tHc = tr[hc], tGa = tr[ga], tGd = tr[gd], tH = tr[h], tG = tr[g];
    const char fHb = feat[hb], fHc = feat[hc], fGa = feat[ga], fGd = feat[gd];
    const Vec2 mOld0 = barycenter(f0), mOld1 = barycenter(f1);
    // f0 = (c, a, d) in chart f0; f1 = (d, b, c) in chart f1
    fv[f0] = {c, a, d}, uv[f0] = {c0, a0, d0};
    fv[f1] = {d, b, c}, uv[f1] = {d1, b1, c1};
    auto set = [&](Index e, Index o, const Rigid& t, char fe) {
      opp[e] = o, tr[e] = t, feat[e] = fe;
    };
    set(3 * f0 + 0, oHc, tHc, fHc);
    set(3 * f0 + 1, oGa, oGa == kInvalid ? Rigid{} : tGa.after(tH), fGa);
    set(3 * f0 + 2, 3 * f1 + 2, tH, 0);
    set(3 * f1 + 0, oGd, tGd, fGd);
    set(3 * f1 + 1, oHb, oHb == kInvalid ? Rigid{} : tHb.after(tG), fHb);
    set(3 * f1 + 2, 3 * f0 + 2, tG, 0);
    if (oHc != kInvalid) opp[oHc] = 3 * f0 + 0;
    if (oGa != kInvalid) opp[oGa] = 3 * f0 + 1, tr[oGa] = tG.after(tr[oGa]);
    if (oGd != kInvalid) opp[oGd] = 3 * f1 + 0;
    if (oHb != kInvalid) opp[oHb] = 3 * f1 + 1, tr[oHb] = tH.after(tr[oHb]);
    touchFace(f0), touchFace(f1);
    moveBarycenter(f0, mOld0, barycenter(f0));
    moveBarycenter(f1, mOld1, barycenter(f1));
    ++st.flips;
    return true;
  }

  // ---------------- edge split at the midpoint ----------------
  bool split(Index h) {
    const Index g = opp[h], f0 = fc(h);
    const Index a = from(h), b = to(h), c = from(prv(h));
    const Vec2 a0 = uvAt(h), b0 = uvAt(nxt(h)), c0 = uvAt(prv(h));
    const Vec2 m0 = 0.5 * (a0 + b0);
    if (orient2d(a0, m0, c0) <= 0 || orient2d(m0, b0, c0) <= 0) return false;
    Vec2 b1, a1, d1, m1;
    Index d = kInvalid;
    if (g != kInvalid) {
      b1 = uvAt(g), a1 = uvAt(nxt(g)), d1 = uvAt(prv(g)), d = from(prv(g));
      m1 = tr[h](m0);
      if (orient2d(b1, m1, d1) <= 0 || orient2d(m1, a1, d1) <= 0) return false;
    }
    const char fe = isFeatureEdge(h);
    const Index m = newVertex(false);
    const Index hb = nxt(h), hc = prv(h);
    const Index oHb = opp[hb], oHc = opp[hc];
    const Rigid tHb = tr[hb], tHc = tr[hc], tH = tr[h];
    const char fHb = feat[hb], fHc = feat[hc];
    const Vec2 mOld0 = barycenter(f0);
    const Index f2 = newFace();
    psi[f2] = psi[f0];
    auto set = [&](Index e, Index o, const Rigid& t, char fl) {
      opp[e] = o, tr[e] = t, feat[e] = fl;
    };
    Index f1 = kInvalid, f3 = kInvalid;
    Index oGa = kInvalid, oGd = kInvalid;
    Rigid tGa, tGd, tG;
    char fGa = 0, fGd = 0;
    Vec2 mOld1;
    if (g != kInvalid) {
      f1 = fc(g);
      const Index ga = nxt(g), gd = prv(g);
      oGa = opp[ga], oGd = opp[gd], tGa = tr[ga], tGd = tr[gd], tG = tr[g], fGa = feat[ga],
      fGd = feat[gd];
      mOld1 = barycenter(f1);
      f3 = newFace();
      psi[f3] = psi[f1];
    }
    fv[f0] = {a, m, c}, uv[f0] = {a0, m0, c0};
    fv[f2] = {m, b, c}, uv[f2] = {m0, b0, c0};
    set(3 * f0 + 0, g == kInvalid ? kInvalid : 3 * f3 + 0, g == kInvalid ? Rigid{} : tH, fe);
    set(3 * f0 + 1, 3 * f2 + 2, Rigid{}, 0);
    set(3 * f0 + 2, oHc, tHc, fHc);
    set(3 * f2 + 0, g == kInvalid ? kInvalid : 3 * f1 + 0, g == kInvalid ? Rigid{} : tH, fe);
    set(3 * f2 + 1, oHb, tHb, fHb);
    set(3 * f2 + 2, 3 * f0 + 1, Rigid{}, 0);
    if (oHc != kInvalid) opp[oHc] = 3 * f0 + 2;
    if (oHb != kInvalid) opp[oHb] = 3 * f2 + 1;
    if (g != kInvalid) {
      fv[f1] = {b, m, d}, uv[f1] = {b1, m1, d1};
      fv[f3] = {m, a, d}, uv[f3] = {m1, a1, d1};
      set(3 * f1 + 0, 3 * f2 + 0, tG, fe);
      set(3 * f1 + 1, 3 * f3 + 2, Rigid{}, 0);
      set(3 * f1 + 2, oGd, tGd, fGd);
      set(3 * f3 + 0, 3 * f0 + 0, tG, fe);
      set(3 * f3 + 1, oGa, tGa, fGa);
      set(3 * f3 + 2, 3 * f1 + 1, Rigid{}, 0);
      if (oGd != kInvalid) opp[oGd] = 3 * f1 + 2;
      if (oGa != kInvalid) opp[oGa] = 3 * f3 + 1;
    }
    touchFace(f0), touchFace(f2);
    moveBarycenter(f0, mOld0, barycenter(f0));
    moveBarycenter(f2, mOld0, barycenter(f2));
    if (g != kInvalid) {
      touchFace(f1), touchFace(f3);
      moveBarycenter(f1, mOld1, barycenter(f1));
      moveBarycenter(f3, mOld1, barycenter(f3));
    }
    ++st.integerCriticalSplits;
    return true;
  }

  // ---------------- the passes ----------------
  struct Candidate {
    double length;
    Index face;
    int corner;
    bool reversed;  // collapse to(h) into from(h)
  };
  bool collapsePass() {
    std::vector<Candidate> cand;
    for (Index f = 0; f < static_cast<Index>(fv.size()); ++f) {
      if (!alive[f]) continue;
      for (int i = 0; i < 3; ++i) {
        const double len = (uv[f][(i + 1) % 3] - uv[f][i]).norm();
        const Index h = 3 * f + i;
        if (!fixed[fv[f][i]]) cand.push_back({len, f, i, false});
        if (opp[h] == kInvalid && !fixed[fv[f][(i + 1) % 3]]) cand.push_back({len, f, i, true});
      }
    }
    std::sort(cand.begin(), cand.end(), [](const Candidate& x, const Candidate& y) {
      return x.length < y.length ||
             (x.length == y.length && 3 * x.face + x.corner < 3 * y.face + y.corner);
    });
    bool any = false;
    std::vector<std::array<Index, 2>> pairs(cand.size());
    for (size_t k = 0; k < cand.size(); ++k) {
      const Index f = cand[k].face;
      pairs[k] = {fv[f][cand[k].corner], fv[f][(cand[k].corner + 1) % 3]};
    }
    for (size_t k = 0; k < cand.size(); ++k) {
      const Index f = cand[k].face;
      const int i = cand[k].corner;
      if (!alive[f] || fv[f][i] != pairs[k][0] || fv[f][(i + 1) % 3] != pairs[k][1]) continue;
      const Index a = cand[k].reversed ? pairs[k][1] : pairs[k][0],
                  b = cand[k].reversed ? pairs[k][0] : pairs[k][1];
      if (collapse(a, b)) any = true;
    }
    return any;
  }

  bool flipPass() {
    std::vector<Index> queue;
    for (Index f = 0; f < static_cast<Index>(fv.size()); ++f)
      if (alive[f])
        for (int i = 0; i < 3; ++i) queue.push_back(3 * f + i);
    bool any = false;
    size_t guard = 0, limit = 50 * queue.size() + 1000;
    while (!queue.empty() && guard++ < limit) {
      const Index h = queue.back();
      queue.pop_back();
      if (!alive[fc(h)] || opp[h] == kInvalid) continue;
      if (flipIfNonDelaunay(h)) {
        any = true;
        const Index f0 = fc(h), f1 = fc(opp[h]);
        for (int i = 0; i < 2; ++i) queue.push_back(3 * f0 + i), queue.push_back(3 * f1 + i);
      }
    }
    return any;
  }

  bool isSingular(Index v) const {
    return v < static_cast<Index>(singularFlag.size()) && singularFlag[v];
  }
  // Per vertex: 0 regular, kFeatureSingular (a feature vertex, a cone on a feature too) or
  // kConeSingular (a cone off the feature curves).
  static constexpr char kFeatureSingular = 1, kConeSingular = 2;
  std::vector<char> singularFlag;

  // Triangles of three cones off the feature curves use criticalAngleDeg; with a feature vertex
  // the paper's angle (fandisk edge-rel 0.05: with every such edge split, no valid map at any
  // scale when feature vertices count; with feature cones, 1025 instead of 468 quads).
  double criticalLimit(Index f) const {
    const bool cones = singularFlag[fv[f][0]] == kConeSingular &&
                       singularFlag[fv[f][1]] == kConeSingular &&
                       singularFlag[fv[f][2]] == kConeSingular;
    return (cones ? opt.criticalAngleDeg : opt.featureCriticalAngleDeg) * kPi / 180.0;
  }

  void splitIntegerCritical() {
    for (int pass = 0; pass < 100; ++pass) {
      std::vector<std::pair<double, Index>> crit;
      for (Index f = 0; f < static_cast<Index>(fv.size()); ++f) {
        if (!alive[f] || !isSingular(fv[f][0]) || !isSingular(fv[f][1]) || !isSingular(fv[f][2]))
          continue;
        for (int i = 0; i < 3; ++i) {  // edge i (corner i -> i+1), opposite corner i+2
          const Vec2 &p = uv[f][(i + 2) % 3], &x = uv[f][i], &y = uv[f][(i + 1) % 3];
          if (std::abs(cornerAngle(p, x, y)) >= criticalLimit(f))
            crit.push_back({(y - x).norm(), 3 * f + i});
        }
      }
      if (crit.empty()) return;
      std::sort(crit.begin(), crit.end(), [](auto& x, auto& y) { return x.first > y.first; });
      bool any = false;
      for (auto& [len, h] : crit) {
        const Index f = fc(h);
        if (!alive[f] || !isSingular(fv[f][0]) || !isSingular(fv[f][1]) || !isSingular(fv[f][2]))
          continue;
        if (std::abs(cornerAngle(uvAt(prv(h)), uvAt(h), uvAt(nxt(h)))) < criticalLimit(f)) continue;
        if (split(h)) any = true;
      }
      if (!any) return;
    }
  }
};

}  // namespace

RelaxedDomain buildRelaxedDomain(const ParamMesh& relaxed) {
  RelaxedDomain d;
  d.positions = relaxed.mesh.positions;
  d.faces = relaxed.mesh.faces;
  d.uv = relaxed.uv;
  const Connectivity conn(relaxed.mesh);
  const Index H = conn.numHalfedges();
  d.opposite.assign(H, kInvalid);
  d.transition.assign(H, Rigid{});
  for (Index h = 0; h < H; ++h) {
    const Index o = conn.opposite(h);
    d.opposite[h] = o;
    if (o == kInvalid || o < h) continue;
    // corners: h at x0, next(h) at x1; o at x1, next(o) at x0
    const Vec2 dh = d.uv[Connectivity::next(h)] - d.uv[h],
               dO = d.uv[o] - d.uv[Connectivity::next(o)];
    int best = 0;
    double bestErr = 1e300;
    for (int r = 0; r < 4; ++r) {
      const double e = (dO - rot90(dh, r)).squaredNorm();
      if (e < bestErr) bestErr = e, best = r;
    }
    Rigid t;
    t.r = best;
    const Vec2 t0 = d.uv[Connectivity::next(o)] - rot90(d.uv[h], best);
    const Vec2 t1 = d.uv[o] - rot90(d.uv[Connectivity::next(h)], best);
    t.t = t0 == t1 ? t0 : Vec2(0.5 * (t0 + t1));
    d.transition[h] = t;
    d.transition[o] = t.inverse();
  }
  return d;
}

DecimatedMap decimate(const ParamMesh& relaxed, const std::vector<Index>& cones,
                      const std::vector<Index>& featureVertices,
                      const std::vector<std::array<Index, 2>>& featureEdges,
                      const DecimateOptions& options) {
  Lap lap;
  DecimatedMap out;
  out.relaxed = buildRelaxedDomain(relaxed);
  const RelaxedDomain& rel = out.relaxed;
  DecimateStats& st = out.stats;
  const Index V = relaxed.mesh.numVertices(), F = relaxed.mesh.numFaces();
  st.relaxedVertices = V, st.relaxedFaces = F;
  Work w(rel, options, st);
  w.fv = rel.faces;
  w.uv.resize(F);
  w.opp = rel.opposite;
  w.tr = rel.transition;
  w.feat.assign(3 * F, 0);
  w.alive.assign(F, 1);
  w.psi.resize(F);
  for (Index f = 0; f < F; ++f) {
    for (int i = 0; i < 3; ++i) w.uv[f][i] = rel.uv[3 * f + i];
    w.psi[f] = {f, Rigid{}};
  }
  w.vhe.assign(V, kInvalid);
  w.fixed.assign(V, 0);
  w.mark.assign(V, 0);
  w.singularFlag.assign(V, 0);
  std::vector<char> isCone(V, 0), isFeature(V, 0);
  for (Index v : cones) w.fixed[v] = 1, isCone[v] = 1, w.singularFlag[v] = Work::kConeSingular;
  for (Index v : featureVertices) {
    w.fixed[v] = 1, isFeature[v] = 1;
    if (options.featureVerticesSingular) w.singularFlag[v] = Work::kFeatureSingular;
  }
  for (Index f = 0; f < F; ++f) w.touchFace(f);
  {  // feature halfedges from the vertex pairs
    std::vector<std::vector<std::pair<Index, Index>>> out1(V);  // per vertex: (to, halfedge)
    for (Index h = 0; h < 3 * F; ++h) out1[w.from(h)].push_back({w.to(h), h});
    auto mark = [&](Index x, Index y) {
      for (auto& [t, h] : out1[x])
        if (t == y) w.feat[h] = 1;
    };
    for (const auto& e : featureEdges) mark(e[0], e[1]), mark(e[1], e[0]);
    std::vector<char> curve(V, 0);
    for (Index h = 0; h < 3 * F; ++h)
      if (w.isFeatureEdge(h)) curve[w.from(h)] = curve[w.to(h)] = 1;
    for (Index v = 0; v < V; ++v) st.curveVertices += curve[v] && !w.fixed[v];
    if (!options.collapseAlongFeatures)
      for (Index v = 0; v < V; ++v)
        if (curve[v]) w.fixed[v] = 1;
  }
  for (Index v = 0; v < V; ++v)
    st.cones += isCone[v], st.featureVertices += isFeature[v] && !isCone[v];
  for (Index v = 0; v < V; ++v)
    if (w.vhe[v] == kInvalid) w.fixed[v] = 1;  // unreferenced
  for (Index f = 0; f < F; ++f)
    st.relaxedArea += 0.5 * ((w.uv[f][1] - w.uv[f][0]).x() * (w.uv[f][2] - w.uv[f][0]).y() -
                             (w.uv[f][1] - w.uv[f][0]).y() * (w.uv[f][2] - w.uv[f][0]).x());
  lap(st.seconds.setup);
  if (options.collapses) {
    for (int round = 0; round < options.maxRounds; ++round) {
      ++st.rounds;
      bool changed = false;
      while (w.collapsePass()) changed = true;
      lap(st.seconds.collapses);
      if (options.delaunayFlips && w.flipPass()) changed = true;
      lap(st.seconds.flips);
      if (!changed) break;
    }
  }
  if (options.splitIntegerCritical) w.splitIntegerCritical();
  lap(st.seconds.splits);

  // ---- compact into the result ----
  const Index Vall = static_cast<Index>(w.vhe.size());
  std::vector<Index> newIndex(Vall, kInvalid);
  out.minusVertex.assign(V, kInvalid);
  for (Index v = 0; v < Vall; ++v) {
    if (w.vhe[v] == kInvalid) continue;
    newIndex[v] = static_cast<Index>(out.inputVertex.size());
    out.inputVertex.push_back(v < V ? v : kInvalid);
    if (v < V) out.minusVertex[v] = newIndex[v];
    out.cone.push_back(v < V && isCone[v]);
    out.feature.push_back(v < V && isFeature[v]);
    out.singular.push_back(v < V && w.singularFlag[v]);
  }
  std::vector<Index> newFace(w.fv.size(), kInvalid);
  Index nf = 0;
  for (size_t f = 0; f < w.fv.size(); ++f)
    if (w.alive[f]) newFace[f] = nf++;
  out.mesh.mesh.faces.resize(nf);
  out.mesh.uv.resize(3 * nf);
  out.opposite.assign(3 * nf, kInvalid);
  out.transition.assign(3 * nf, Rigid{});
  out.featureHalfedge.assign(3 * nf, 0);
  out.chart.resize(nf);
  for (size_t f = 0; f < w.fv.size(); ++f) {
    if (!w.alive[f]) continue;
    const Index g = newFace[f];
    out.chart[g] = w.psi[f];
    for (int i = 0; i < 3; ++i) {
      const Index h = 3 * static_cast<Index>(f) + i;
      out.mesh.mesh.faces[g][i] = newIndex[w.fv[f][i]];
      out.mesh.uv[3 * g + i] = w.uv[f][i];
      out.featureHalfedge[3 * g + i] = w.isFeatureEdge(h);
      if (w.opp[h] != kInvalid) {
        out.opposite[3 * g + i] = 3 * newFace[fc(w.opp[h])] + w.opp[h] % 3;
        out.transition[3 * g + i] = w.tr[h];
      }
    }
  }
  out.mesh.mesh.positions.resize(out.inputVertex.size());
  for (size_t v = 0; v < out.inputVertex.size(); ++v)
    if (out.inputVertex[v] != kInvalid)
      out.mesh.mesh.positions[v] = rel.positions[out.inputVertex[v]];
  // split vertices: their position on the input surface through the map back
  for (Index f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i) {
      const Index v = out.mesh.mesh.faces[f][i];
      if (out.inputVertex[v] != kInvalid) continue;
      Vec3 bary = Vec3::Zero();
      bary[i] = 1;
      const RelaxedPoint p = locateOnInput(out, f, bary);
      out.mesh.mesh.positions[v] = p.position;
    }
  for (Index f = 0; f < nf; ++f) {
    const Vec2 &p = out.mesh.uv[3 * f], &q = out.mesh.uv[3 * f + 1], &r = out.mesh.uv[3 * f + 2];
    st.decimatedArea += 0.5 * ((q - p).x() * (r - p).y() - (q - p).y() * (r - p).x());
    if (orient2d(p, q, r) <= 0) ++st.flippedOrDegenerate;
  }
  lap(st.seconds.output);
  return out;
}

DecimatedMap decimate(const param::RelaxedMap& relaxed, const Connectivity& conn,
                      const field::FeatureGraph& features,
                      const field::Singularities& singularities, const DecimateOptions& options) {
  std::vector<Index> cones, fvs = singularities.featureVertices;
  for (const auto& c : singularities.cones) cones.push_back(c.vertex);
  std::vector<std::array<Index, 2>> edges;
  for (Index e : features.edges) {
    const Index h = conn.edgeHalfedge(e);
    edges.push_back({conn.from(h), conn.to(h)});
  }
  return decimate(relaxed.map, cones, fvs, edges, options);
}

}  // namespace rmiq::decimate
