// SPDX-License-Identifier: MIT
#include "verify/bvh.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <thread>

#include "mesh/two_threads.h"

namespace rmiq::verify {
namespace {

// Trees of at least this many triangles build their two halves on two threads.
constexpr Index kParallelBuild = 100000;

double boxDistanceSquared(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).squaredNorm();
}

}  // namespace

Vec3 closestPointOnTriangle(const Vec3& p, const Triangle3& t) {
  const Vec3 &a = t.a, &b = t.b, &c = t.c;
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double den = d1 - d3;
    return den > 0 ? Vec3(a + (d1 / den) * ab) : a;
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double den = d2 - d6;
    return den > 0 ? Vec3(a + (d2 / den) * ac) : a;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double den = (d4 - d3) + (d5 - d6);
    return den > 0 ? Vec3(b + ((d4 - d3) / den) * (c - b)) : b;
  }
  const double sum = va + vb + vc;
  if (!(sum > 0)) {  // degenerate triangle: nearest of its three edges
    Vec3 best = a;
    double bestD = (p - a).squaredNorm();
    const Vec3* v[3] = {&a, &b, &c};
    for (int i = 0; i < 3; ++i) {
      const Vec3 &s = *v[i], &e = *v[(i + 1) % 3];
      const Vec3 d = e - s;
      const double len2 = d.squaredNorm();
      const double u = len2 > 0 ? std::clamp((p - s).dot(d) / len2, 0.0, 1.0) : 0.0;
      const Vec3 q = s + u * d;
      if ((p - q).squaredNorm() < bestD) bestD = (p - q).squaredNorm(), best = q;
    }
    return best;
  }
  const double v = vb / sum, w = vc / sum;
  return a + v * ab + w * ac;
}

TriangleBvh::TriangleBvh(std::vector<Triangle3> triangles) : triangles_(std::move(triangles)) {
  order_.resize(triangles_.size());
  std::iota(order_.begin(), order_.end(), 0);
  // Leaves hold 2-4 triangles (a range of 5-8 is split in halves), so at most n/2
  // leaves and n nodes.
  nodes_.reserve(triangles_.size() + 1);
  centroid_.resize(triangles_.size()), lo_.resize(triangles_.size()), hi_.resize(triangles_.size());
  for (size_t i = 0; i < triangles_.size(); ++i) {
    const Triangle3& t = triangles_[i];
    centroid_[i] = (t.a + t.b + t.c) / 3.0;
    lo_[i] = t.a.cwiseMin(t.b).cwiseMin(t.c);
    hi_[i] = t.a.cwiseMax(t.b).cwiseMax(t.c);
  }
  if (!triangles_.empty()) build(0, size(), nodes_, 0);
  centroid_ = {}, lo_ = {}, hi_ = {};
}

Index TriangleBvh::build(Index begin, Index end, std::vector<Node>& nodes, int depth) {
  const Index id = static_cast<Index>(nodes.size());
  nodes.emplace_back();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  Vec3 clo = lo, chi = hi;
  for (Index i = begin; i < end; ++i) {
    const Index k = order_[i];
    lo = lo.cwiseMin(lo_[k]), hi = hi.cwiseMax(hi_[k]);
    clo = clo.cwiseMin(centroid_[k]), chi = chi.cwiseMax(centroid_[k]);
  }
  nodes[id].lo = lo, nodes[id].hi = hi;
  if (end - begin <= 4) {
    nodes[id].begin = begin, nodes[id].end = end;
    return id;
  }
  int axis;
  (chi - clo).maxCoeff(&axis);
  const Index mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](Index x, Index y) { return centroid_[x][axis] < centroid_[y][axis]; });
  // The root's right half of a large tree on a second thread, into its own nodes appended
  // after the left half's: the same array as one thread builds (the halves touch disjoint
  // ranges of order_).
  if (depth == 0 && end - begin >= kParallelBuild && std::thread::hardware_concurrency() > 1) {
    std::vector<Node> right;
    Index l = 0;
    onTwoThreads([&] { l = build(begin, mid, nodes, depth + 1); },
                 [&] {
                   right.reserve(static_cast<size_t>(end - mid) + 1);
                   build(mid, end, right, depth + 1);
                 });
    const Index offset = static_cast<Index>(nodes.size());
    for (Node& n : right)
      if (n.left != kInvalid) n.left += offset, n.right += offset;
    nodes.insert(nodes.end(), right.begin(), right.end());
    nodes[id].left = l, nodes[id].right = offset;
    return id;
  }
  const Index l = build(begin, mid, nodes, depth + 1);
  const Index r = build(mid, end, nodes, depth + 1);
  nodes[id].left = l, nodes[id].right = r;
  return id;
}

ClosestHit TriangleBvh::closest(const Vec3& p) const {
  return closest(p, kInvalid);
}

ClosestHit TriangleBvh::hintHit(const Vec3& p, Index hint) const {
  ClosestHit best{std::numeric_limits<double>::infinity(), kInvalid, p};
  if (hint < 0 || hint >= size()) return best;
  const Vec3 q = closestPointOnTriangle(p, triangles_[hint]);
  return {(q - p).squaredNorm(), hint, q};
}

template <class Skip, class Visit>
void TriangleBvh::nearestFirst(const Vec3& p, Skip&& skip, Visit&& visit) const {
  if (nodes_.empty()) return;
  Index stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top) {
    const Node& n = nodes_[stack[--top]];
    if (skip(boxDistanceSquared(p, n.lo, n.hi))) continue;
    if (n.left == kInvalid) {
      for (Index i = n.begin; i < n.end; ++i) visit(i, n.begin);
      continue;
    }
    const double dl = boxDistanceSquared(p, nodes_[n.left].lo, nodes_[n.left].hi);
    const double dr = boxDistanceSquared(p, nodes_[n.right].lo, nodes_[n.right].hi);
    // Visit the nearer child first (pushed last).
    if (dl < dr)
      stack[top++] = n.right, stack[top++] = n.left;
    else
      stack[top++] = n.left, stack[top++] = n.right;
  }
}

ClosestHit TriangleBvh::closest(const Vec3& p, Index hint) const {
  ClosestHit best = hintHit(p, hint);
  nearestFirst(
      p, [&](double box) { return box >= best.distanceSquared; },
      [&](Index i, Index) {
        const Vec3 q = closestPointOnTriangle(p, triangles_[order_[i]]);
        const double d = (q - p).squaredNorm();
        if (d < best.distanceSquared) best = {d, order_[i], q};
      });
  return best;
}

ClosestHit TriangleBvh::closestAndTies(const Vec3& p, double relTol, double absTol,
                                       std::vector<Index>& ties, Index hint) const {
  ties.clear();
  ClosestHit best = hintHit(p, hint);
  auto tol = [&] { return best.distanceSquared * (1 + relTol) + absTol; };
  // Candidates within the bound at their visit: the bound only shrinks, so the final ties are
  // among them, and a box pruned against it holds none.
  struct Candidate {
    Index leafBegin, position;
    double d;
  };
  std::vector<Candidate> seen;
  nearestFirst(
      p, [&](double box) { return box > tol(); },
      [&](Index i, Index leafBegin) {
        const Vec3 q = closestPointOnTriangle(p, triangles_[order_[i]]);
        const double d = (q - p).squaredNorm();
        if (d < best.distanceSquared) best = {d, order_[i], q};
        if (d <= tol()) seen.push_back({leafBegin, i, d});
      });
  // (A hint within the final bound is listed through its own leaf: no box on its path is ever
  // farther than the bound.)
  // within() walks the right child first and a leaf in order: leaves by descending range.
  const double limit = tol();
  std::sort(seen.begin(), seen.end(), [](const Candidate& a, const Candidate& b) {
    return a.leafBegin != b.leafBegin ? a.leafBegin > b.leafBegin : a.position < b.position;
  });
  for (const Candidate& c : seen)
    if (c.d <= limit) ties.push_back(order_[c.position]);
  return best;
}

void TriangleBvh::within(const Vec3& p, double maxDistanceSquared, std::vector<Index>& out) const {
  out.clear();
  if (nodes_.empty()) return;
  Index stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top) {
    const Node& n = nodes_[stack[--top]];
    if (boxDistanceSquared(p, n.lo, n.hi) > maxDistanceSquared) continue;
    if (n.left == kInvalid) {
      for (Index i = n.begin; i < n.end; ++i)
        if ((closestPointOnTriangle(p, triangles_[order_[i]]) - p).squaredNorm() <=
            maxDistanceSquared)
          out.push_back(order_[i]);
      continue;
    }
    stack[top++] = n.left, stack[top++] = n.right;
  }
}

}  // namespace rmiq::verify
