// SPDX-License-Identifier: MIT
#include "field/singularities.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <tuple>

#include "field/field_geometry.h"
#include "mesh/error.h"

namespace rmiq::field {
namespace {

// A value that is an integer in exact arithmetic; rounding errors are far below this.
constexpr double kIntegralTol = 1e-6;

long roundChecked(double value, const char* what, Index v) {
  const long k = std::lround(value);
  if (!(std::abs(value - double(k)) < kIntegralTol))
    throw Error(ErrorCode::Internal, std::string("cross field: ") + what + " of vertex " +
                                         std::to_string(v) + " is not an integer (" +
                                         std::to_string(value) + ")");
  return k;
}

// Deviation of the cross angle theta from the edge angle alpha, modulo quarter turns.
double deviation(double theta, double alpha) {
  const double x = theta - alpha;
  return x - double(nearestQuarter(x)) * kHalfPi;
}

// The interior halfedges ending at v whose delta enters q_v (sectorQuads / the interior sum):
// prev of every outgoing halfedge, except the incoming boundary halfedge.
void ringHalfedges(const Connectivity& conn, Index v, std::vector<Index>& hs,
                   std::vector<Index>& out) {
  conn.outgoingHalfedges(v, hs);
  out.clear();
  for (Index h : hs)
    if (!conn.isBoundaryHalfedge(Connectivity::prev(h))) out.push_back(Connectivity::prev(h));
}

// One quarter of index across halfedge g (b -> v): from v = to(g) to b = from(g). The integer
// matching r of g goes down by one (the opposite's up), delta by a quarter turn, and the index
// q moves with it; the sum stays 4 chi.
void moveQuarter(const Connectivity& conn, Index g, std::vector<int>& r, std::vector<double>& delta,
                 std::vector<int>& q, Singularities& s) {
  const Index o = conn.opposite(g);
  r[g] -= 1, r[o] += 1;
  delta[g] -= kHalfPi, delta[o] += kHalfPi;
  q[conn.to(g)] -= 1, q[conn.from(g)] += 1;
  s.matching[g] = static_cast<std::int8_t>(((r[g] % 4) + 4) % 4);
  s.matching[o] = static_cast<std::int8_t>(((r[o] % 4) + 4) % 4);
  ++s.quarterMoves;
}

// Opposite cones close together (q = +1 and -1 joined by a path of at most maxEdges interior
// non-feature edges through vertices off the features and the boundary) cancel: one quarter
// moves along the path (as in splitCones; the vertices in between get +1 and -1). Shorter
// paths first, and of equal length the edges where the field turns least after the move.
// Returns the changed halfedges.
std::vector<Index> cancelDipoles(const Connectivity& conn, const FeatureGraph& features,
                                 int maxEdges, std::vector<int>& r, std::vector<double>& delta,
                                 std::vector<int>& q, Singularities& s) {
  const Index nv = conn.numVertices();
  std::vector<char> free(nv, 0);
  for (Index v = 0; v < nv; ++v) free[v] = !conn.isBoundaryVertex(v) && features.valence[v] == 0;
  std::vector<Index> changed;
  auto move = [&](Index g) {  // g: b -> v, one quarter from v to b
    moveQuarter(conn, g, r, delta, q, s);
    changed.push_back(g);
  };
  std::vector<Index> hs, ring, parent(nv, kInvalid), depth(nv, -1), visited;
  for (int length = 1; length <= maxEdges; ++length) {
    // Per +1 cone, the -1 cones at exactly `length` edges (breadth first), best path first.
    std::vector<std::tuple<double, Index, Index>> pairs;  // (-sum delta, v, b)
    std::vector<std::vector<Index>> paths;
    for (Index v = 0; v < nv; ++v) {
      if (!free[v] || q[v] != 1) continue;
      visited.assign(1, v);
      depth[v] = 0;
      for (size_t head = 0; head < visited.size(); ++head) {
        const Index x = visited[head];
        if (depth[x] >= length) continue;
        ringHalfedges(conn, x, hs, ring);
        for (Index g : ring) {
          const Index y = conn.from(g);
          if (depth[y] >= 0 || !free[y] || features.isFeatureEdge[conn.edge(g)]) continue;
          depth[y] = depth[x] + 1, parent[y] = g, visited.push_back(y);
          if (depth[y] == length && q[y] == -1) {
            std::vector<Index> path;
            double turn = 0;
            for (Index z = y; z != v; z = conn.to(parent[z]))
              path.push_back(parent[z]), turn += delta[parent[z]];
            pairs.emplace_back(-turn / length, v, static_cast<Index>(paths.size()));
            paths.push_back(std::move(path));
          }
        }
      }
      for (Index x : visited) depth[x] = -1;
    }
    std::sort(pairs.begin(), pairs.end());
    for (const auto& [t, v, k] : pairs) {
      const std::vector<Index>& path = paths[static_cast<size_t>(k)];
      const Index b = conn.from(path.front());
      if (q[v] != 1 || q[b] != -1) continue;  // one of them cancelled already
      bool clear = true;                      // the vertices in between are still regular
      for (size_t i = 0; i + 1 < path.size(); ++i) clear = clear && q[conn.to(path[i])] == 0;
      if (!clear) continue;
      // path[0] ends at b's neighbour ... path.back() ends at v: move from v towards b
      for (auto it = path.rbegin(); it != path.rend(); ++it) move(*it);
      ++s.cancelledDipoles;
      s.longestCancelledPath = std::max(s.longestCancelledPath, length);
    }
  }
  return changed;
}

// Moves quarters away from the vertices above maxQuarters (see the header). `r` and `delta` per
// halfedge, `q` per vertex are updated; returns the halfedges whose matching changed (one per
// edge).
std::vector<Index> splitCones(const Connectivity& conn, const FeatureGraph& features,
                              const std::function<int(bool)>& maxQuarters, std::vector<int>& r,
                              std::vector<double>& delta, std::vector<int>& q, Singularities& s,
                              bool refuse) {
  const Index nv = conn.numVertices();
  std::vector<char> boundary(nv, 0);
  for (Index v = 0; v < nv; ++v) boundary[v] = conn.isBoundaryVertex(v);
  auto fits = [&](Index b) { return q[b] + 1 <= maxQuarters(boundary[b]); };
  auto usable = [&](Index g) { return !features.isFeatureEdge[conn.edge(g)]; };
  std::vector<char> changedEdge(conn.numEdges(), 0);
  std::vector<Index> changed;
  // g: halfedge b -> v; one quarter from v = to(g) to b = from(g).
  auto move = [&](Index g) {
    moveQuarter(conn, g, r, delta, q, s);
    if (!changedEdge[conn.edge(g)]) changedEdge[conn.edge(g)] = 1, changed.push_back(g);
  };
  std::vector<Index> hs, ring, parent(nv, kInvalid), queue;
  std::vector<char> seen(nv, 0);
  for (Index v = 0; v < nv; ++v) {
    if (q[v] <= maxQuarters(boundary[v])) continue;
    const int before = q[v];
    while (q[v] > maxQuarters(boundary[v])) {
      ringHalfedges(conn, v, hs, ring);
      Index best = kInvalid;
      auto better = [&](Index g, Index h) {  // is g a better receiver edge than h?
        const Index a = conn.from(g), b = conn.from(h);
        const bool fa = features.valence[a] > 0, fb = features.valence[b] > 0;
        if (fa != fb) return fb;
        if (q[a] != q[b]) return q[a] < q[b];
        return delta[g] > delta[h];  // the field turns the least after delta -= pi/2
      };
      for (Index g : ring)
        if (usable(g) && fits(conn.from(g)) && (best == kInvalid || better(g, best))) best = g;
      if (best != kInvalid) {
        move(best);
        continue;
      }
      // No neighbour can take it: along the shortest path to the nearest vertex that can.
      std::fill(seen.begin(), seen.end(), 0);
      queue.assign(1, v);
      seen[v] = 1;
      Index target = kInvalid;
      for (size_t head = 0; head < queue.size() && target == kInvalid; ++head) {
        const Index x = queue[head];
        ringHalfedges(conn, x, hs, ring);
        for (Index g : ring) {
          const Index y = conn.from(g);
          if (seen[y] || !usable(g)) continue;
          seen[y] = 1, parent[y] = g, queue.push_back(y);
          if (fits(y)) {
            target = y;
            break;
          }
        }
      }
      if (target == kInvalid) break;
      for (Index y = target; y != v;) {
        const Index g = parent[y];
        const Index x = conn.to(g);
        move(g);
        y = x;
      }
    }
    if (q[v] != before) ++s.splitCones;
    if (q[v] > (boundary[v] ? 1 : 3) && refuse)  // valence <= 0 left
      throw Error(
          ErrorCode::Unsupported,
          "cross field: vertex " + std::to_string(v) + " has index " + quarterFraction(q[v]) +
              (boundary[v] ? " on the boundary" : "") +
              " and no path of non-feature edges to a vertex that can take a quarter of it");
  }
  return changed;
}

// Face rings re-smoothed: smoothRings, and around a cancelled path longer than that
// smoothRingsPerPathEdge rings per edge of the longest one.
int bandRings(const SingularityOptions& o, int longestPath) {
  if (o.smoothRings <= 0) return 0;
  if (o.smoothRingsPerPathEdge <= 0 || longestPath <= o.smoothRings) return o.smoothRings;
  return std::max(o.smoothRings, o.smoothRingsPerPathEdge * longestPath);
}

// Least-squares re-smoothing of the angles of the faces near the changed edges, matchings fixed.
Index resmoothAngles(const TriMesh& mesh, const Connectivity& conn, const FeatureGraph& features,
                     const CrossField& field, const FieldGeometry& geo,
                     const std::vector<Index>& changed, int rings, std::vector<double>& angle,
                     std::vector<double>& delta) {
  const Index nf = mesh.numFaces();
  if (rings <= 0 || changed.empty()) return 0;
  // Faces that stay fixed: hard-constrained, or at a feature or boundary edge (their angle
  // enters boundary and sector counts).
  std::vector<char> fixed(nf, 0);
  for (Index f = 0; f < nf; ++f) {
    fixed[f] = !field.constrained.empty() && field.constrained[f];
    for (int i = 0; i < 3; ++i) {
      const Index h = Connectivity::halfedge(f, i);
      if (conn.isBoundaryHalfedge(h) || features.isFeatureEdge[conn.edge(h)]) fixed[f] = 1;
    }
  }
  std::vector<Index> local(nf, kInvalid), freeFaces, front;
  auto add = [&](Index f) {
    if (local[f] != kInvalid || fixed[f]) return;
    local[f] = static_cast<Index>(freeFaces.size());
    freeFaces.push_back(f);
    front.push_back(f);
  };
  for (Index g : changed) add(Connectivity::face(g)), add(Connectivity::face(conn.opposite(g)));
  for (int k = 1; k < rings; ++k) {
    std::vector<Index> cur;
    cur.swap(front);
    for (Index f : cur)
      for (int i = 0; i < 3; ++i) {
        const Index o = conn.opposite(Connectivity::halfedge(f, i));
        if (o != kInvalid) add(Connectivity::face(o));
      }
  }
  const Index n = static_cast<Index>(freeFaces.size());
  if (n == 0) return 0;
  // E = sum over edges g (face i -> face j) of w (delta_g - d_i + d_j)^2, d = angle change.
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  double wSum = 0;
  Index wCount = 0;
  for (Index fi : freeFaces)
    for (int k = 0; k < 3; ++k) {
      const Index g = Connectivity::halfedge(fi, k), o = conn.opposite(g);
      if (o == kInvalid) continue;
      const Index fj = Connectivity::face(o);
      const Index i = local[fi], j = local[fj];
      if (j != kInvalid && fj < fi) continue;  // each free-free edge once
      const double len2 = (mesh.positions[conn.to(g)] - mesh.positions[conn.from(g)]).squaredNorm();
      const double w = 3 * len2 / std::max(geo.area[fi] + geo.area[fj], 1e-300);
      wSum += w, ++wCount;
      trip.emplace_back(i, i, w);
      b[i] += w * delta[g];
      if (j != kInvalid) {
        trip.emplace_back(j, j, w);
        trip.emplace_back(i, j, -w);
        trip.emplace_back(j, i, -w);
        b[j] -= w * delta[g];
      }
    }
  // A component of free faces without a fixed neighbour: a tiny pull to the current angles.
  const double reg = 1e-8 * (wCount ? wSum / wCount : 1.0);
  for (Index i = 0; i < n; ++i) trip.emplace_back(i, i, reg);
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  if (ldlt.info() != Eigen::Success) return 0;
  const Eigen::VectorXd d = ldlt.solve(b);
  if (ldlt.info() != Eigen::Success || !d.allFinite()) return 0;
  for (Index k = 0; k < n; ++k) {
    const Index f = freeFaces[k];
    angle[f] += d[k];
    for (int e = 0; e < 3; ++e) {
      const Index g = Connectivity::halfedge(f, e), o = conn.opposite(g);
      if (o == kInvalid) continue;
      delta[g] -= d[k], delta[o] += d[k];
    }
  }
  return n;
}

}  // namespace

std::string quarterFraction(int q) {
  if (q % 4 == 0) return std::to_string(q / 4);
  if (q % 2 == 0) return std::to_string(q / 2) + "/2";
  return std::to_string(q) + "/4";
}

Singularities computeMatchingsAndCones(const TriMesh& mesh, const Connectivity& conn,
                                       const FeatureGraph& features, const CrossField& field,
                                       const SingularityOptions& options) {
  return computeMatchingsAndCones(mesh, conn, computeFieldGeometry(mesh, conn), features, field,
                                  options);
}

Singularities computeMatchingsAndCones(const TriMesh& mesh, const Connectivity& conn,
                                       const FieldGeometry& geo, const FeatureGraph& features,
                                       const CrossField& field, const SingularityOptions& options) {
  const Index nf = mesh.numFaces(), nv = mesh.numVertices(), nh = 3 * nf;
  RMIQ_ASSERT(static_cast<Index>(field.angle.size()) == nf);
  Singularities s;
  s.matching.assign(nh, -1);
  s.angle = field.angle;
  std::vector<double> delta(nh, 0.0);
  std::vector<int> r(nh, 0);  // the integer matching (not reduced mod 4)
  for (Index h = 0; h < nh; ++h) {
    const Index o = conn.opposite(h);
    if (o == kInvalid || o < h) continue;
    const double x = wrapAngle(field.angle[Connectivity::face(h)] + geo.transport[h] -
                               field.angle[Connectivity::face(o)]);
    r[h] = static_cast<int>(nearestQuarter(x));
    r[o] = -r[h];
    s.matching[h] = static_cast<std::int8_t>(((r[h] % 4) + 4) % 4);
    s.matching[o] = static_cast<std::int8_t>((4 - s.matching[h]) % 4);
    delta[h] = double(r[h]) * kHalfPi - x;
    delta[o] = -delta[h];
  }
  std::vector<Index> hs;
  // Sector of v from spoke hs[a] over m faces (hs: v's outgoing halfedges): quads meeting there
  // (boundary formula).
  auto sectorQuads = [&](Index v, size_t a, size_t m) -> long {
    const size_t n = hs.size();
    double theta = 0, sumDelta = 0;
    for (size_t k = 0; k < m; ++k) {
      const Index h = hs[(a + k) % n];
      theta += geo.cornerAngle[h];
      if (k + 1 < m) sumDelta += delta[Connectivity::prev(h)];
    }
    const Index first = hs[a], last = Connectivity::prev(hs[(a + m - 1) % n]);
    const double phi0 = deviation(s.angle[Connectivity::face(first)], geo.alpha[first]);
    const double phi1 = deviation(s.angle[Connectivity::face(last)], geo.alpha[last]);
    return roundChecked((theta - sumDelta - phi0 + phi1) / kHalfPi, "sector quad count", v);
  };
  // q of every vertex from delta (and the boundary faces' angles).
  auto vertexQuarters = [&](Index v, bool boundary) -> long {
    if (boundary) return 2 - sectorQuads(v, 0, hs.size());
    double sumDelta = 0;
    for (Index h : hs) sumDelta += delta[Connectivity::prev(h)];
    return roundChecked((geo.defect[v] + sumDelta) / kHalfPi, "index", v);
  };
  // Interior vertices keep at least minValence quads (q <= 4 - minValence), boundary ones one.
  const int minValence = std::max(1, options.minValence);
  const std::function<int(bool)> maxQuarters = [&](bool boundary) {
    return boundary ? 1 : 4 - minValence;
  };
  std::vector<int> planned;  // q after splitting and cancelling, before the final count
  if (options.splitCones || options.dipoleEdges > 0) {
    planned.assign(nv, 0);
    bool any = false;
    for (Index v = 0; v < nv; ++v) {
      conn.outgoingHalfedges(v, hs);
      if (hs.empty()) continue;
      const bool boundary = conn.isBoundaryVertex(v);
      planned[v] = static_cast<int>(vertexQuarters(v, boundary));
      any = any || planned[v] > maxQuarters(boundary);
    }
    std::vector<Index> changed;
    if (any && options.splitCones)
      changed = splitCones(conn, features, maxQuarters, r, delta, planned, s,
                           options.refuseNonPositiveValence);
    if (options.dipoleEdges > 0)
      for (Index g : cancelDipoles(conn, features, options.dipoleEdges, r, delta, planned, s))
        changed.push_back(g);
    if (!changed.empty())
      s.smoothedFaces = resmoothAngles(mesh, conn, features, field, geo, changed,
                                       bandRings(options, s.longestCancelledPath), s.angle, delta);
  }
  s.quarters.assign(nv, 0);
  for (Index v = 0; v < nv; ++v) {
    conn.outgoingHalfedges(v, hs);
    const size_t n = hs.size();
    if (n == 0) continue;
    const bool boundary = conn.isBoundaryVertex(v);
    const long q = vertexQuarters(v, boundary);
    if (!planned.empty() && q != planned[v])
      throw Error(ErrorCode::Internal, "cross field: splitting cones changed the index of vertex " +
                                           std::to_string(v) + " by " +
                                           std::to_string(q - planned[v]));
    s.quarters[v] = static_cast<int>(q);
    s.quarterSum += q;
    if (q != 0) {
      Cone c;
      c.vertex = v;
      c.quarters = static_cast<int>(q);
      c.valence = static_cast<int>((boundary ? 2 : 4) - q);
      c.boundary = boundary;
      if (options.refuseNonPositiveValence && c.valence <= 0)
        throw Error(ErrorCode::Unsupported,
                    "cross field: vertex " + std::to_string(v) + " has index " +
                        quarterFraction(c.quarters) + (boundary ? " on the boundary" : "") +
                        " (valence " + std::to_string(c.valence) +
                        "); cones of index >= 1 (no quad at the vertex) cannot be meshed");
      s.cones.push_back(c);
    }
    // Feature sectors: a vertex on a feature curve whose iso-line does not pass straight.
    if (features.valence[v] == 0) continue;
    std::vector<size_t> starts;
    for (size_t k = 0; k < n; ++k)
      if ((boundary && k == 0) || features.isFeatureEdge[conn.edge(hs[k])]) starts.push_back(k);
    bool corner = false, empty = false;
    for (size_t i = 0; i < starts.size(); ++i) {
      const size_t next = i + 1 < starts.size() ? starts[i + 1] : (boundary ? n : starts[0] + n);
      const long k = sectorQuads(v, starts[i], next - starts[i]);
      corner = corner || k != 2;
      empty = empty || k <= 0;
    }
    if (empty) s.emptyFeatureSectors.push_back(v);
    if (corner && !features.isFeatureVertex(v)) s.fieldCorners.push_back(v);
  }
  for (Index v = 0, fc = 0; v < nv; ++v) {
    const bool isField = fc < static_cast<Index>(s.fieldCorners.size()) && s.fieldCorners[fc] == v;
    if (isField) ++fc;
    if (isField || features.isFeatureVertex(v)) s.featureVertices.push_back(v);
  }
  s.eulerCharacteristic = long(conn.numVertices()) - conn.numEdges() + conn.numFaces();
  RMIQ_ASSERT(s.quarterSum == 4 * s.eulerCharacteristic);
  return s;
}

}  // namespace rmiq::field
