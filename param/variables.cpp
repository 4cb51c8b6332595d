// SPDX-License-Identifier: MIT
#include "param/variables.h"

#include <algorithm>
#include <cmath>

#include "field/field_geometry.h"
#include "mesh/error.h"

namespace rmiq::param {
namespace {

// (R90^r p) expressed on the variables of p: coefficient of (pu, pv) for the u and v rows.
void rotationRows(int r, double cu[2], double cv[2]) {
  switch (r & 3) {
    case 0: cu[0] = 1, cu[1] = 0, cv[0] = 0, cv[1] = 1; break;    // (u, v)
    case 1: cu[0] = 0, cu[1] = -1, cv[0] = 1, cv[1] = 0; break;   // (-v, u)
    case 2: cu[0] = -1, cu[1] = 0, cv[0] = 0, cv[1] = -1; break;  // (-u, -v)
    default: cu[0] = 0, cu[1] = 1, cv[0] = -1, cv[1] = 0; break;  // (v, -u)
  }
}

}  // namespace

ParamVariables buildVariables(const TriMesh& mesh, const Connectivity& conn, const field::FeatureGraph& features,
                              const field::CrossField& cross, const field::Singularities& sing,
                              const field::ChartLayout& layout, const VariableOptions& options) {
  ParamVariables pv;
  pv.numWedges = layout.numWedges();
  pv.numArcs = static_cast<Index>(layout.arcs.size());
  const Index nf = mesh.numFaces();
  pv.chartAngle.resize(nf);
  for (Index f = 0; f < nf; ++f) pv.chartAngle[f] = cross.angle[f] + layout.faceRotation[f] * field::kHalfPi;
  auto wedge = [&](Index corner) { return layout.cornerWedge[corner]; };

  // Transitions: every interior cut edge once, from its forward (left) halfedge:
  // position in the right face = R^{r_a} (position in the left face) + t_a, at both endpoints.
  for (Index a = 0; a < pv.numArcs; ++a) {
    const field::CutArc& arc = layout.arcs[a];
    double cu[2], cv[2];
    rotationRows(arc.rotation, cu, cv);
    for (Index h : arc.halfedges) {
      const Index o = conn.opposite(h);
      RMIQ_ASSERT(o != kInvalid);
      const Index pairs[2][2] = {{h, Connectivity::next(o)}, {Connectivity::next(h), o}};  // (left, right) corners
      for (const auto& p : pairs) {
        const Index wl = wedge(p[0]), wr = wedge(p[1]);
        pv.transitions.push_back({{{pv.u(wr), 1}, {pv.u(wl), -cu[0]}, {pv.v(wl), -cu[1]}, {pv.tu(a), -1}}, 0});
        pv.transitions.push_back({{{pv.v(wr), 1}, {pv.u(wl), -cv[0]}, {pv.v(wl), -cv[1]}, {pv.tv(a), -1}}, 0});
      }
    }
  }

  // isInteger[i] = 1 + class (see integerClass), 0 for continuous variables.
  std::vector<char> isInteger(pv.numVariables(), 0);
  auto markInteger = [&](Index i, int cls) {
    if (!isInteger[i] || isInteger[i] > cls + 1) isInteger[i] = static_cast<char>(cls + 1);
  };
  for (Index a = 0; a < pv.numArcs; ++a) markInteger(pv.tu(a), 2), markInteger(pv.tv(a), 2);

  // Features: the field is aligned with every feature edge; the edge keeps u or v constant.
  if (options.featuresOnIsoLines && !features.edges.empty()) {
    const field::FieldGeometry geo = field::computeFieldGeometry(mesh, conn);
    // Per face side of a feature edge: which coordinate the edge keeps constant, and how far
    // the edge is from that chart axis. Two feature edges of one face on the same constant
    // coordinate would force the face flat (all three corners on one iso-line): only the
    // better aligned one is kept (noise creases and acute feature corners do this).
    struct Side {
      Index h;
      bool alongU;
      double deviation;
    };
    std::vector<std::vector<Side>> perFace(nf);
    for (Index e : features.edges) {
      const Index h0 = conn.edgeHalfedge(e);
      for (Index h : {h0, conn.opposite(h0)}) {
        if (h == kInvalid) continue;
        const double d = geo.alpha[h] - pv.chartAngle[Connectivity::face(h)];
        const bool alongU = std::fabs(std::cos(d)) >= std::fabs(std::sin(d));
        perFace[Connectivity::face(h)].push_back({h, alongU, alongU ? std::fabs(std::sin(d)) : std::fabs(std::cos(d))});
      }
    }
    for (Index f = 0; f < nf; ++f) {
      for (const Side& side : perFace[f]) {
        bool keep = true;
        for (const Side& other : perFace[f])
          if (other.h != side.h && other.alongU == side.alongU &&
              (other.deviation < side.deviation || (other.deviation == side.deviation && other.h < side.h)))
            keep = false;
        if (!keep) {
          ++pv.featureConflicts;
          continue;
        }
        const Index wa = wedge(side.h), wb = wedge(Connectivity::next(side.h));
        const Index ca = side.alongU ? pv.v(wa) : pv.u(wa), cb = side.alongU ? pv.v(wb) : pv.u(wb);
        pv.featureLines.push_back({{{ca, 1}, {cb, -1}}, 0});
        pv.featureLineOnBoundary.push_back(conn.isBoundaryHalfedge(side.h));
        markInteger(ca, 1);  // the iso-value of the feature line
        ++(side.alongU ? pv.featureEdgesOnU : pv.featureEdgesOnV);
      }
    }
  }

  // Cones and feature vertices are fixed points of the map: integer in every wedge.
  std::vector<char> special(mesh.numVertices(), 0);
  for (const field::Cone& c : sing.cones) special[c.vertex] = 1;
  for (Index v : sing.featureVertices) special[v] = 1;
  for (Index c = 0; c < 3 * nf; ++c)
    if (special[conn.from(c)]) markInteger(pv.u(wedge(c)), 0), markInteger(pv.v(wedge(c)), 0);

  // One anchor per component (faces reached from a dual-tree root): a cone or feature vertex
  // if the component has one, else the root face's first corner.
  std::vector<Index> component(nf, kInvalid);
  std::vector<Index> roots;
  for (Index f = 0; f < nf; ++f)
    if (layout.dualTreeParent[f] == kInvalid) component[f] = static_cast<Index>(roots.size()), roots.push_back(f);
  for (bool changed = true; changed;) {  // propagate along the tree (parents before children not assumed)
    changed = false;
    for (Index f = 0; f < nf; ++f) {
      if (component[f] != kInvalid) continue;
      const Index parentFace = Connectivity::face(conn.opposite(layout.dualTreeParent[f]));
      if (component[parentFace] != kInvalid) component[f] = component[parentFace], changed = true;
    }
  }
  pv.anchorWedges.assign(roots.size(), kInvalid);
  for (size_t k = 0; k < roots.size(); ++k) pv.anchorWedges[k] = wedge(3 * roots[k]);
  std::vector<char> anchoredBySpecial(roots.size(), 0);
  for (Index c = 0; c < 3 * nf; ++c) {
    const Index comp = component[Connectivity::face(c)];
    if (special[conn.from(c)] && !anchoredBySpecial[comp]) anchoredBySpecial[comp] = 1, pv.anchorWedges[comp] = wedge(c);
  }
  for (Index w : pv.anchorWedges) {
    pv.anchors.push_back({{{pv.u(w), 1}}, 0});
    pv.anchors.push_back({{{pv.v(w), 1}}, 0});
  }
  for (Index i = 0; i < pv.numVariables(); ++i)
    if (isInteger[i]) pv.integerVariables.push_back(i), pv.integerClass.push_back(isInteger[i] - 1);
  return pv;
}

std::vector<Vec2> cornerUVs(const field::ChartLayout& layout, const ParamVariables& vars, const solver::Vector& x) {
  std::vector<Vec2> uv(layout.cornerWedge.size());
  for (size_t c = 0; c < uv.size(); ++c) {
    const Index w = layout.cornerWedge[c];
    uv[c] = Vec2(x[vars.u(w)], x[vars.v(w)]);
  }
  return uv;
}

}  // namespace rmiq::param
