// SPDX-License-Identifier: MIT
#include "miqp/grid_problem.h"

#include <algorithm>
#include <cmath>
#include <deque>

#include "mesh/union_find.h"
#include "param/relaxed.h"

namespace rmiq::miqp {
namespace {

using decimate::Rigid;
using decimate::rot90;

inline Index faceOf(Index h) {
  return h / 3;
}
inline Index cornerFrom(Index h) {
  return h;
}  // corner of from(h) in face(h)
inline Index cornerTo(Index h) {
  return 3 * (h / 3) + (h % 3 + 1) % 3;
}  // corner of to(h) in face(h)

void addTerm(solver::LinearRow& row, Index var, double a) {
  if (a != 0) row.terms.emplace_back(var, a);
}

// (R90^r p) as coefficients on (pu, pv): component k of the result = cu * pu + cv * pv.
std::array<double, 2> rotatedRow(int r, int k) {
  const Vec2 eu = rot90(Vec2(1, 0), r), ev = rot90(Vec2(0, 1), r);
  return {k == 0 ? eu.x() : eu.y(), k == 0 ? ev.x() : ev.y()};
}

bool nearIdentity(const Rigid& t, double tol) {
  return t.r == 0 && t.t.lpNorm<Eigen::Infinity>() <= tol;
}
bool nearEqual(const Rigid& a, const Rigid& b, double tol) {
  return a.r == b.r && (a.t - b.t).lpNorm<Eigen::Infinity>() <= tol;
}

}  // namespace

Rigid GridProblem::transition(Index h, const solver::Vector& x) const {
  const Index a = halfedgeArc[h];
  if (a == kInvalid) return {};
  const Rigid arc{arcRotation[a], Vec2(x[tu(a)], x[tv(a)])};
  return arcForward[h] ? arc : arc.inverse();
}

std::vector<Vec2> GridProblem::cornerUV(const solver::Vector& x) const {
  std::vector<Vec2> uv(cornerWedge.size());
  for (size_t c = 0; c < uv.size(); ++c) uv[c] = Vec2(x[u(cornerWedge[c])], x[v(cornerWedge[c])]);
  return uv;
}

std::vector<Index> GridProblem::cornerVertex() const {
  std::vector<Index> v(cornerWedge.size());
  for (size_t c = 0; c < v.size(); ++c) v[c] = wedgeVertex[cornerWedge[c]];
  return v;
}

bool GridProblem::keepsVertexAngles(const std::vector<Vec2>& uv) const {
  const std::vector<int> turns = param::vertexQuarterTurns(
      uv, cornerVertex(), static_cast<Index>(interiorQuarterTurns.size()));
  for (size_t v = 0; v < turns.size(); ++v)
    if (interiorQuarterTurns[v] >= 0 && turns[v] != interiorQuarterTurns[v]) return false;
  return true;
}

double GridProblem::energy(const solver::Vector& x) const {
  return solver::objective(qp, x) + energyConstant;
}

LinearVec2 GridProblem::pathExpression(Index corner, const std::vector<Index>& crossed) const {
  // Start with the corner's own wedge, then apply the inverse transitions from the last crossing
  // back to the first: T_h^-1(p) = R^-r (p - t) for a forward arc, R^r p + t for a backward one.
  LinearVec2 e;
  const Index w = cornerWedge[corner];
  e.u.terms = {{u(w), 1.0}};
  e.v.terms = {{v(w), 1.0}};
  auto rotate = [](LinearVec2& p, int r) {  // p <- R90^r p
    for (int k = 0; k < (r & 3); ++k) {
      LinearVec2 q;
      q.u = p.v;  // (x, y) -> (-y, x)
      for (auto& [var, a] : q.u.terms) a = -a;
      q.u.rhs = -p.v.rhs;
      q.v = p.u;
      p = std::move(q);
    }
  };
  for (auto it = crossed.rbegin(); it != crossed.rend(); ++it) {
    const Index a = halfedgeArc[*it];
    if (a == kInvalid) continue;
    if (arcForward[*it]) {
      addTerm(e.u, tu(a), -1.0);
      addTerm(e.v, tv(a), -1.0);
      rotate(e, 4 - arcRotation[a]);
    } else {
      rotate(e, arcRotation[a]);
      addTerm(e.u, tu(a), 1.0);
      addTerm(e.v, tv(a), 1.0);
    }
  }
  return e;
}

void assembleFaceTerms(GridProblem& g, double alpha, const param::OrientationOptions& orientation,
                       const std::vector<decimate::E3FaceTerm>* e3) {
  const Index F = static_cast<Index>(g.cornerWedge.size()) / 3, n = g.numVariables();
  // ---- E4 (paper Sec. 3.2) ----
  std::vector<Eigen::Triplet<double>> trip;
  g.qp.c = solver::Vector::Zero(n);
  g.energyConstant = 0;
  g.orientationRows.clear();
  g.orientationFaceStart.assign(F + 1, -1);
  for (Index f = 0; f < F; ++f) {
    const Vec2 d[3] = {g.domainUV[3 * f], g.domainUV[3 * f + 1], g.domainUV[3 * f + 2]};
    const Vec2 e1 = d[1] - d[0], e2 = d[2] - d[0];
    const double twoA = e1.x() * e2.y() - e1.y() * e2.x();
    if (!(twoA > 0)) continue;  // M_- is positively oriented; guard anyway
    const double area = 0.5 * twoA;
    Vec2 grad[3];
    for (int i = 0; i < 3; ++i) {
      const Vec2 e = d[(i + 2) % 3] - d[(i + 1) % 3];
      grad[i] = Vec2(-e.y(), e.x()) / twoA;
    }
    Index cu[3], cv[3];
    for (int i = 0; i < 3; ++i)
      cu[i] = g.u(g.cornerWedge[3 * f + i]), cv[i] = g.v(g.cornerWedge[3 * f + i]);
    if (e3) {  // E3 of the face, in its consistent chart at the problem's scale
      const decimate::E3FaceTerm t = decimate::inChart((*e3)[f], g.chartChange[f], g.scale);
      const Index var[6] = {cu[0], cv[0], cu[1], cv[1], cu[2], cv[2]};
      for (int i = 0; i < 6; ++i) {
        g.qp.c[var[i]] += t.gradient[i];
        for (int j = 0; j < 6; ++j) trip.emplace_back(var[i], var[j], t.hessian(i, j));
      }
      g.energyConstant += t.constant;
    }
    // four terms w (a.x - b)^2: du/dx - 1, dv/dy - 1 (weight alpha), du/dy, dv/dx (1 - alpha)
    const struct {
      const Index* var;
      int axis;
      double target, weight;
    } terms[4] = {
        {cu, 0, 1.0, alpha}, {cv, 1, 1.0, alpha}, {cu, 1, 0.0, 1 - alpha}, {cv, 0, 0.0, 1 - alpha}};
    for (const auto& t : terms) {
      if (e3) break;
      const double w = area * t.weight;
      for (int i = 0; i < 3; ++i) {
        const double ai = grad[i][t.axis];
        g.qp.c[t.var[i]] += -2 * w * t.target * ai;
        for (int j = 0; j < 3; ++j)
          trip.emplace_back(t.var[i], t.var[j], 2 * w * ai * grad[j][t.axis]);
      }
      g.energyConstant += w * t.target * t.target;
    }
    // ---- orientation constraints (4) with M_- as the reference shape ----
    const param::TriangleConstraints tc = param::orientationConstraints(
        {d[0], d[1], d[2]}, {cu[0], cu[1], cu[2]}, {cv[0], cv[1], cv[2]}, orientation);
    g.virtualSplits += tc.virtuallySplit;
    g.orientationFaceStart[f] = static_cast<Index>(g.orientationRows.size());
    g.orientationRows.insert(g.orientationRows.end(), tc.rows.begin(), tc.rows.end());
  }
  g.orientationFaceStart[F] = static_cast<Index>(g.orientationRows.size());
  for (Index f = F - 1; f >= 0; --f)  // faces skipped above (never in practice) get empty ranges
    if (g.orientationFaceStart[f] < 0) g.orientationFaceStart[f] = g.orientationFaceStart[f + 1];
  g.qp.Q.resize(n, n);
  g.qp.Q.setFromTriplets(trip.begin(), trip.end());
}

GridProblem buildGridProblem(const decimate::DecimatedMap& minus, const GridProblemOptions& opt) {
  GridProblem g;
  g.scale = opt.scale;
  const Index F = minus.numFaces(), V = minus.numVertices(), H = 3 * F;
  const auto& faces = minus.mesh.mesh.faces;
  const auto& opp = minus.opposite;
  auto vertexAtCorner = [&](Index c) { return faces[c / 3][c % 3]; };

  // ---- the cut graph: the edges off a dual spanning tree, pruned back to the cones ----
  // Dangling cut edges at non-singular interior vertices are dropped (their transition is the
  // identity by the vertex's trivial holonomy), so the cut is a tree connecting the cones plus
  // the loops of the topology and paths to the boundary. On a tree, rounding the cones and
  // then the arc translations one by one only ever implies integer values (unit coefficients).
  std::vector<char> cut(H, 0);
  {
    std::vector<char> seen(F, 0);
    for (Index h = 0; h < H; ++h) cut[h] = opp[h] != kInvalid;
    for (Index root = 0; root < F; ++root) {
      if (seen[root]) continue;
      std::deque<Index> queue{root};
      seen[root] = 1;
      while (!queue.empty()) {
        const Index f = queue.front();
        queue.pop_front();
        for (int i = 0; i < 3; ++i) {
          const Index h = 3 * f + i, o = opp[h];
          if (o == kInvalid || seen[faceOf(o)]) continue;
          seen[faceOf(o)] = 1;
          cut[h] = cut[o] = 0;
          queue.push_back(faceOf(o));
        }
      }
    }
    std::vector<char> keep(V, 0);
    for (Index x = 0; x < V; ++x) keep[x] = minus.cone[x] || minus.feature[x];
    for (Index h = 0; h < H; ++h)
      if (opp[h] == kInvalid) keep[faces[h / 3][h % 3]] = keep[vertexAtCorner(cornerTo(h))] = 1;
    std::vector<std::vector<Index>> cutAtVertex(V);  // canonical halfedges (h < opp)
    std::vector<Index> degree(V, 0);
    for (Index h = 0; h < H; ++h)
      if (cut[h] && h < opp[h]) {
        for (Index x : {faces[h / 3][h % 3], vertexAtCorner(cornerTo(h))})
          cutAtVertex[x].push_back(h), ++degree[x];
      }
    std::vector<Index> leaves;
    for (Index x = 0; x < V; ++x)
      if (degree[x] == 1 && !keep[x]) leaves.push_back(x);
    while (!leaves.empty()) {
      const Index x = leaves.back();
      leaves.pop_back();
      if (degree[x] != 1) continue;
      for (Index h : cutAtVertex[x]) {
        if (!cut[h]) continue;
        cut[h] = cut[opp[h]] = 0;
        for (Index y : {faces[h / 3][h % 3], vertexAtCorner(cornerTo(h))}) {
          --degree[y];
          if (y != x && degree[y] == 1 && !keep[y]) leaves.push_back(y);
        }
        break;
      }
    }
  }

  // ---- consistent charts across the uncut edges (per component) ----
  g.chartChange.assign(F, Rigid{});
  std::vector<Index> component(F, kInvalid);
  Index numComponents = 0;
  double extent = 1;
  for (const Vec2& p : minus.mesh.uv) extent = std::max(extent, p.lpNorm<Eigen::Infinity>());
  for (Index root = 0; root < F; ++root) {
    if (component[root] != kInvalid) continue;
    std::deque<Index> queue{root};
    component[root] = numComponents;
    while (!queue.empty()) {
      const Index f = queue.front();
      queue.pop_front();
      for (int i = 0; i < 3; ++i) {
        const Index h = 3 * f + i, o = opp[h];
        if (o == kInvalid || cut[h] || component[faceOf(o)] != kInvalid) continue;
        const Index n = faceOf(o);
        component[n] = numComponents;
        g.chartChange[n] = g.chartChange[f].after(minus.transition[h].inverse());
        queue.push_back(n);
      }
    }
    ++numComponents;
  }
  std::vector<Vec2> uv0(H);  // consistent charts, unscaled
  for (Index c = 0; c < H; ++c) uv0[c] = g.chartChange[c / 3](minus.mesh.uv[c]);
  for (Index f = 0; f < F; ++f)
    extent = std::max(extent, g.chartChange[f].t.lpNorm<Eigen::Infinity>());
  const double tol = opt.identityTolerance * extent;

  // ---- inner edges and wedges ----
  std::vector<Rigid> consistent(H);  // transition in consistent charts
  UnionFind corners(H);
  for (Index h = 0; h < H; ++h) {
    const Index o = opp[h];
    if (o == kInvalid) continue;
    consistent[h] = g.chartChange[faceOf(o)]
                        .after(minus.transition[h])
                        .after(g.chartChange[faceOf(h)].inverse());
    if (!cut[h] && !nearIdentity(consistent[h], tol))
      cut[h] = cut[o] = 1;  // not expected: keep it a cut
  }
  for (Index h = 0; h < H; ++h) {
    const Index o = opp[h];
    if (o == kInvalid || cut[h]) continue;
    corners.unite(cornerFrom(h), cornerTo(o));
    corners.unite(cornerTo(h), cornerFrom(o));
  }
  g.cornerWedge.assign(H, kInvalid);
  {
    std::vector<Index> wedgeOfRoot(H, kInvalid);
    for (Index c = 0; c < H; ++c) {
      const Index r = corners.find(c);
      if (wedgeOfRoot[r] == kInvalid) {
        wedgeOfRoot[r] = g.numWedges++;
        g.wedgeVertex.push_back(vertexAtCorner(c));
      }
      g.cornerWedge[c] = wedgeOfRoot[r];
    }
  }

  // ---- arcs: cut edges chained through regular interior vertices with two cut edges ----
  std::vector<char> boundaryVertex(V, 0);
  std::vector<Index> cutDegree(V, 0);
  for (Index h = 0; h < H; ++h) {
    if (opp[h] == kInvalid)
      boundaryVertex[faces[h / 3][h % 3]] = boundaryVertex[vertexAtCorner(cornerTo(h))] = 1;
    if (cut[h] && h < opp[h])
      ++cutDegree[faces[h / 3][h % 3]], ++cutDegree[vertexAtCorner(cornerTo(h))];
  }
  std::vector<Index> edgeIds;  // canonical cut halfedges (h < opp)
  std::vector<Index> edgeIdOf(H, kInvalid);
  for (Index h = 0; h < H; ++h)
    if (cut[h] && h < opp[h])
      edgeIdOf[h] = edgeIdOf[opp[h]] = static_cast<Index>(edgeIds.size()), edgeIds.push_back(h);
  g.cutEdges = static_cast<Index>(edgeIds.size());
  std::vector<std::vector<Index>> cutAt(V);
  for (Index e = 0; e < static_cast<Index>(edgeIds.size()); ++e) {
    const Index h = edgeIds[e];
    cutAt[faces[h / 3][h % 3]].push_back(e);
    cutAt[vertexAtCorner(cornerTo(h))].push_back(e);
  }
  // Merge pairs into chains; the orientation of each edge relative to its arc is resolved after.
  std::vector<std::vector<std::pair<Index, char>>> link(edgeIds.size());  // (other edge, reversed)
  for (Index x = 0; x < V; ++x) {
    if (cutDegree[x] != 2 || boundaryVertex[x] || minus.cone[x] || minus.feature[x]) continue;
    const Index e1 = cutAt[x][0], e2 = cutAt[x][1];
    if (e1 == e2) continue;
    const Index h1 = edgeIds[e1], h2 = edgeIds[e2];
    char reversed;
    if (nearEqual(consistent[h1], consistent[h2], tol))
      reversed = 0;
    else if (nearEqual(consistent[h1], consistent[opp[h2]], tol))
      reversed = 1;
    else
      continue;  // not the same transition (should not happen): keep separate variables
    link[e1].push_back({e2, reversed});
    link[e2].push_back({e1, reversed});
  }
  std::vector<Index> arcOfEdge(edgeIds.size(), kInvalid);
  std::vector<char> reversedInArc(edgeIds.size(), 0);
  for (Index e = 0; e < static_cast<Index>(edgeIds.size()); ++e) {
    if (arcOfEdge[e] != kInvalid) continue;
    const Index a = g.numArcs++;
    g.arcRotation.push_back(consistent[edgeIds[e]].r);
    g.arcTranslation.push_back(consistent[edgeIds[e]].t * opt.scale);
    std::vector<Index> stack{e};
    arcOfEdge[e] = a;
    while (!stack.empty()) {
      const Index x = stack.back();
      stack.pop_back();
      for (auto [y, rev] : link[x]) {
        if (arcOfEdge[y] != kInvalid) continue;
        const char r = static_cast<char>(reversedInArc[x] ^ rev);
        // A reversed partner must carry the inverse transition; for r = 2 both agree anyway.
        arcOfEdge[y] = a, reversedInArc[y] = r;
        stack.push_back(y);
      }
    }
  }
  g.halfedgeArc.assign(H, kInvalid);
  g.arcForward.assign(H, 0);
  for (Index e = 0; e < static_cast<Index>(edgeIds.size()); ++e) {
    const Index h = edgeIds[e];
    g.halfedgeArc[h] = g.halfedgeArc[opp[h]] = arcOfEdge[e];
    g.arcForward[h] = !reversedInArc[e];
    g.arcForward[opp[h]] = reversedInArc[e];
  }

  // ---- equalities ----
  const Index n = g.numVariables();
  auto& eq = g.qp.equalities;
  for (Index h : edgeIds) {
    const Index a = g.halfedgeArc[h];
    const int r = g.arcRotation[a];
    // forward: wedge on opp side = R p + t; backward: the other way round.
    const Index corners2[2][2] = {{cornerFrom(h), cornerTo(opp[h])},
                                  {cornerTo(h), cornerFrom(opp[h])}};
    for (const auto& pair : corners2) {
      Index src = g.cornerWedge[pair[0]], dst = g.cornerWedge[pair[1]];
      if (!g.arcForward[h]) std::swap(src, dst);
      for (int k = 0; k < 2; ++k) {
        solver::LinearRow row;
        addTerm(row, 2 * dst + k, 1.0);
        const auto rr = rotatedRow(r, k);
        addTerm(row, g.u(src), -rr[0]);
        addTerm(row, g.v(src), -rr[1]);
        addTerm(row, k == 0 ? g.tu(a) : g.tv(a), -1.0);
        eq.push_back(std::move(row));
      }
    }
  }
  UnionFind isoClass(n);
  std::vector<char> onFeatureLine(n, 0);
  for (Index h = 0; h < H; ++h) {
    if (!minus.featureHalfedge[h]) continue;
    ++g.featureEdges;
    const Vec2 d = uv0[cornerTo(h)] - uv0[cornerFrom(h)];
    const int k = std::fabs(d.x()) < std::fabs(d.y()) ? 0 : 1;  // the constant coordinate
    // A feature the relaxed stage had to release (not on an iso-line) stays free.
    if (std::fabs(d[k]) > opt.featureAxisTolerance * std::max(std::fabs(d[1 - k]), 1e-300))
      continue;
    const Index va = 2 * g.cornerWedge[cornerFrom(h)] + k, vb = 2 * g.cornerWedge[cornerTo(h)] + k;
    if (va == vb) continue;
    solver::LinearRow row;
    addTerm(row, va, 1.0);
    addTerm(row, vb, -1.0);
    eq.push_back(std::move(row));
    isoClass.unite(va, vb);
    onFeatureLine[va] = onFeatureLine[vb] = 1;
  }

  // ---- the variables of M_- itself ----
  g.domainUV.resize(H);
  for (Index c = 0; c < H; ++c) g.domainUV[c] = uv0[c] * opt.scale;
  g.domainX = solver::Vector::Zero(n);
  for (Index c = 0; c < H; ++c) {
    g.domainX[g.u(g.cornerWedge[c])] = g.domainUV[c].x();
    g.domainX[g.v(g.cornerWedge[c])] = g.domainUV[c].y();
  }
  for (Index a = 0; a < g.numArcs; ++a)
    g.domainX[g.tu(a)] = g.arcTranslation[a].x(), g.domainX[g.tv(a)] = g.arcTranslation[a].y();

  // ---- integer variables ----
  std::vector<int> cls(n, -1);
  std::vector<Index> firstWedge(V, kInvalid);
  for (Index w = 0; w < g.numWedges; ++w)
    if (firstWedge[g.wedgeVertex[w]] == kInvalid) firstWedge[g.wedgeVertex[w]] = w;
  for (Index x = 0; x < V; ++x)
    if ((minus.cone[x] || minus.feature[x]) && firstWedge[x] != kInvalid)
      cls[g.u(firstWedge[x])] = cls[g.v(firstWedge[x])] = 0;
  {
    std::vector<char> classTaken(
        n, 0);  // iso class already represented (by a vertex or a line variable)
    for (Index k = 0; k < 2 * g.numWedges; ++k)
      if (cls[k] == 0 && onFeatureLine[k]) classTaken[isoClass.find(k)] = 1;
    for (Index k = 0; k < 2 * g.numWedges; ++k) {
      if (!onFeatureLine[k] || classTaken[isoClass.find(k)]) continue;
      classTaken[isoClass.find(k)] = 1;
      cls[k] = 1;
    }
  }
  for (Index a = 0; a < g.numArcs; ++a) cls[g.tu(a)] = cls[g.tv(a)] = 2;
  for (Index k = 0; k < n; ++k)
    if (cls[k] >= 0) g.integerVariables.push_back(k), g.integerClass.push_back(cls[k]);

  // ---- anchors: one per component (translations are a symmetry of E4) ----
  {
    std::vector<char> anchored(numComponents, 0);
    auto anchor = [&](Index var, double value) {
      solver::LinearRow row;
      addTerm(row, var, 1.0);
      row.rhs = value;
      eq.push_back(std::move(row));
    };
    std::vector<Index> wedgeComponent(g.numWedges, kInvalid);
    for (Index c = 0; c < H; ++c) wedgeComponent[g.cornerWedge[c]] = component[c / 3];
    for (int pass = 0; pass < 3; ++pass)
      for (Index w = 0; w < g.numWedges; ++w) {
        const Index comp = wedgeComponent[w];
        if (anchored[comp]) continue;
        const bool intU = cls[g.u(w)] == 0 || onFeatureLine[g.u(w)],
                   intV = cls[g.v(w)] == 0 || onFeatureLine[g.v(w)];
        if (pass == 0 && !(cls[g.u(w)] == 0)) continue;  // a cone or feature vertex
        if (pass == 1 && !(intU || intV)) continue;      // a feature line
        anchored[comp] = 1;
        const double du = g.domainX[g.u(w)], dv = g.domainX[g.v(w)];
        // multiples of 4: consistent with rounding on the lattices Z, 2Z and 4Z
        // (branch_and_bound.cpp)
        anchor(g.u(w), intU ? 4 * std::round(du / 4) : du);
        anchor(g.v(w), intV ? 4 * std::round(dv / 4) : dv);
      }
  }

  assembleFaceTerms(g, opt.alpha, opt.orientation, opt.e3);
  g.e3 = opt.e3 != nullptr;
  {
    g.interiorQuarterTurns = param::vertexQuarterTurns(g.domainUV, g.cornerVertex(), V);
    std::vector<char> boundary(V, 0);
    for (Index h = 0; h < H; ++h)
      if (opp[h] == kInvalid)
        boundary[faces[h / 3][h % 3]] = boundary[vertexAtCorner(cornerTo(h))] = 1;
    for (Index v = 0; v < V; ++v)
      if (boundary[v]) g.interiorQuarterTurns[v] = -1;
  }
  return g;
}

}  // namespace rmiq::miqp
