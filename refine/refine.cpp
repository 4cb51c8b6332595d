// SPDX-License-Identifier: MIT
#include "refine/refine.h"

#include <algorithm>
#include <cmath>

#include "param/relaxed.h"

namespace rmiq::refine {
namespace {

using decimate::Rigid;

// A triangulation carrying a map: per corner the domain point (consistent chart of its M_-
// face, grid units) and the current map value, per halfedge the opposite and the (integer)
// transition of the map, per face its parent in M_- and the parent barycentrics of its corners.
struct Level {
  std::vector<std::array<Index, 3>> faces;
  std::vector<Vec2> domain, value;
  std::vector<Index> opposite;
  std::vector<Rigid> transition;
  std::vector<char> feature;
  std::vector<char> fixedVertex;  // cones and feature corners
  std::vector<Index> parent;
  std::vector<std::array<Vec3, 3>> bary;
  Index numVertices = 0;
};

// 1:4 split. Child k of face f is 4f + k: 0 (v0, m01, m20), 1 (m01, v1, m12), 2 (m20, m12, v2),
// 3 (m01, m12, m20). Parent edge i becomes a first piece (from corner i) and a second piece.
Level subdivide(const Level& L) {
  const Index F = static_cast<Index>(L.faces.size());
  Level out;
  out.numVertices = L.numVertices;
  std::vector<Index> mid(3 * F, kInvalid);
  for (Index h = 0; h < 3 * F; ++h) {
    if (mid[h] != kInvalid) continue;
    mid[h] = out.numVertices++;
    if (L.opposite[h] != kInvalid) mid[L.opposite[h]] = mid[h];
  }
  out.fixedVertex = L.fixedVertex;
  out.fixedVertex.resize(out.numVertices, 0);
  out.faces.resize(4 * F);
  out.domain.resize(12 * F), out.value.resize(12 * F);
  out.opposite.assign(12 * F, kInvalid);
  out.transition.assign(12 * F, Rigid{});
  out.feature.assign(12 * F, 0);
  out.parent.resize(4 * F), out.bary.resize(4 * F);
  static const int corner[4][3] = {
      {0, 3, 5}, {3, 1, 4}, {5, 4, 2}, {3, 4, 5}};  // 0-2 corners, 3-5 mids 01, 12, 20
  static const int firstPiece[3][2] = {{0, 0}, {1, 1}, {2, 2}},
                   secondPiece[3][2] = {{1, 0}, {2, 1}, {0, 2}};
  for (Index f = 0; f < F; ++f) {
    Index vid[6];
    Vec2 dom[6], val[6];
    Vec3 b[6];
    for (int i = 0; i < 3; ++i) {
      vid[i] = L.faces[f][i], dom[i] = L.domain[3 * f + i], val[i] = L.value[3 * f + i],
      b[i] = L.bary[f][i];
      const int j = (i + 1) % 3;
      vid[3 + i] = mid[3 * f + i];
      dom[3 + i] = 0.5 * (L.domain[3 * f + i] + L.domain[3 * f + j]);
      val[3 + i] = 0.5 * (L.value[3 * f + i] + L.value[3 * f + j]);
      b[3 + i] = 0.5 * (L.bary[f][i] + L.bary[f][j]);
    }
    for (int k = 0; k < 4; ++k) {
      const Index c = 4 * f + k;
      out.parent[c] = L.parent[f];
      for (int j = 0; j < 3; ++j) {
        out.faces[c][j] = vid[corner[k][j]];
        out.domain[3 * c + j] = dom[corner[k][j]];
        out.value[3 * c + j] = val[corner[k][j]];
        out.bary[c][j] = b[corner[k][j]];
      }
    }
    // interior edges: (k0 j1, k3 j2), (k1 j2, k3 j0), (k2 j0, k3 j1)
    auto pair = [&](Index a, Index c) { out.opposite[a] = c, out.opposite[c] = a; };
    pair(3 * (4 * f + 0) + 1, 3 * (4 * f + 3) + 2);
    pair(3 * (4 * f + 1) + 2, 3 * (4 * f + 3) + 0);
    pair(3 * (4 * f + 2) + 0, 3 * (4 * f + 3) + 1);
  }
  for (Index f = 0; f < F; ++f)
    for (int i = 0; i < 3; ++i) {
      const Index h = 3 * f + i, o = L.opposite[h];
      const Index first = 3 * (4 * f + firstPiece[i][0]) + firstPiece[i][1];
      const Index second = 3 * (4 * f + secondPiece[i][0]) + secondPiece[i][1];
      for (Index piece : {first, second})
        out.transition[piece] = L.transition[h], out.feature[piece] = L.feature[h];
      if (o == kInvalid) continue;
      const Index g = o / 3, io = o % 3;
      out.opposite[first] = 3 * (4 * g + secondPiece[io][0]) + secondPiece[io][1];
      out.opposite[second] = 3 * (4 * g + firstPiece[io][0]) + firstPiece[io][1];
    }
  return out;
}

double maxEdge(const Level& L) {
  double m = 0;
  for (size_t f = 0; f < L.faces.size(); ++f)
    for (int i = 0; i < 3; ++i)
      m = std::max(m, (L.value[3 * f + i] - L.value[3 * f + (i + 1) % 3]).norm());
  return m;
}

void addRow(std::vector<solver::LinearRow>& rows,
            std::initializer_list<std::pair<Index, double>> terms, double rhs) {
  solver::LinearRow r;
  for (auto t : terms)
    if (t.second != 0) r.terms.push_back(t);
  r.rhs = rhs;
  rows.push_back(std::move(r));
}

}  // namespace

RefinedMap refineMap(const decimate::DecimatedMap& minus, const miqp::IntegerGridMap& integer,
                     const RefineOptions& opt) {
  RefinedMap out;
  const miqp::GridProblem& g = integer.problem;
  const Index F = minus.numFaces();
  Level L;
  L.faces = minus.mesh.mesh.faces;
  L.domain = g.domainUV;
  L.value = integer.cornerUV;
  L.opposite = minus.opposite;
  L.transition.resize(3 * F);
  for (Index h = 0; h < 3 * F; ++h) L.transition[h] = g.transition(h, integer.x);
  L.feature = minus.featureHalfedge;
  L.fixedVertex = minus.singular;
  L.numVertices = minus.numVertices();
  L.parent.resize(F), L.bary.resize(F);
  for (Index f = 0; f < F; ++f)
    L.parent[f] = f, L.bary[f] = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  while (out.levels < opt.maxLevels && maxEdge(L) > opt.maxEdge &&
         4 * L.faces.size() <= static_cast<size_t>(opt.maxFaces)) {
    L = subdivide(L);
    ++out.levels;
  }
  if (out.levels == 0) {
    out.message = "no edge longer than the limit";
    return out;
  }

  // ---- the problem on the finer triangulation: one u, v per corner ----
  const Index Ff = static_cast<Index>(L.faces.size());
  miqp::GridProblem p;
  p.numWedges = 3 * Ff;
  p.cornerWedge.resize(3 * Ff);
  for (Index c = 0; c < 3 * Ff; ++c) p.cornerWedge[c] = c;
  p.domainUV = L.domain;
  miqp::assembleFaceTerms(p, opt.alpha, {});
  auto& eq = p.qp.equalities;
  for (Index h = 0; h < 3 * Ff; ++h) {
    const Index o = L.opposite[h];
    const Index from = h, to = 3 * (h / 3) + (h % 3 + 1) % 3;
    if (o != kInvalid && h < o) {
      // corners across the edge: value(opp side) = T(value(this side)), T integer and fixed
      const Index oFrom = o, oTo = 3 * (o / 3) + (o % 3 + 1) % 3;
      const Rigid& T = L.transition[h];
      const Vec2 eu = decimate::rot90(Vec2(1, 0), T.r), ev = decimate::rot90(Vec2(0, 1), T.r);
      for (auto [src, dst] : {std::pair<Index, Index>{from, oTo}, {to, oFrom}})
        for (int k = 0; k < 2; ++k)
          addRow(eq,
                 {{2 * dst + k, 1.0},
                  {2 * src, -(k == 0 ? eu.x() : eu.y())},
                  {2 * src + 1, -(k == 0 ? ev.x() : ev.y())}},
                 T.t[k]);
    }
    if (L.feature[h]) {  // on an integer iso-line: keep the coordinate M_int gives it there
      const Vec2 d = L.value[to] - L.value[from];
      const int k = std::fabs(d.x()) < std::fabs(d.y()) ? 0 : 1;
      if (d[k] == 0)
        for (Index c : {from, to}) addRow(eq, {{2 * c + k, 1.0}}, L.value[c][k]);
    }
  }
  for (Index c = 0; c < 3 * Ff; ++c)
    if (L.fixedVertex[L.faces[c / 3][c % 3]])
      for (int k = 0; k < 2; ++k) addRow(eq, {{2 * c + k, 1.0}}, L.value[c][k]);

  miqp::ActiveFaces active;
  const solver::QpResult r = miqp::solveRelaxation(p, {}, {}, opt.qp, &active);
  if (r.status != solver::QpStatus::Optimal) {
    out.message = std::string("re-optimisation: ") + solver::toString(r.status) + " " + r.message;
    return out;
  }
  std::vector<Vec2> uv = p.cornerUV(r.x);
  // fixed values exactly as in M_int (the elimination reproduces them; guard against round-off)
  for (Index c = 0; c < 3 * Ff; ++c)
    if (L.fixedVertex[L.faces[c / 3][c % 3]]) uv[c] = L.value[c];
  if (!param::countFlips(uv).faces.empty()) {
    out.message = "re-optimisation flips a triangle";
    return out;
  }
  out.ok = true;
  out.energy = p.energy(r.x);
  out.map.mesh.faces = L.faces;
  out.map.mesh.positions.assign(L.numVertices, Vec3::Zero());
  for (Index f = 0; f < Ff; ++f)  // vertices on the input surface through the decimation maps
    for (int i = 0; i < 3; ++i)
      out.map.mesh.positions[L.faces[f][i]] =
          decimate::locateOnInput(minus, L.parent[f], L.bary[f][i]).position;
  out.map.uv = std::move(uv);
  out.parentFace = L.parent;
  out.parentBary = L.bary;
  return out;
}

}  // namespace rmiq::refine
