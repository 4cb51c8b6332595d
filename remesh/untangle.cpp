// SPDX-License-Identifier: MIT
#include "remesh/untangle.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "verify/quad_check.h"

namespace rmiq::remesh {
namespace {

struct Surface {
  explicit Surface(const verify::ReferenceSurface& r) : bvh(r.bvh), diagonal(r.diagonal) {}
  const verify::TriangleBvh& bvh;
  double diagonal;
  double minArea4 = 4e-10 * diagonal * diagonal;  // 4 x the smallest quad area kept
  Vec3 project(const Vec3& p) const { return bvh.closest(p).point; }
};

// The quality of a quad: its scaled Jacobian (the verifier's definition: the worst corner
// against the quad's average normal), or below -1 if it is turned against the surface (the
// verifier's test); and its energy: sum over the corners of max(0, tau - corner value)^2, plus
// 100 when it is turned against the surface.
struct QuadScore {
  double quality = 1, energy = 0;
};
// A quad turned against the surface (the verifier's test): below -1, and 100 more energy.
// `hint`: the surface triangle closest to the quad's centroid at its last test (or kInvalid).
void applySurfaceTest(const PolyMesh& q, Index f, const Surface& s, QuadScore& r, Index& hint) {
  if (q.degree(f) != 4 || !verify::quadAgainstSurface(q, f, s.bvh, s.diagonal, &hint)) return;
  r.quality = -2 + 0.5 * std::max(-1.0, std::min(1.0, r.quality));
  r.energy += 100;
}

// Without the surface test (no hint given) the score is an upper bound: the test can only
// lower the quality and raise the energy.
QuadScore quadScore(const PolyMesh& q, Index f, const Surface& s, double tau, Index* hint) {
  QuadScore r;
  if (q.degree(f) != 4) return r;
  const Index* v = q.face(f);
  Vec3 e1[4], e2[4], n = Vec3::Zero();
  for (int i = 0; i < 4; ++i) {
    e1[i] = q.positions[v[(i + 1) % 4]] - q.positions[v[i]];
    e2[i] = q.positions[v[(i + 3) % 4]] - q.positions[v[i]];
    n += e1[i].cross(e2[i]);
  }
  const double nn = n.norm();
  for (int i = 0; i < 4; ++i) {
    const double l = e1[i].norm() * e2[i].norm();
    const double c =
        (nn > 0 && l > 0) ? std::clamp(n.dot(e1[i].cross(e2[i])) / (nn * l), -1.0, 1.0) : 0.0;
    r.energy += c < tau ? (tau - c) * (tau - c) : 0.0;
  }
  // The verifier's own function for the verdict (same formula, bit for bit); a quad shrunk to
  // almost nothing (a projection onto the closest surface vertex) counts as folded.
  r.quality = nn > s.minArea4 ? verify::quadScaledJacobian(q, f) : 0.0;
  if (hint) applySurfaceTest(q, f, s, r, *hint);
  return r;
}

// Edge neighbours and faces of every vertex, and which vertices are on the boundary.
struct VertexRings {
  explicit VertexRings(const PolyMesh& q) : nbr(q.numVertices()), faceOf(q.numVertices()) {
    const Index V = q.numVertices();
    for (Index f = 0; f < q.numFaces(); ++f) {
      const Index* c = q.face(f);
      const Index d = q.degree(f);
      for (Index i = 0; i < d; ++i) {
        nbr[c[i]].push_back(c[(i + 1) % d]), nbr[c[i]].push_back(c[(i + d - 1) % d]);
        faceOf[c[i]].push_back(f);
      }
    }
    boundary.assign(V, 0);
    for (Index v = 0; v < V; ++v) {
      std::sort(nbr[v].begin(), nbr[v].end());
      for (size_t i = 0; i < nbr[v].size(); ++i) {  // an interior vertex sees each neighbour twice
        if (i + 1 < nbr[v].size() && nbr[v][i + 1] == nbr[v][i]) {
          ++i;
          continue;
        }
        boundary[v] = 1;
      }
      nbr[v].erase(std::unique(nbr[v].begin(), nbr[v].end()), nbr[v].end());
    }
  }
  std::vector<std::vector<Index>> nbr, faceOf;
  std::vector<char> boundary;
};

// Twice the vector area of a polygon.
Vec3 vectorArea(const PolyMesh& q, Index f) {
  const Index* c = q.face(f);
  const Index d = q.degree(f);
  Vec3 a = Vec3::Zero();
  for (Index i = 0; i < d; ++i) a += q.positions[c[i]].cross(q.positions[c[(i + 1) % d]]);
  return a;
}

}  // namespace

UntangleResult untangleFoldedQuads(PolyMesh& q, const TriMesh& surface,
                                   const UntangleOptions& opt) {
  return untangleFoldedQuads(q, verify::ReferenceSurface(surface), opt);
}

UntangleResult untangleFoldedQuads(PolyMesh& q, const verify::ReferenceSurface& surface,
                                   const UntangleOptions& opt) {
  UntangleResult res;
  const Surface s(surface);
  const Index V = q.numVertices(), F = q.numFaces();
  const double tau = std::max(opt.targetQuality, opt.energyQuality);
  std::vector<double> quality(F), energy(F);
  // Per quad: the surface triangle closest to its centroid at its last test. A candidate moves
  // the centroid a little, so the next search starts next to its answer (botijo edge-rel 0.2,
  // with the ties found in the same traversal: untangling 0.98 -> 0.72 s, the same result).
  std::vector<Index> hint(F, kInvalid);
  for (Index f = 0; f < F; ++f) {
    const QuadScore sc = quadScore(q, f, s, tau, &hint[f]);
    quality[f] = sc.quality, energy[f] = sc.energy;
  }
  auto count = [&](double below) {
    return static_cast<Index>(
        std::count_if(quality.begin(), quality.end(), [&](double x) { return !(x > below); }));
  };
  res.badBefore = count(opt.targetQuality), res.foldedBefore = count(0);
  res.badAfter = res.badBefore, res.foldedAfter = res.foldedBefore;
  if (res.foldedBefore == 0 && !(opt.alsoWithoutFolds && res.badBefore > 0)) return res;

  // Quads and edge neighbours per vertex; boundary vertices stay where they are.
  const VertexRings vr(q);
  const std::vector<std::vector<Index>>&nbr = vr.nbr, &faceOf = vr.faceOf;
  const std::vector<char>& boundary = vr.boundary;

  std::vector<char> movable(V, 0);
  auto markBad = [&] {
    for (Index f = 0; f < F; ++f)
      if (!(quality[f] > opt.targetQuality))
        for (Index i = 0; i < q.degree(f); ++i) movable[q.face(f)[i]] = 1;
  };
  auto grow = [&] {
    std::vector<char> next = movable;
    for (Index v = 0; v < V; ++v)
      if (movable[v])
        for (Index w : nbr[v]) next[w] = 1;
    movable.swap(next);
  };
  // The state around v: min(worst quality, target) first, then the energy of its quads. (A
  // move may fold a neighbour while the worst quad stays: forbidding that, the folded count
  // never rising, left the paper's random sphere 2 folded at edge-rel 0.05 up to scale 8.)
  struct Around {
    double worst = 0, energy = 0;
    void add(double quality, double e) { worst = std::min(worst, quality), energy += e; }
  };
  auto around = [&](Index v) {
    Around a{std::numeric_limits<double>::infinity(), 0};
    for (Index f : faceOf[v]) a.add(quality[f], energy[f]);
    a.worst = std::min(a.worst, opt.targetQuality);
    return a;
  };
  auto better = [](const Around& a, const Around& b) {  // is a better than b?
    if (a.worst > b.worst + 1e-9) return true;
    return a.worst >= b.worst - 1e-12 && a.energy < b.energy * (1 - 1e-9) - 1e-15;
  };
  markBad();
  int rings = 0;  // grown so far
  // What the sweeps reduce: the folded quads, or (alsoWithoutFolds, none folded) the bad ones.
  const double below = res.foldedBefore == 0 ? opt.targetQuality : 0.0;
  Index fewestLeft = count(below);
  int stalled = 0;  // sweeps since that count last fell
  std::vector<Vec3> candidates;
  std::vector<QuadScore> scores, bestScores;
  std::vector<size_t> testOrder;  // the quads around a vertex, in the order of their surface test
  // A vertex that found no better position stays where it is until a vertex of its quads moves:
  // its candidates and their scores depend on nothing else, so it would find none again (in a
  // fold the untangling cannot resolve, most visits are such repeats; botijo edge-rel 0.2:
  // untangling 0.69 -> 0.47 s, closest-point tests 174k -> 125k, the same result).
  long clock = 0;                    // moves so far
  std::vector<long> movedAt(V, 0);   // per vertex: the move count at its last move
  std::vector<long> stuckAt(V, -1);  // per vertex: the move count when it last found none
  auto unchangedSinceStuck = [&](Index v) {
    if (!opt.skipUnchanged || stuckAt[v] < 0) return false;
    for (Index f : faceOf[v])
      for (Index i = 0; i < q.degree(f); ++i)
        if (movedAt[q.face(f)[i]] > stuckAt[v]) return false;
    return true;
  };
  for (int sweep = 0; sweep < opt.sweeps && count(below) > 0; ++sweep) {
    bool improved = false;
    res.sweeps = sweep + 1;
    for (Index v = 0; v < V; ++v) {
      // A vertex of two quads stays: on a piecewise flat surface only a surface vertex (where
      // the cone of the map is placed) can give both its corners less than 180 degrees.
      if (!movable[v] || boundary[v] || nbr[v].size() < 3) continue;
      const Around current = around(v);
      if (current.energy == 0) continue;  // every corner around v is fine
      if (unchangedSinceStuck(v)) continue;
      ++res.visits;
      Vec3 avg = Vec3::Zero(), centroid = Vec3::Zero(), normal = Vec3::Zero();
      double length = 0;
      const Vec3 p = q.positions[v];
      for (Index w : nbr[v]) avg += q.positions[w], length += (q.positions[w] - p).norm();
      avg /= static_cast<double>(nbr[v].size());
      length /= static_cast<double>(nbr[v].size());
      for (Index f : faceOf[v]) {
        for (Index i = 0; i < q.degree(f); ++i) centroid += q.positions[q.face(f)[i]];
        normal += vectorArea(q, f);
      }
      centroid /= static_cast<double>(4 * faceOf[v].size());
      candidates = {avg,      0.5 * (p + avg),      0.75 * p + 0.25 * avg,
                    centroid, 0.5 * (p + centroid), p + 1.5 * (avg - p)};
      for (Index w : nbr[v]) candidates.push_back(0.5 * (p + q.positions[w]));
      // A pattern search in the plane of the quads around v: 8 directions, 4 step lengths.
      if (normal.norm() > 0 && length > 0) {
        normal.normalize();
        const Vec3 t1 = normal.unitOrthogonal(), t2 = normal.cross(t1);
        for (double step : {0.3, 0.1, 0.03, 0.01})
          for (int k = 0; k < 8; ++k) {
            const double a = k * 0.785398163397448309616;
            candidates.push_back(p + step * length * (std::cos(a) * t1 + std::sin(a) * t2));
          }
      }
      Around best = current;
      Vec3 bestPos = p;
      bestScores.clear();
      testOrder.clear();
      for (int pass = 0; pass < 2; ++pass)  // against the surface now first, then the others
        for (size_t k = 0; k < faceOf[v].size(); ++k)
          if ((quality[faceOf[v][k]] < -1) == (pass == 0)) testOrder.push_back(k);
      for (const Vec3& c : candidates) {
        q.positions[v] = s.project(c);
        scores.clear();
        auto total = [&] {
          Around a{std::numeric_limits<double>::infinity(), 0};
          for (const QuadScore& sc : scores) a.add(sc.quality, sc.energy);
          a.worst = std::min(a.worst, opt.targetQuality);
          return a;
        };
        // The closest-point queries of the surface test only for a candidate whose bound
        // (the scores without it) beats the best so far: `better` is monotone, so the choice
        // is the same (botijo edge-rel 0.2 with 133 quads: 666 moves took 3.1 s).
        // The same holds between the tests: once a quad turned against the surface leaves the
        // bound below the best, the rest are not tested (most candidates fail on one quad;
        // those against the surface now are tested first).
        for (Index f : faceOf[v]) scores.push_back(quadScore(q, f, s, tau, nullptr));
        if (!better(total(), best)) continue;
        bool rejected = false;
        for (size_t k : testOrder) {
          const double before = scores[k].quality;
          applySurfaceTest(q, faceOf[v][k], s, scores[k], hint[faceOf[v][k]]);
          ++res.surfaceTests;
          if (opt.stopAtRejection && scores[k].quality != before && !better(total(), best)) {
            rejected = true;
            break;
          }
        }
        if (rejected) continue;
        const Around a = total();
        if (better(a, best)) best = a, bestPos = q.positions[v], bestScores.swap(scores);
      }
      q.positions[v] = bestPos;
      if (bestScores.empty()) {
        stuckAt[v] = clock;
        continue;
      }
      movedAt[v] = ++clock;
      for (size_t k = 0; k < faceOf[v].size(); ++k)
        quality[faceOf[v][k]] = bestScores[k].quality, energy[faceOf[v][k]] = bestScores[k].energy;
      ++res.moves;
      improved = improved || best.worst > current.worst + 1e-9 ||
                 best.energy < current.energy * (1 - opt.minEnergyDecrease);
    }
    const Index left = count(below);
    if (opt.afterSweep) opt.afterSweep(sweep + 1, count(0));
    if (left < fewestLeft)
      fewestLeft = left, stalled = 0;
    else
      ++stalled;
    if (!improved || stalled >= opt.stallSweeps) {
      if (rings >= opt.ringGrowth || left == 0) break;
      ++rings;
      grow();
      stalled = 0;
    }
    markBad();
  }
  res.badAfter = count(opt.targetQuality), res.foldedAfter = count(0);
  return res;
}

void smoothOnSurface(PolyMesh& q, const verify::ReferenceSurface& surface, int passes,
                     double lambda) {
  if (passes <= 0) return;
  const Surface s(surface);
  const VertexRings vr(q);
  std::vector<Vec3> next;
  for (int pass = 0; pass < passes; ++pass) {
    next = q.positions;
    for (Index v = 0; v < q.numVertices(); ++v) {
      if (vr.boundary[v] || vr.nbr[v].empty()) continue;
      Vec3 avg = Vec3::Zero();
      for (Index w : vr.nbr[v]) avg += q.positions[w];
      avg /= static_cast<double>(vr.nbr[v].size());
      next[v] = s.project(q.positions[v] + lambda * (avg - q.positions[v]));
    }
    q.positions.swap(next);
  }
}

}  // namespace rmiq::remesh
