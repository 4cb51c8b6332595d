// SPDX-License-Identifier: MIT
#include "verify/quad_check.h"
#include "mesh/random.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "verify/bvh.h"
#include "verify/parallel.h"

namespace rmiq::verify {
namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3 faceCentroid(const PolyMesh& m, Index f) {
  Vec3 c = Vec3::Zero();
  for (Index k = m.faceStart[f]; k < m.faceStart[f + 1]; ++k) c += m.positions[m.corners[k]];
  return c / double(m.degree(f));
}

// Triangulated surface: triangles as they are, larger polygons as a fan around their centroid.
std::vector<Triangle3> fanTriangles(const PolyMesh& m) {
  std::vector<Triangle3> t;
  t.reserve(m.corners.size());
  for (Index f = 0; f < m.numFaces(); ++f) {
    const Index d = m.degree(f);
    const Index* v = m.face(f);
    if (d == 3) {
      t.push_back({m.positions[v[0]], m.positions[v[1]], m.positions[v[2]]});
    } else if (d > 3) {
      const Vec3 c = faceCentroid(m, f);
      for (Index i = 0; i < d; ++i)
        t.push_back({c, m.positions[v[i]], m.positions[v[(i + 1) % d]]});
    }
  }
  return t;
}

// The closest point lies in the open triangle (not on an edge or a vertex) by a clear margin,
// so no other triangle can tie with it and the pseudo-normal is the triangle's own.
bool strictlyInside(const Vec3& p, const Triangle3& t, const Vec3& n) {
  const double n2 = n.squaredNorm();
  if (!(n2 > 0)) return false;
  const double margin = 1e-9;
  const double la = (t.b - p).cross(t.c - p).dot(n) / n2;
  const double lb = (t.c - p).cross(t.a - p).dot(n) / n2;
  const double lc = 1 - la - lb;
  return la > margin && lb > margin && lc > margin;
}

// Stratified area samples on a triangle soup, plus every vertex given.
std::vector<Vec3> samplePoints(const std::vector<Triangle3>& tris,
                               const std::vector<Vec3>& vertices, Index n, std::uint64_t seed) {
  std::vector<double> cum(tris.size());
  double total = 0;
  for (size_t i = 0; i < tris.size(); ++i) {
    total += 0.5 * (tris[i].b - tris[i].a).cross(tris[i].c - tris[i].a).norm();
    cum[i] = total;
  }
  std::vector<Vec3> pts(vertices);
  if (tris.empty() || !(total > 0)) return pts;
  SplitMix64 rng{seed};
  pts.reserve(pts.size() + n);
  for (Index i = 0; i < n; ++i) {
    const double u = (i + rng.uniform()) / n * total;
    const size_t k = std::min<size_t>(std::lower_bound(cum.begin(), cum.end(), u) - cum.begin(),
                                      tris.size() - 1);
    const double r1 = std::sqrt(rng.uniform()), r2 = rng.uniform();
    const Triangle3& t = tris[k];
    pts.push_back((1 - r1) * t.a + r1 * (1 - r2) * t.b + r1 * r2 * t.c);
  }
  return pts;
}

struct OneSided {
  double max = 0, mean = 0;
};
OneSided oneSidedDistance(const std::vector<Vec3>& pts, Index areaSamples, const TriangleBvh& to,
                          int threads) {
  std::vector<double> d(pts.size());
  parallelFor(static_cast<long>(pts.size()), threads,
              [&](long i) { d[i] = std::sqrt(to.closest(pts[i]).distanceSquared); });
  OneSided r;
  for (double x : d) r.max = std::max(r.max, x);
  const size_t first = pts.size() - areaSamples;  // area samples follow the vertices
  double sum = 0;
  for (size_t i = first; i < pts.size(); ++i) sum += d[i];
  r.mean = areaSamples ? sum / areaSamples : 0;
  return r;
}

// The edges leaving each corner of quad f (to the next and to the previous corner) and the
// sum of the corner cross products (the quad's average normal, unnormalized).
struct QuadCorners {
  Vec3 e1[4], e2[4], n = Vec3::Zero();
};
QuadCorners quadCorners(const PolyMesh& q, Index f) {
  QuadCorners c;
  const Index* v = q.face(f);
  for (int i = 0; i < 4; ++i) {
    c.e1[i] = q.positions[v[(i + 1) % 4]] - q.positions[v[i]];
    c.e2[i] = q.positions[v[(i + 3) % 4]] - q.positions[v[i]];
    c.n += c.e1[i].cross(c.e2[i]);
  }
  return c;
}

}  // namespace

double quadScaledJacobian(const PolyMesh& q, Index f) {
  const QuadCorners c = quadCorners(q, f);
  const Vec3 *e1 = c.e1, *e2 = c.e2, &n = c.n;
  const double nn = n.norm();
  double sj = 1.0;
  for (int i = 0; i < 4; ++i) {
    const double l = e1[i].norm() * e2[i].norm();
    sj = std::min(
        sj, (nn > 0 && l > 0) ? std::clamp(n.dot(e1[i].cross(e2[i])) / (nn * l), -1.0, 1.0) : 0.0);
  }
  return sj;
}

bool quadAgainstSurface(const PolyMesh& q, Index f, const TriangleBvh& surface, double diagonal,
                        Index* hint) {
  const Index* v = q.face(f);
  Vec3 area = Vec3::Zero();
  for (int i = 0; i < 4; ++i) {
    const Vec3 a = q.positions[v[(i + 1) % 4]] - q.positions[v[i]];
    const Vec3 b = q.positions[v[(i + 3) % 4]] - q.positions[v[i]];
    area += a.cross(b);
  }
  const Vec3 c = faceCentroid(q, f);
  const double tieAbs = 1e-24 * diagonal * diagonal;
  // The triangles tied closest come with the closest one (the same as within() after it).
  thread_local std::vector<Index> ties;
  const ClosestHit hit = surface.closestAndTies(c, 1e-10, tieAbs, ties, hint ? *hint : kInvalid);
  if (hint) *hint = hit.triangle;
  const Triangle3& tri = surface.triangle(hit.triangle);
  const Vec3 triNormal = (tri.b - tri.a).cross(tri.c - tri.a);
  // On the surface and strictly inside one triangle: no other triangle can tie, its normal.
  // Off the surface another sheet can be just as close (a centroid in the middle of a plate:
  // Input_wheel edge-rel 0.1, a quad around a bore of its 2-unit hub, 1 from both faces).
  if (hit.distanceSquared <= tieAbs && strictlyInside(hit.point, tri, triNormal))
    return area.dot(triNormal) < 0;
  Vec3 normal = Vec3::Zero();
  for (Index k : ties) {
    const Triangle3& tr = surface.triangle(k);
    const Vec3 nk = (tr.b - tr.a).cross(tr.c - tr.a);
    if (nk.norm() > 0) normal += nk.normalized();
  }
  // Opposite sheets equally close cancel: the side is undetermined, so the quad is not
  // accepted (qmeval's sum of the same unit normals was -1.1e-16 there, its verdict noise).
  if (normal.norm() <= 1e-6 * static_cast<double>(std::max<size_t>(1, ties.size()))) return true;
  return area.dot(normal) < 0;
}

namespace {

// The positions of the vertices some face uses (the sampled distances start from them too).
std::vector<Vec3> referencedPositions(const PolyMesh& q) {
  std::vector<char> used(q.numVertices(), 0);
  for (Index c : q.corners) used[c] = 1;
  std::vector<Vec3> referenced;
  for (Index v = 0; v < q.numVertices(); ++v)
    if (used[v]) referenced.push_back(q.positions[v]);
  return referenced;
}

// measureDistances with the quads' referenced positions already gathered.
void measureDistancesFrom(const PolyMesh& q, const std::vector<Vec3>& referenced,
                          const ReferenceSurface& reference, const QuadCheckOptions& options,
                          QuadCheckReport& r) {
  const TriangleBvh& refBvh = reference.bvh;
  const double refDiag = reference.diagonal;
  const std::vector<Triangle3>& refTris = refBvh.triangles();
  std::vector<Triangle3> qTris = fanTriangles(q);
  const Index n = options.samples;
  const auto qPts = samplePoints(qTris, referenced, n, options.seed);
  const auto rPts =
      samplePoints(refTris, reference.positions, n, options.seed ^ 0xA5A5A5A55A5A5A5Aull);
  const bool qEmpty = qTris.empty();
  const TriangleBvh qBvh(std::move(qTris));  // (not copied: 4 triangles per quad)
  const OneSided qr = oneSidedDistance(qPts, qEmpty ? 0 : n, refBvh, options.threads);
  const OneSided rq = oneSidedDistance(rPts, refTris.empty() ? 0 : n, qBvh, options.threads);
  r.hausdorff = std::max(qr.max, rq.max);
  r.hausdorffRel = refDiag > 0 ? r.hausdorff / refDiag : 0;
  r.meanDistanceRel = refDiag > 0 ? 0.5 * (qr.mean + rq.mean) / refDiag : 0;
  r.distancesMeasured = true;
}

QuadCheckReport checkAgainst(const PolyMesh& q, const ReferenceSurface* reference,
                             const QuadCheckOptions& options) {
  QuadCheckReport r;
  r.vertices = q.numVertices();
  r.faces = q.numFaces();
  EdgeTable et;
  r.topology = analyzeTopology(q, &et);
  const TopologyStats& t = r.topology;
  const std::vector<Vec3> referenced = referencedPositions(q);
  r.unreferencedVertices = q.numVertices() - static_cast<Index>(referenced.size());
  r.bboxDiagonal = boundingBoxDiagonal(referenced);
  const double minArea = options.degenerateAreaRel * r.bboxDiagonal * r.bboxDiagonal;

  // Faces: degrees, areas (centroid fan), degeneracy.
  for (Index f = 0; f < q.numFaces(); ++f) {
    const Index d = q.degree(f);
    ++r.faceDegreeHistogram[d];
    if (d == 4)
      ++r.quads;
    else
      ++r.nonQuadFaces;
    const Index* v = q.face(f);
    bool repeated = false;
    for (Index i = 0; i < d; ++i)
      for (Index j = 0; j < i; ++j) repeated |= v[i] == v[j];
    const Vec3 c = faceCentroid(q, f);
    double area = 0;
    for (Index i = 0; i < d; ++i)
      area += 0.5 * (q.positions[v[i]] - c).cross(q.positions[v[(i + 1) % d]] - c).norm();
    r.surfaceArea += area;
    if (repeated || area < minArea) ++r.degenerateFaces;
  }

  // Valence: unique incident edges per vertex; boundary vertices lie on a boundary edge.
  {
    // Halfedge k runs from corner k to the next corner of its face.
    std::vector<Index> from(q.corners), to(q.corners.size());
    for (Index f = 0; f < q.numFaces(); ++f)
      for (Index i = 0, d = q.degree(f); i < d; ++i)
        to[q.faceStart[f] + i] = q.face(f)[(i + 1) % d];
    std::vector<Index> valence(q.numVertices(), 0);
    std::vector<char> boundary(q.numVertices(), 0), used(q.numVertices(), 0);
    double lenSum = 0, lenSq = 0;
    for (Index e = 0; e < et.numEdges(); ++e) {
      const Index h = et.halfedges[et.edgeStart[e]];
      ++valence[from[h]], ++valence[to[h]];
      if (et.multiplicity(e) == 1) boundary[from[h]] = boundary[to[h]] = 1;
      const double len = (q.positions[from[h]] - q.positions[to[h]]).norm();
      lenSum += len, lenSq += len * len;
    }
    for (Index c : q.corners) used[c] = 1;
    for (Index v = 0; v < q.numVertices(); ++v) {
      if (!used[v]) continue;
      if (boundary[v]) {
        ++r.boundaryValence[valence[v]];
        r.irregularBoundary += valence[v] != 3;
      } else {
        ++r.interiorValence[valence[v]];
        r.irregularInterior += valence[v] != 4;
      }
    }
    if (et.numEdges()) {
      r.edgeLengthMean = lenSum / et.numEdges();
      const double var = std::max(0.0, lenSq / et.numEdges() - r.edgeLengthMean * r.edgeLengthMean);
      r.edgeLengthCv = r.edgeLengthMean > 0 ? std::sqrt(var) / r.edgeLengthMean : 0;
    }
  }

  // Scaled Jacobian of each quad in its own average plane.
  double sjSum = 0, devSum = 0;
  Index corners = 0;
  r.sjMin = r.quads ? 1.0 : 0.0;
  for (Index f = 0; f < q.numFaces(); ++f) {
    if (q.degree(f) != 4) continue;
    const QuadCorners c = quadCorners(q, f);
    const Vec3 *e1 = c.e1, *e2 = c.e2;
    const double sj = quadScaledJacobian(q, f);
    for (int i = 0; i < 4; ++i) {
      const double l = e1[i].norm() * e2[i].norm();
      const double ang = std::atan2(e1[i].cross(e2[i]).norm(), e1[i].dot(e2[i])) * 180.0 / kPi;
      const double dev = l > 0 ? std::fabs(ang - 90.0) : 90.0;
      devSum += dev, ++corners;
      r.angleDevMaxDeg = std::max(r.angleDevMaxDeg, dev);
    }
    r.sjMin = std::min(r.sjMin, sj);
    sjSum += sj;
    if (sj <= 0) ++r.foldedQuads, r.badQuads.push_back(f);
  }
  r.sjMean = r.quads ? sjSum / r.quads : 0;
  r.angleDevMeanDeg = corners ? devSum / corners : 0;

  if (reference) {
    r.hasReference = true;
    const TopologyStats& rt = reference->topology;
    r.refEulerCharacteristic = rt.eulerCharacteristic;
    r.refGenus = rt.genus;
    r.refBoundaryLoops = rt.boundaryLoops;
    r.refComponents = rt.components;
    if (t.eulerCharacteristic != rt.eulerCharacteristic)
      r.topologyMismatch.push_back("euler_characteristic");
    if (t.boundaryLoops != rt.boundaryLoops) r.topologyMismatch.push_back("boundary_loops");
    if (t.components != rt.components) r.topologyMismatch.push_back("components");
    r.topologyMatches = r.topologyMismatch.empty();

    const TriangleBvh& refBvh = reference->bvh;
    const double refDiag = reference->diagonal;

    // Flipped quads: vector area against the reference (pseudo-)normal at the closest point.
    std::vector<char> flipped(q.numFaces(), 0);
    parallelFor(q.numFaces(), options.threads, [&](long f) {
      if (q.degree(f) == 4) flipped[f] = quadAgainstSurface(q, f, refBvh, refDiag);
    });
    r.flippedQuads = static_cast<Index>(std::count(flipped.begin(), flipped.end(), 1));
    for (Index f = 0; f < q.numFaces(); ++f)
      if (flipped[f]) r.badQuads.push_back(f);
    std::sort(r.badQuads.begin(), r.badQuads.end());
    r.badQuads.erase(std::unique(r.badQuads.begin(), r.badQuads.end()), r.badQuads.end());
  }

  auto require = [&](bool ok, const std::string& why) {
    if (!ok) r.reasons.push_back(why);
  };
  require(r.faces > 0, "no faces");
  require(r.faces == 0 || r.nonQuadFaces == 0, std::to_string(r.nonQuadFaces) + " non-quad faces");
  require(r.degenerateFaces == 0, std::to_string(r.degenerateFaces) + " degenerate faces");
  require(t.nonManifoldEdges == 0, std::to_string(t.nonManifoldEdges) + " non-manifold edges");
  require(t.nonManifoldVertices == 0,
          std::to_string(t.nonManifoldVertices) + " non-manifold vertices");
  require(t.inconsistentEdges == 0,
          std::to_string(t.inconsistentEdges) + " inconsistently oriented edges");
  require(r.foldedQuads == 0, std::to_string(r.foldedQuads) + " folded quads");
  if (r.hasReference) {
    require(r.flippedQuads == 0, std::to_string(r.flippedQuads) + " flipped quads");
    std::string mismatch;
    for (const auto& m : r.topologyMismatch) mismatch += (mismatch.empty() ? "" : ", ") + m;
    require(r.topologyMatches, "topology differs from the reference (" + mismatch + ")");
  }
  r.valid = r.reasons.empty();
  using D = QuadCheckOptions::Distances;
  if (reference && options.distances != D::Skip && (r.valid || options.distances != D::IfValid))
    measureDistancesFrom(q, referenced, *reference, options, r);
  return r;
}

}  // namespace

QuadCheckReport checkQuadMesh(const PolyMesh& q, const TriMesh* reference,
                              const QuadCheckOptions& options) {
  if (!reference) return checkAgainst(q, nullptr, options);
  const ReferenceSurface surface(*reference);
  return checkAgainst(q, &surface, options);
}

QuadCheckReport checkQuadMesh(const PolyMesh& q, const ReferenceSurface& reference,
                              const QuadCheckOptions& options) {
  return checkAgainst(q, &reference, options);
}

void measureDistances(const PolyMesh& q, const ReferenceSurface& reference,
                      const QuadCheckOptions& options, QuadCheckReport& r) {
  measureDistancesFrom(q, referencedPositions(q), reference, options, r);
}

}  // namespace rmiq::verify
