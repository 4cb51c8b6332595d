// SPDX-License-Identifier: MIT
// Close cone pairs by straight unfolding (paper Sec. 3.3); the method is described in
// separators.h.
#include "separate/separators.h"

#include <algorithm>
#include <deque>
#include <map>
#include <string>

#include "mesh/error.h"

namespace rmiq::separate {
namespace {

using decimate::Rigid;

double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}
Index next(Index c) {
  return c % 3 == 2 ? c - 2 : c + 1;
}  // corner or halfedge of the same face
Index prev(Index c) {
  return c % 3 == 0 ? c + 2 : c - 1;
}

// The straight segment p + s u, 0 <= s <= length (u a unit vector), in the chart of the start face.
struct Ray {
  Vec2 p, u;
  double length = 0, eps = 0;
  double lateral(const Vec2& x) const { return cross(u, x - p); }  // > 0: left of the ray
  double along(const Vec2& x) const { return u.dot(x - p); }
};

enum class Wedge { Outside, Inside, AlongFirst, AlongSecond };

// Where the ray, at the apex x of a corner with next corner a and previous corner b (all
// unfolded), continues: along the edge x->a, along x->b, strictly inside the corner angle (the
// corner must be positively oriented), or not in this corner.
Wedge classify(const Ray& ray, const Vec2& x, const Vec2& a, const Vec2& b) {
  const double la = ray.lateral(a), lb = ray.lateral(b);
  const double sa = ray.u.dot(a - x), sb = ray.u.dot(b - x);
  const bool onA = std::abs(la) <= ray.eps && sa > ray.eps;
  const bool onB = std::abs(lb) <= ray.eps && sb > ray.eps;
  if (onA && onB) return sa <= sb ? Wedge::AlongFirst : Wedge::AlongSecond;
  if (onA) return Wedge::AlongFirst;
  if (onB) return Wedge::AlongSecond;
  if (la < -ray.eps && lb > ray.eps && cross(a - x, b - x) > 0) return Wedge::Inside;
  return Wedge::Outside;
}

double segmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double dd = d.squaredNorm();
  double s = dd > 0 ? (p - a).dot(d) / dd : 0.0;
  s = std::clamp(s, 0.0, 1.0);  // NaN stays NaN and the caller's comparison fails
  return (a + s * d - p).norm();
}

enum class Outcome { Arrived, Cone, Boundary, Other, Continue };

struct WalkResult {
  Outcome outcome = Outcome::Other;
  Index endCorner = kInvalid;
  Rigid toStart;  // chart(face of endCorner) -> chart(start face)
  std::vector<Index> crossed;
};

struct Context {
  const SeamlessMesh& m;
  std::vector<Index> valence;  // corners per vertex
  double eps = 0;
  Index maxSteps = 0;

  Vec2 at(const Rigid& toStart, Index corner) const { return toStart(m.uv[corner]); }
  Wedge wedge(const Ray& ray, Index corner, const Rigid& toStart) const {
    return classify(ray, at(toStart, corner), at(toStart, next(corner)), at(toStart, prev(corner)));
  }
  bool isCone(Index v) const { return m.cone[v] != 0; }
};

// At a regular vertex (corner `corner`, unfolded by `toStart`): rotates through the ring until a
// face holds the ray's direction. Updates corner, toStart and crossed on success.
bool rotateInRing(const Context& ctx, const Ray& ray, Index& corner, Rigid& toStart,
                  std::vector<Index>& crossed, Wedge& w) {
  w = ctx.wedge(ray, corner, toStart);
  if (w != Wedge::Outside) return true;
  const Index v = ctx.m.faces[corner / 3][corner % 3];
  const Index cap = ctx.valence[v] + 1;
  for (int dir = 0; dir < 2; ++dir) {  // counter-clockwise, then clockwise
    Index c = corner;
    Rigid toS = toStart;
    std::vector<Index> path;
    for (Index step = 0; step < cap; ++step) {
      // ccw: across the edge prev(c) -> c; cw: across the edge c -> next(c).
      const Index h = dir == 0 ? prev(c) : c;
      const Index o = ctx.m.opposite[h];
      if (o == kInvalid) break;
      path.push_back(h);
      toS = toS.after(ctx.m.transition[h].inverse());
      c = dir == 0 ? o : next(o);
      if (ctx.m.faces[c / 3][c % 3] != v || c == corner) break;
      w = ctx.wedge(ray, c, toS);
      if (w != Wedge::Outside) {
        corner = c;
        toStart = toS;
        crossed.insert(crossed.end(), path.begin(), path.end());
        return true;
      }
    }
  }
  return false;
}

// The straight walk from the start corner (at ray.p) to the cone `target` expected at `q`.
WalkResult walk(const Context& ctx, Index startCorner, const Ray& ray, Index target,
                const Vec2& q) {
  const SeamlessMesh& m = ctx.m;
  WalkResult res;
  Rigid toStart;
  Index corner = startCorner;  // at a vertex: the corner there; in a face: the entry halfedge
  bool atVertex = true;
  double t = 0;
  const double eps = ray.eps, L = ray.length;
  auto done = [&](Outcome o) {
    res.outcome = o;
    return res;
  };
  // Leaves the current face through halfedge h (from a to b, neither on the ray).
  auto crossEdge = [&](Index h) -> Outcome {
    const Vec2 a = ctx.at(toStart, h), b = ctx.at(toStart, next(h));
    const double la = ray.lateral(a), lb = ray.lateral(b);
    if (!((la < 0 && lb > 0) || (la > 0 && lb < 0))) return Outcome::Other;
    const double denom = cross(ray.u, b - a);
    if (!(std::abs(denom) > 0)) return Outcome::Other;
    const double s = cross(a - ray.p, b - a) / denom;
    if (!(s >= t - eps) || !(s < L - eps))
      return Outcome::Other;  // behind, or target not at a vertex
    const Index o = m.opposite[h];
    if (o == kInvalid) return Outcome::Boundary;
    res.crossed.push_back(h);
    toStart = toStart.after(m.transition[h].inverse());
    corner = o;
    atVertex = false;
    t = std::max(t, s);
    return Outcome::Continue;
  };
  for (Index step = 0; step < ctx.maxSteps; ++step) {
    if (atVertex) {
      Wedge w;
      if (step == 0) {
        w = ctx.wedge(ray, corner, toStart);
      } else {
        const Index v = m.faces[corner / 3][corner % 3];
        const Vec2 x = ctx.at(toStart, corner);
        if (ctx.isCone(v)) {
          if (v != target || !((x - q).norm() <= eps)) return done(Outcome::Cone);
          res.endCorner = corner;
          res.toStart = toStart;
          return done(Outcome::Arrived);
        }
        if ((x - q).norm() <= eps) return done(Outcome::Other);
        if (!rotateInRing(ctx, ray, corner, toStart, res.crossed, w))
          return done(Outcome::Boundary);
      }
      if (w == Wedge::Outside) return done(Outcome::Other);
      if (w == Wedge::AlongFirst || w == Wedge::AlongSecond) {
        const Index c = w == Wedge::AlongFirst ? next(corner) : prev(corner);
        const double s = ray.along(ctx.at(toStart, c));
        if (!(s <= L + eps) || !(s > t)) return done(Outcome::Other);
        corner = c;
        t = s;
        continue;
      }
      const Outcome o = crossEdge(next(corner));  // the edge opposite the corner
      if (o != Outcome::Continue) return done(o);
    } else {
      // Entered through halfedge `corner` (from corner i to i+1; i left, i+1 right of the ray).
      const Index w = prev(corner);
      const Vec2 x = ctx.at(toStart, w);
      if (std::abs(ray.lateral(x)) <= eps) {
        const double s = ray.along(x);
        if (!(s <= L + eps) || !(s >= t - eps)) return done(Outcome::Other);
        corner = w;
        atVertex = true;
        t = std::max(t, s);
        continue;
      }
      const Outcome o = crossEdge(ray.lateral(x) > 0 ? next(corner) : w);
      if (o != Outcome::Continue) return done(o);
    }
  }
  return done(Outcome::Other);
}

// One end of a path: the corner it leaves and its unit direction in that face's chart, made
// canonical like the start corners (a direction along the second edge of a corner belongs to
// the next face counter-clockwise, if there is one).
struct End {
  Index corner = kInvalid;
  Vec2 dir = Vec2::Zero();
};

End canonicalEnd(const Context& ctx, Index corner, const Vec2& dir) {
  Ray ray{ctx.m.uv[corner], dir, 1.0, ctx.eps};
  const Rigid id;
  if (ctx.wedge(ray, corner, id) == Wedge::AlongSecond) {
    const Index h = prev(corner);
    const Index o = ctx.m.opposite[h];
    if (o != kInvalid) return {o, decimate::rot90(dir, ctx.m.transition[h].r)};
  }
  return {corner, dir};
}

bool sameEnd(const End& a, const End& b) {
  return a.corner == b.corner && (a.dir - b.dir).norm() <= 1e-6;
}

struct Found {
  ConePath path;
  End start, end;
};

void checkInput(const SeamlessMesh& m) {
  const size_t nf = m.faces.size();
  auto fail = [](const std::string& what) {
    throw Error(ErrorCode::Mismatch, "separate: " + what);
  };
  if (m.uv.size() != 3 * nf) fail("uv needs one point per corner");
  if (m.opposite.size() != 3 * nf) fail("opposite needs one entry per halfedge");
  if (m.transition.size() != 3 * nf) fail("transition needs one entry per halfedge");
  const Index nv = static_cast<Index>(m.cone.size());
  for (const auto& f : m.faces)
    for (Index v : f)
      if (v < 0 || v >= nv) fail("face vertex " + std::to_string(v) + " has no cone flag");
  for (Index o : m.opposite)
    if (o != kInvalid && (o < 0 || static_cast<size_t>(o) >= 3 * nf))
      fail("opposite halfedge " + std::to_string(o) + " out of range");
}

}  // namespace

std::vector<ConePath> closeConePairs(const SeamlessMesh& mesh, const SeparatorOptions& options) {
  return closeConePairs(mesh, options, nullptr);
}

std::vector<ConePath> closeConePairs(const SeamlessMesh& mesh, const SeparatorOptions& options,
                                     SeparatorStats* statsOut) {
  checkInput(mesh);
  SeparatorStats stats;
  std::vector<Found> found;
  std::map<std::pair<Index, Index>, std::vector<size_t>> byPair;  // unordered cone pair -> found
  const Index nf = static_cast<Index>(mesh.faces.size());
  const Index nv = static_cast<Index>(mesh.cone.size());
  const double radius = options.radius;

  Context ctx{mesh, std::vector<Index>(nv, 0), 0.0, 0};
  std::vector<std::vector<Index>> cornersOf(nv);
  for (Index c = 0; c < 3 * nf; ++c) {
    const Index v = mesh.faces[c / 3][c % 3];
    ++ctx.valence[v];
    cornersOf[v].push_back(c);
  }
  for (Index v = 0; v < nv; ++v) stats.cones += mesh.cone[v] != 0;
  double maxAbs = 0;
  for (const Vec2& x : mesh.uv)
    if (std::isfinite(x.x()) && std::isfinite(x.y()))
      maxAbs = std::max(maxAbs, x.cwiseAbs().maxCoeff());
  const bool usable = std::isfinite(radius) && radius > 0 && options.maxFaceVisits > 0 &&
                      std::isfinite(options.tolerance) && options.tolerance >= 0;
  if (usable) {
    ctx.eps = options.tolerance * (1 + maxAbs + radius);
    ctx.maxSteps = std::max<Index>(64, options.maxFaceVisits);
  }

  for (Index a = 0; a < nv && usable; ++a) {
    if (!mesh.cone[a]) continue;
    Index budget = options.maxFaceVisits;
    bool exhausted = false;
    for (Index c : cornersOf[a]) {
      const Index f = c / 3;
      const Vec2 p = mesh.uv[c], ea = mesh.uv[next(c)] - p, eb = mesh.uv[prev(c)] - p;
      const bool hasCcwNeighbour = mesh.opposite[prev(c)] != kInvalid;
      const bool convex = cross(ea, eb) > 0 && ea.norm() > ctx.eps && eb.norm() > ctx.eps;
      const Vec2 na = convex ? Vec2(ea.normalized()) : Vec2::Zero();
      const Vec2 nb = convex ? Vec2(eb.normalized()) : Vec2::Zero();
      // Conservative: a segment entirely on the outer side of one of the two corner edges.
      auto outsideCorner = [&](const Vec2& x, const Vec2& y) {
        if (!convex) return false;
        const bool outA = cross(na, x - p) < -ctx.eps && cross(na, y - p) < -ctx.eps;
        const bool outB = cross(nb, x - p) > ctx.eps && cross(nb, y - p) > ctx.eps;
        return outA || outB;
      };
      struct Candidate {
        Index b;
        Vec2 q;
      };
      std::vector<Candidate> candidates;
      // A face copy is unfolded with the window of directions from p through which it is
      // seen (lo to hi counter-clockwise, less than pi apart): a straight path from p only
      // continues through the part of an edge inside the window. Windows only shrink, so the
      // unfolding cannot wind around another cone: without them, two cones close to each other
      // generate copies translated by their small distance, without end (botijo at a coarse
      // size: 20000 copies per cone of a 268-face mesh).
      struct Unfolded {
        Index face;
        Rigid toStart;
        Vec2 lo, hi;
      };
      if (!convex) continue;  // a degenerate corner: no straight path leaves a into f
      std::deque<Unfolded> queue;
      queue.push_back({f, Rigid{}, ea, eb});
      while (!queue.empty()) {
        if (budget <= 0) {
          exhausted = true;
          break;
        }
        --budget;
        ++stats.facesUnfolded;
        const Unfolded u = queue.front();
        queue.pop_front();
        const Index g = u.face;
        const Rigid& toStart = u.toStart;
        // A direction d is in the window [lo, hi] (inclusive up to the tolerance).
        auto inWindow = [&](const Vec2& d) {
          return cross(u.lo, d) >= -ctx.eps * d.norm() && cross(d, u.hi) >= -ctx.eps * d.norm();
        };
        const std::array<Vec2, 3> P = {toStart(mesh.uv[3 * g]), toStart(mesh.uv[3 * g + 1]),
                                       toStart(mesh.uv[3 * g + 2])};
        for (int i = 0; i < 3; ++i) {
          const Index b = mesh.faces[g][i];
          if (!mesh.cone[b]) continue;
          const Vec2 d = P[i] - p;
          const double len = d.norm();
          if (!(len > ctx.eps) || !(len < radius)) continue;
          const Ray ray{p, d / len, len, ctx.eps};
          const Wedge w = classify(ray, p, mesh.uv[next(c)], mesh.uv[prev(c)]);
          if (w == Wedge::Outside || (w == Wedge::AlongSecond && hasCcwNeighbour)) continue;
          if (!inWindow(d)) continue;
          bool known = false;
          for (const Candidate& k : candidates) known |= k.b == b && (k.q - P[i]).norm() <= ctx.eps;
          if (!known) candidates.push_back({b, P[i]});
        }
        for (int i = 0; i < 3; ++i) {
          const Index h = 3 * g + i;
          const Index o = mesh.opposite[h];
          if (o == kInvalid) continue;
          const Vec2 &x = P[i], &y = P[(i + 1) % 3];
          if (!(segmentDistance(p, x, y) < radius) || outsideCorner(x, y)) continue;
          // p sees the edge x -> y from inside the face: x - p is its clockwise end.
          const Vec2 dx = x - p, dy = y - p;
          if (!(cross(dx, dy) > ctx.eps * (dx.norm() + dy.norm()))) continue;  // p on its line
          const Vec2 lo = cross(u.lo, dx) > 0 ? dx : u.lo;
          const Vec2 hi = cross(dy, u.hi) > 0 ? dy : u.hi;
          if (cross(lo, hi) < -ctx.eps * (lo.norm() + hi.norm())) continue;  // not seen
          queue.push_back({o / 3, toStart.after(mesh.transition[h].inverse()), lo, hi});
        }
      }

      for (const Candidate& k : candidates) {
        ++stats.candidates;
        const Vec2 d = k.q - p;
        const Ray ray{p, d.normalized(), d.norm(), ctx.eps};
        WalkResult wr = walk(ctx, c, ray, k.b, k.q);
        switch (wr.outcome) {
          case Outcome::Cone:
            ++stats.rejectedCone;
            continue;
          case Outcome::Boundary:
            ++stats.rejectedBoundary;
            continue;
          case Outcome::Other:
          case Outcome::Continue:
            ++stats.rejectedOther;
            continue;
          case Outcome::Arrived:
            break;
        }
        Found fd;
        fd.path.coneA = a;
        fd.path.coneB = k.b;
        fd.path.startCorner = c;
        fd.path.endCorner = wr.endCorner;
        fd.path.crossed = std::move(wr.crossed);
        fd.path.delta = wr.toStart(mesh.uv[wr.endCorner]) - p;
        fd.path.length = fd.path.delta.norm();
        if (!(fd.path.length < radius)) {
          ++stats.rejectedOther;
          continue;
        }
        fd.start = {c, ray.u};
        // The arrival direction reversed, in the chart of the end face.
        const Vec2 back = decimate::rot90(-ray.u, (4 - wr.toStart.r) & 3);
        fd.end = canonicalEnd(ctx, wr.endCorner, back);
        bool duplicate = false;
        auto& samePair = byPair[std::minmax(a, k.b)];
        for (size_t i : samePair) {
          const Found& e = found[i];
          if (std::abs(e.path.length - fd.path.length) > 1e3 * ctx.eps) continue;
          if ((sameEnd(e.start, fd.end) && sameEnd(e.end, fd.start)) ||
              sameEnd(e.start, fd.start)) {
            duplicate = true;
            break;
          }
        }
        if (duplicate) {
          ++stats.duplicates;
          continue;
        }
        samePair.push_back(found.size());
        found.push_back(std::move(fd));
      }
    }
    stats.budgetExhausted += exhausted;
  }

  std::vector<ConePath> paths;
  paths.reserve(found.size());
  for (Found& fd : found) paths.push_back(std::move(fd.path));
  stats.paths = static_cast<Index>(paths.size());
  if (statsOut) *statsOut = stats;
  return paths;
}

}  // namespace rmiq::separate
