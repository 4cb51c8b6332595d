// SPDX-License-Identifier: MIT
#include "remesh/untangle.h"

#include <algorithm>
#include <limits>

#include "verify/bvh.h"
#include "verify/quad_check.h"

namespace rmiq::remesh {
namespace {

struct Surface {
  explicit Surface(const TriMesh& m)
      : bvh(triangles(m)), diagonal(boundingBoxDiagonal(m.positions)) {}
  static std::vector<verify::Triangle3> triangles(const TriMesh& m) {
    std::vector<verify::Triangle3> t;
    t.reserve(m.faces.size());
    for (const auto& f : m.faces)
      t.push_back({m.positions[f[0]], m.positions[f[1]], m.positions[f[2]]});
    return t;
  }
  verify::TriangleBvh bvh;
  double diagonal;
  Vec3 project(const Vec3& p) const { return bvh.closest(p).point; }
};

// The quality of a quad: its scaled Jacobian, or below -1 if it is turned against the surface
// (the verifier's test).
double quadQuality(const PolyMesh& q, Index f, const Surface& s) {
  if (q.degree(f) != 4) return 1;
  const double sj = verify::quadScaledJacobian(q, f);
  if (verify::quadAgainstSurface(q, f, s.bvh, s.diagonal))
    return -2 + 0.5 * std::max(-1.0, std::min(1.0, sj));
  return sj;
}

}  // namespace

UntangleResult untangleFoldedQuads(PolyMesh& q, const TriMesh& surface,
                                   const UntangleOptions& opt) {
  UntangleResult res;
  const Surface s(surface);
  const Index V = q.numVertices(), F = q.numFaces();
  std::vector<double> quality(F);
  for (Index f = 0; f < F; ++f) quality[f] = quadQuality(q, f, s);
  auto count = [&](double below) {
    return static_cast<Index>(
        std::count_if(quality.begin(), quality.end(), [&](double x) { return !(x > below); }));
  };
  res.badBefore = count(opt.targetQuality), res.foldedBefore = count(0);
  res.badAfter = res.badBefore, res.foldedAfter = res.foldedBefore;
  if (res.foldedBefore == 0) return res;

  // Quads and edge neighbours per vertex; boundary vertices stay where they are.
  std::vector<std::vector<Index>> nbr(V), faceOf(V);
  for (Index f = 0; f < F; ++f) {
    const Index* c = q.face(f);
    const Index d = q.degree(f);
    for (Index i = 0; i < d; ++i) {
      nbr[c[i]].push_back(c[(i + 1) % d]), nbr[c[i]].push_back(c[(i + d - 1) % d]);
      faceOf[c[i]].push_back(f);
    }
  }
  std::vector<char> boundary(V, 0);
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
  auto worstAround = [&](Index v) {
    double w = std::numeric_limits<double>::infinity();
    for (Index f : faceOf[v]) w = std::min(w, quality[f]);
    return w;
  };
  markBad();
  int rings = 0;
  for (int sweep = 0; sweep < opt.sweeps && res.badAfter > 0; ++sweep) {
    bool improved = false;
    for (Index v = 0; v < V; ++v) {
      if (!movable[v] || boundary[v] || nbr[v].empty()) continue;
      const double current = worstAround(v);
      if (current > opt.targetQuality) continue;
      Vec3 avg = Vec3::Zero(), centroid = Vec3::Zero();
      for (Index w : nbr[v]) avg += q.positions[w];
      avg /= static_cast<double>(nbr[v].size());
      for (Index f : faceOf[v])
        for (Index i = 0; i < q.degree(f); ++i) centroid += q.positions[q.face(f)[i]];
      centroid /= static_cast<double>(4 * faceOf[v].size());
      const Vec3 p = q.positions[v];
      std::vector<Vec3> candidates = {avg,      0.5 * (p + avg),      0.75 * p + 0.25 * avg,
                                      centroid, 0.5 * (p + centroid), p + 1.5 * (avg - p)};
      for (Index w : nbr[v]) candidates.push_back(0.5 * (p + q.positions[w]));
      double best = current;
      Vec3 bestPos = p;
      std::vector<double> bestQ;
      for (const Vec3& c : candidates) {
        q.positions[v] = s.project(c);
        std::vector<double> qs;
        double worst = std::numeric_limits<double>::infinity();
        for (Index f : faceOf[v])
          qs.push_back(quadQuality(q, f, s)), worst = std::min(worst, qs.back());
        if (worst > best + 1e-9) best = worst, bestPos = q.positions[v], bestQ = std::move(qs);
      }
      q.positions[v] = bestPos;
      if (bestQ.empty()) continue;
      for (size_t k = 0; k < faceOf[v].size(); ++k) quality[faceOf[v][k]] = bestQ[k];
      ++res.moves;
      improved = true;
    }
    res.badAfter = count(opt.targetQuality);
    if (!improved) {
      if (rings >= opt.ringGrowth || count(0) == 0) break;
      ++rings;
      grow();
    }
    markBad();
  }
  res.badAfter = count(opt.targetQuality), res.foldedAfter = count(0);
  return res;
}

}  // namespace rmiq::remesh
