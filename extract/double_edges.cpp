// SPDX-License-Identifier: MIT
#include "extract/double_edges.h"

#include <algorithm>
#include <cstdint>
#include <utility>

#include "mesh/union_find.h"

namespace rmiq::extract {
namespace {

std::uint64_t pairKey(Index a, Index b) {
  if (b < a) std::swap(a, b);
  return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

int cornerOf(const std::array<Index, 4>& q, Index v) {
  for (int i = 0; i < 4; ++i)
    if (q[i] == v) return i;
  return -1;
}

// The quads around each vertex (quad indices, CSR).
class Fans {
 public:
  explicit Fans(const std::vector<std::array<Index, 4>>& quads) : quads_(quads) {
    Index n = 0;
    for (const auto& q : quads)
      for (Index v : q) n = std::max(n, v + 1);
    start_.assign(size_t(n) + 1, 0);
    for (const auto& q : quads)
      for (Index v : q) ++start_[v + 1];
    for (size_t i = 1; i < start_.size(); ++i) start_[i] += start_[i - 1];
    quad_.resize(start_.back());
    std::vector<Index> fill(start_.begin(), start_.end() - 1);
    for (Index f = 0; f < Index(quads.size()); ++f)
      for (Index v : quads[f]) quad_[fill[v]++] = f;
  }

  // From quad `from` at vertex v, the fan is followed across each quad's edge v -> next
  // until a quad whose next vertex at v is `stop`; that quad, or kInvalid when the fan ends
  // (boundary) or continues ambiguously (another doubled pair at v) first.
  Index walk(Index v, Index from, Index stop) const {
    Index q = from;
    for (Index steps = start_[v]; steps <= start_[v + 1]; ++steps) {
      const Index next = quads_[q][(cornerOf(quads_[q], v) + 1) & 3];
      if (next == stop) return q;
      Index successor = kInvalid;
      int count = 0;
      for (Index i = start_[v]; i < start_[v + 1]; ++i) {
        const auto& o = quads_[quad_[i]];
        if (o[(cornerOf(o, v) + 3) & 3] == next) successor = quad_[i], ++count;
      }
      if (count != 1) return kInvalid;
      q = successor;
    }
    return kInvalid;
  }

 private:
  const std::vector<std::array<Index, 4>>& quads_;
  std::vector<Index> start_, quad_;
};

// A vertex pair {a, b} with two edges: A = the quads with a -> b, B = those with b -> a.
struct DoubledPair {
  Index a, b;
  std::array<Index, 2> A, B;
  std::array<Index, 2> sideA, sideB;  // their sides (4 q + k) on the pair
};

// Which quad of B shares an edge with A[0]: 0 or 1, -1 when undecided. In the one cycle
// of quads around a, the fan from B[0] reaches an A quad first, and that one is followed
// by B[1]; around b, the fan from A[0] reaches a B quad, followed by A[1].
int partnerOfA0(const Fans& fans, const DoubledPair& p) {
  int fromA = -1, fromB = -1;
  const Index x = fans.walk(p.a, p.B[0], p.b);  // A_x: shares its edge with B[1]
  if (x == p.A[0]) fromA = 1;
  if (x == p.A[1]) fromA = 0;
  const Index y = fans.walk(p.b, p.A[0], p.a);  // B_y: shares its edge with A[1]
  if (y == p.B[0]) fromB = 1;
  if (y == p.B[1]) fromB = 0;
  if (fromA >= 0 && fromB >= 0 && fromA != fromB) return -1;  // not the complex assumed
  return fromA >= 0 ? fromA : fromB;
}

}  // namespace

bool edgeManifold(const std::vector<std::array<Index, 4>>& quads) {
  std::vector<std::uint64_t> directed, undirected;
  directed.reserve(4 * quads.size()), undirected.reserve(4 * quads.size());
  for (const auto& q : quads)
    for (int k = 0; k < 4; ++k) {
      const Index a = q[k], b = q[(k + 1) & 3];
      directed.push_back((std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b));
      undirected.push_back(pairKey(a, b));
    }
  std::sort(directed.begin(), directed.end());
  std::sort(undirected.begin(), undirected.end());
  if (std::adjacent_find(directed.begin(), directed.end()) != directed.end()) return false;
  for (size_t i = 2; i < undirected.size(); ++i)
    if (undirected[i] == undirected[i - 2]) return false;
  return true;
}

DoubleEdgeSplit splitDoubleEdges(const std::vector<std::array<Index, 4>>& quads, Index firstNewId,
                                 const QuadPointLocator& locate) {
  DoubleEdgeSplit out;
  auto failed = [&] {
    DoubleEdgeSplit f;
    f.doubledPairs = out.doubledPairs;
    return f;
  };
  const Index nq = Index(quads.size());
  // 1. Edges: one per vertex pair, two per doubled pair (paired below).
  std::vector<std::pair<std::uint64_t, Index>> sides;  // (pair, 4 q + k)
  sides.reserve(4 * size_t(nq));
  for (Index q = 0; q < nq; ++q)
    for (int k = 0; k < 4; ++k)
      sides.push_back({pairKey(quads[q][k], quads[q][(k + 1) & 3]), 4 * q + k});
  std::sort(sides.begin(), sides.end());
  std::vector<Index> sideEdge(4 * size_t(nq), kInvalid);
  std::vector<DoubledPair> doubled;
  std::vector<Index> doubledEdge;  // per doubled pair: its first edge id (the second is + 1)
  Index edges = 0;
  auto from = [&](Index s) { return quads[s / 4][s % 4]; };
  for (size_t i = 0; i < sides.size();) {
    size_t j = i;
    while (j < sides.size() && sides[j].first == sides[i].first) ++j;
    const size_t n = j - i;
    if (n == 2 && from(sides[i].second) == from(sides[i + 1].second)) return out;  // same direction
    if (n <= 2) {
      for (size_t k = i; k < j; ++k) sideEdge[sides[k].second] = edges;
      ++edges;
    } else if (n == 4) {
      DoubledPair p;
      const Index s0 = sides[i].second;
      p.a = from(s0), p.b = quads[s0 / 4][(s0 % 4 + 1) & 3];
      int na = 0, nb = 0;
      for (size_t k = i; k < j; ++k) {
        const Index s = sides[k].second;
        if (from(s) == p.a) {
          if (na == 2) return out;
          p.A[na] = s / 4, p.sideA[na++] = s;
        } else {
          if (nb == 2) return out;
          p.B[nb] = s / 4, p.sideB[nb++] = s;
        }
      }
      if (p.A[0] == p.A[1] || p.B[0] == p.B[1] || p.A[0] == p.B[0] || p.A[0] == p.B[1] ||
          p.A[1] == p.B[0] || p.A[1] == p.B[1])
        return out;
      doubled.push_back(p);
      doubledEdge.push_back(edges);
      edges += 2;
    } else {
      return out;  // a pair in 3 or more than 4 quads: not this case
    }
    i = j;
  }
  out.doubledPairs = Index(doubled.size());
  if (doubled.empty()) return out;
  const Fans fans(quads);
  for (size_t i = 0; i < doubled.size(); ++i) {
    const DoubledPair& p = doubled[i];
    const int partner = partnerOfA0(fans, p);
    if (partner < 0) return failed();
    const Index e = doubledEdge[i];
    sideEdge[p.sideA[0]] = e, sideEdge[p.sideB[partner]] = e;
    sideEdge[p.sideA[1]] = e + 1, sideEdge[p.sideB[1 - partner]] = e + 1;
  }

  // 2. Chords: classes of edges opposite in a quad; each costs one quad per quad it crosses.
  UnionFind chord(edges);
  for (Index q = 0; q < nq; ++q) {
    chord.unite(sideEdge[4 * q], sideEdge[4 * q + 2]);
    chord.unite(sideEdge[4 * q + 1], sideEdge[4 * q + 3]);
  }
  std::vector<Index> cost(edges, 0);
  for (Index q = 0; q < nq; ++q)
    ++cost[chord.find(sideEdge[4 * q])], ++cost[chord.find(sideEdge[4 * q + 1])];
  std::vector<bool> chosen(edges, false);
  for (Index e : doubledEdge) {
    const Index c0 = chord.find(e), c1 = chord.find(e + 1);
    if (chosen[c0] || chosen[c1]) continue;
    chosen[cost[c1] < cost[c0] ? c1 : c0] = true;
    ++out.sheets;
  }

  // 3. The split: a midpoint per crossed edge, a centre per quad crossed in both directions.
  std::vector<Index> mid(edges, kInvalid);
  auto newPoint = [&](Index q, const std::array<double, 4>& w) {
    const std::optional<SurfacePoint> p = locate(q, w);
    if (!p) return kInvalid;
    out.newPoints.push_back(*p);
    return firstNewId + Index(out.newPoints.size()) - 1;
  };
  auto midpoint = [&](Index q, int k) {
    Index& m = mid[sideEdge[4 * q + k]];
    if (m == kInvalid) {
      std::array<double, 4> w{};
      w[k] = w[(k + 1) & 3] = 0.5;
      m = newPoint(q, w);
    }
    return m;
  };
  std::vector<std::array<Index, 4>> result;
  result.reserve(quads.size() + 16);
  for (Index q = 0; q < nq; ++q) {
    const std::array<Index, 4>& v = quads[q];
    const bool d0 = chosen[chord.find(sideEdge[4 * q])],
               d1 = chosen[chord.find(sideEdge[4 * q + 1])];
    if (!d0 && !d1) {
      result.push_back(v);
      continue;
    }
    if (d0 && d1) {
      std::array<Index, 4> m;
      for (int k = 0; k < 4; ++k) m[k] = midpoint(q, k);
      const Index c = newPoint(q, {0.25, 0.25, 0.25, 0.25});
      if (c == kInvalid || std::count(m.begin(), m.end(), kInvalid)) return failed();
      result.push_back({v[0], m[0], c, m[3]});
      result.push_back({m[0], v[1], m[1], c});
      result.push_back({c, m[1], v[2], m[2]});
      result.push_back({m[3], c, m[2], v[3]});
      continue;
    }
    const int d = d0 ? 0 : 1;  // sides d and d + 2 are crossed
    const Index m0 = midpoint(q, d), m2 = midpoint(q, d + 2);
    if (m0 == kInvalid || m2 == kInvalid) return failed();
    const Index w0 = v[d], w1 = v[(d + 1) & 3], w2 = v[(d + 2) & 3], w3 = v[(d + 3) & 3];
    result.push_back({w0, m0, m2, w3});
    result.push_back({m0, w1, w2, m2});
  }
  if (!edgeManifold(result)) return failed();
  out.addedQuads = Index(result.size()) - nq;
  out.quads = std::move(result);
  out.ok = true;
  return out;
}

}  // namespace rmiq::extract
