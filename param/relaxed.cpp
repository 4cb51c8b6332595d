// SPDX-License-Identifier: MIT
#include "param/relaxed.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "mesh/error.h"
#include "mesh/predicates.h"
#include "mesh/two_threads.h"
#include "solver/elimination.h"

namespace rmiq::param {

namespace {

// Drops the feature-line rows i with drop(i); returns how many.
template <class Drop>
Index releaseFeatureLines(ParamVariables& vars, Drop&& drop) {
  std::vector<solver::LinearRow> kept;
  std::vector<char> keptBoundary;
  for (size_t i = 0; i < vars.featureLines.size(); ++i) {
    if (drop(i)) continue;
    kept.push_back(vars.featureLines[i]);
    keptBoundary.push_back(vars.featureLineOnBoundary[i]);
  }
  const Index dropped = static_cast<Index>(vars.featureLines.size() - kept.size());
  vars.featureLines = std::move(kept);
  vars.featureLineOnBoundary = std::move(keptBoundary);
  vars.featureConflicts += dropped;
  return dropped;
}

// Drops the feature-line rows through a vertex v with releasedVertex[v], by mesh vertex: a line
// may constrain another wedge of the vertex (across a seam) than a given triangle's own corner.
Index releaseFeatureLinesAt(ParamVariables& vars, const field::ChartLayout& layout,
                            const std::vector<char>& releasedVertex) {
  return releaseFeatureLines(vars, [&](size_t i) {
    for (auto [k, a] : vars.featureLines[i].terms)
      if (k < 2 * vars.numWedges && releasedVertex[layout.wedgeVertex[k / 2]]) return true;
    return false;
  });
}

// Feature lines can make a triangle impossible to orient, found exactly after eliminating the
// equalities, before any solve:
//  - they pin all three corners to one iso-line (two feature curves that the field makes the
//    same iso-line, one triangle apart): its u or v rows coincide;
//  - its own orientation constraints (4) cannot hold together with them (an acute triangle
//    between two feature curves that must meet at a right angle, noise creases).
// The feature-line rows through such a triangle's vertices are dropped (by vertex: a line may
// constrain another wedge of the vertex, across a seam, than the triangle's own corner).
void dropInfeasibleFeatureLines(const TriMesh& mesh, const field::ChartLayout& layout,
                                const std::vector<double>& faceEdgeLength,
                                const RelaxedOptions& options, ParamVariables& vars) {
  for (int pass = 0; pass < 8 && !vars.featureLines.empty(); ++pass) {
    std::vector<solver::LinearRow> rows = vars.transitions;
    rows.insert(rows.end(), vars.featureLines.begin(), vars.featureLines.end());
    rows.insert(rows.end(), vars.anchors.begin(), vars.anchors.end());
    const solver::AffineSubstitution sub = solver::eliminateEqualities(vars.numVariables(), rows);
    if (!sub.consistent) return;  // the solver reports it
    const Eigen::SparseMatrix<double, Eigen::RowMajor> T = sub.T;
    auto sameRow = [&](Index a, Index b) {
      if (sub.x0[a] != sub.x0[b] || T.row(a).nonZeros() != T.row(b).nonZeros()) return false;
      Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator ia(T, a), ib(T, b);
      for (; ia && ib; ++ia, ++ib)
        if (ia.col() != ib.col() || ia.value() != ib.value()) return false;
      return true;
    };
    std::vector<char> onFeature(mesh.numVertices(), 0), release(mesh.numVertices(), 0);
    for (const solver::LinearRow& row : vars.featureLines)
      for (auto [k, a] : row.terms)
        if (k < 2 * vars.numWedges) onFeature[layout.wedgeVertex[k / 2]] = 1;
    // Each triangle's test on its own (a small interior point each: Input_wheel's 14107 sharp
    // edges, about 1.4 s a pass), the even and the odd ones on two threads.
    std::vector<char> badFace(mesh.numFaces(), 0);
    auto test = [&](Index parity) {
      for (Index f = parity; f < mesh.numFaces(); f += 2) {
        const auto& fv = mesh.faces[f];
        if (!onFeature[fv[0]] && !onFeature[fv[1]] && !onFeature[fv[2]]) continue;
        Index w[3];
        for (int i = 0; i < 3; ++i) w[i] = layout.cornerWedge[3 * f + i];
        bool bad = false;
        for (int coord = 0; coord < 2; ++coord) {
          auto var = [&](int i) { return coord ? vars.v(w[i]) : vars.u(w[i]); };
          bad = bad || (sameRow(var(0), var(1)) && sameRow(var(1), var(2)));
        }
        if (!bad && options.orientationConstraints) {
          const TriangleConstraints tc =
              orientationConstraints(mesh, layout, vars, f, faceEdgeLength[f], options.orientation);
          bad = !solver::feasibleWithEqualities(sub, T, tc.rows, options.qp);
        }
        badFace[f] = bad;
      }
    };
    onTwoThreads([&] { test(0); }, [&] { test(1); });
    bool any = false;
    for (Index f = 0; f < mesh.numFaces(); ++f) {
      if (!badFace[f]) continue;
      for (Index v : mesh.faces[f]) release[v] = 1;
      any = true;
    }
    if (!any) return;
    // none dropped: impossible for another reason, left to the solver
    if (releaseFeatureLinesAt(vars, layout, release) == 0) return;
  }
}

}  // namespace

ParamProblem buildParamProblem(const TriMesh& mesh, const Connectivity& conn,
                               const field::FeatureGraph& features, const field::CrossField& field,
                               const field::Singularities& sing, const field::ChartLayout& layout,
                               const RelaxedOptions& options) {
  ParamProblem p;
  p.vars = buildVariables(mesh, conn, features, field, sing, layout, options.variables);
  const Index nf = mesh.numFaces();
  p.faceEdgeLength.resize(nf);
  const SizingOptions& s = options.sizing;
  const double uniform =
      s.edgeLength > 0 ? s.edgeLength : s.edgeRel * boundingBoxDiagonal(mesh.positions);
  if (!(uniform > 0) && s.vertexSizing.empty())
    throw Error(ErrorCode::Usage, "the target edge length must be positive");
  for (Index f = 0; f < nf; ++f) {
    if (s.vertexSizing.empty()) {
      p.faceEdgeLength[f] = uniform;
      continue;
    }
    double h = 0;
    for (Index v : mesh.faces[f]) h += s.vertexSizing[v] / 3.0;
    if (!(h > 0))
      throw Error(ErrorCode::Usage,
                  "sizing: non-positive edge length at face " + std::to_string(f));
    p.faceEdgeLength[f] = h;
  }
  p.energyOptions = options.energy;
  p.energy = assembleEnergy(mesh, layout, p.vars, p.faceEdgeLength, options.energy);
  p.qp.Q = p.energy.Q;
  p.qp.c = p.energy.c;
  auto sharpLines = [&] {
    return std::count(p.vars.featureLineOnBoundary.begin(), p.vars.featureLineOnBoundary.end(), 0);
  };
  const auto sharpBefore = sharpLines();
  dropInfeasibleFeatureLines(mesh, layout, p.faceEdgeLength, options, p.vars);
  if (sharpBefore > 0 && static_cast<double>(sharpBefore - sharpLines()) >
                             options.maxSharpConflictFraction * static_cast<double>(sharpBefore)) {
    releaseFeatureLines(p.vars, [&](size_t i) { return !p.vars.featureLineOnBoundary[i]; });
    p.sharpLinesReleased = true;
  }
  for (const auto* rows : {&p.vars.transitions, &p.vars.featureLines, &p.vars.anchors})
    p.qp.equalities.insert(p.qp.equalities.end(), rows->begin(), rows->end());
  return p;
}

FlipCount countFlips(const std::vector<Vec2>& uv) {
  FlipCount c;
  for (size_t f = 0; 3 * f < uv.size(); ++f) {
    const int s = orient2d(uv[3 * f], uv[3 * f + 1], uv[3 * f + 2]);
    if (s > 0) continue;
    ++(s == 0 ? c.degenerate : c.flipped);
    c.faces.push_back(static_cast<Index>(f));
  }
  return c;
}

std::vector<int> vertexQuarterTurns(const std::vector<Vec2>& uv,
                                    const std::vector<Index>& cornerVertex, Index numVertices) {
  std::vector<double> sum(numVertices, 0.0);
  for (size_t c = 0; c < uv.size(); ++c) {
    const size_t f = c / 3, i = c % 3;
    const Vec2 e1 = uv[3 * f + (i + 1) % 3] - uv[c], e2 = uv[3 * f + (i + 2) % 3] - uv[c];
    sum[cornerVertex[c]] += std::atan2(e1.x() * e2.y() - e1.y() * e2.x(), e1.dot(e2));
  }
  std::vector<int> quarters(numVertices);
  for (Index v = 0; v < numVertices; ++v)
    quarters[v] = static_cast<int>(std::lround(sum[v] / 1.57079632679489661923));
  return quarters;
}

std::vector<Index> wrongWindingFaces(const TriMesh& mesh, const Connectivity& conn,
                                     const field::Singularities& sing, const std::vector<Vec2>& uv,
                                     Index& vertices) {
  std::vector<Index> cornerVertex(3 * mesh.faces.size());
  for (size_t f = 0; f < mesh.faces.size(); ++f)
    for (int i = 0; i < 3; ++i) cornerVertex[3 * f + i] = mesh.faces[f][i];
  const std::vector<int> turns = vertexQuarterTurns(uv, cornerVertex, mesh.numVertices());
  std::vector<Index> faces;
  vertices = 0;
  for (Index v = 0; v < mesh.numVertices(); ++v) {
    if (conn.vertexHalfedge(v) == kInvalid || conn.isBoundaryVertex(v)) continue;
    if (turns[v] == 4 - sing.quarters[v]) continue;
    ++vertices;
    conn.forEachOutgoing(v, [&](Index h) { faces.push_back(Connectivity::face(h)); });
  }
  return faces;
}

namespace {

// The lazy loop of Sec. 3.4: solve, add the violated constraints of flipped triangles, repeat;
// then all constraints of the triangles around vertices with a wrong winding, repeat.
void lazyOrientation(const TriMesh& mesh, const Connectivity& conn,
                     const field::Singularities& sing, const field::ChartLayout& layout,
                     const RelaxedOptions& options, const solver::QpSession& session, RelaxedMap& r,
                     std::vector<char>& faceDone) {
  const ParamProblem& p = r.problem;
  const Index nf = mesh.numFaces();
  auto solve = [&]() {
    const solver::QpResult res = session.solve(r.orientationRows);
    r.status = res.status;
    r.message = res.message;
    r.interiorPointIterations += res.iterations;
    r.x = res.x;
    r.orientationDuals = res.duals;
    return res.status == solver::QpStatus::Optimal;
  };
  std::vector<std::uint16_t> rowsAdded(nf, 0);  // per face: bit k = its k-th constraint is active
  auto addFace = [&](Index f, bool onlyViolated) {
    const TriangleConstraints tc =
        orientationConstraints(mesh, layout, p.vars, f, p.faceEdgeLength[f], options.orientation);
    bool any = false;
    for (size_t k = 0; k < tc.rows.size(); ++k) {
      if (rowsAdded[f] >> k & 1) continue;
      if (onlyViolated && rowValue(tc.rows[k], r.x) >= 0.5) continue;
      r.orientationRows.push_back(tc.rows[k]);
      r.orientationRowFace.push_back(f);
      rowsAdded[f] |= static_cast<std::uint16_t>(1u << k);
      any = true;
    }
    if (any && !faceDone[f]) {
      faceDone[f] = 1;
      ++r.constrainedFaces;
      r.virtualSplits += tc.virtuallySplit;
    }
    return any;
  };

  if (options.orientationConstraints && !options.lazy)
    for (Index f = 0; f < nf; ++f) addFace(f, false);
  bool ok = solve();
  std::vector<Index> winding;
  auto inspect = [&] {
    const std::vector<Vec2> uv = cornerUVs(layout, p.vars, r.x);
    r.flips = countFlips(uv);
    winding.clear();
    r.wrongWindingVertices = 0;
    if (r.flips.faces.empty())
      winding = wrongWindingFaces(mesh, conn, sing, uv, r.wrongWindingVertices);
  };
  inspect();
  if (r.flippedUnconstrained < 0) r.flippedUnconstrained = r.flips.flipped + r.flips.degenerate;
  if (!options.orientationConstraints || !options.lazy) return;
  while (ok && (!r.flips.faces.empty() || !winding.empty())) {
    ++r.lazyRounds;
    const bool last = r.lazyRounds > options.maxLazyRounds;
    bool added = false;
    if (last) {
      for (Index f = 0; f < nf; ++f)
        if (!faceDone[f]) added |= addFace(f, false);
    } else if (!winding.empty()) {
      for (Index f : winding) added |= addFace(f, false);
    } else {
      for (Index f : r.flips.faces) added |= addFace(f, true);
      if (!added)  // every constraint of the flipped faces is already >= 0.5: add them all
        for (Index f : r.flips.faces) added |= addFace(f, false);
      if (options.lazyRingAboveLowRank &&
          static_cast<Index>(r.orientationRows.size()) > options.qp.maxLowRankRows) {
        std::vector<char> seen(nf, 0);
        for (Index f : r.flips.faces) seen[f] = 1;
        for (Index f : r.flips.faces)
          for (Index v : mesh.faces[f])
            conn.forEachOutgoing(v, [&](Index h) {
              const Index g = Connectivity::face(h);
              if (!seen[g]) seen[g] = 1, added |= addFace(g, true);
            });
      }
    }
    if (!added) break;
    ok = solve();
    inspect();
    if (last) break;
  }
}

}  // namespace

namespace {

void rebuildEqualities(ParamProblem& p) {
  p.qp.equalities.clear();
  for (const auto* rows : {&p.vars.transitions, &p.vars.featureLines, &p.vars.anchors})
    p.qp.equalities.insert(p.qp.equalities.end(), rows->begin(), rows->end());
}

}  // namespace

RelaxedMap computeRelaxedMap(const TriMesh& mesh, const Connectivity& conn,
                             const field::FeatureGraph& features, const field::CrossField& field,
                             const field::Singularities& sing, const field::ChartLayout& layout,
                             const RelaxedOptions& options) {
  RelaxedMap r;
  r.problem = buildParamProblem(mesh, conn, features, field, sing, layout, options);
  ParamProblem& p = r.problem;
  if (p.sharpLinesReleased) r.featuresReleased = "sharp";
  if (p.sharpLinesReleased && options.stopWhenSharpLinesReleased) {
    r.solved = false;
    r.message = "stopped: the sharp lines were released";
    return r;
  }
  r.map.mesh = mesh;
  const Index nf = mesh.numFaces();
  // A triangle whose own orientation constraints cannot hold with the feature lines (an acute
  // triangle between two feature curves that must meet at a right angle, noise creases) makes
  // the whole problem infeasible: its feature lines are released and the stage starts again.
  for (int attempt = 0;; ++attempt) {
    r.orientationRows.clear();
    r.orientationRowFace.clear();
    r.constrainedFaces = r.virtualSplits = 0;
    r.lazyRounds = 0;
    const solver::QpSession session(p.qp, options.qp);  // elimination and Hessian once
    std::vector<char> faceDone(nf, 0);
    lazyOrientation(mesh, conn, sing, layout, options, session, r, faceDone);
    if (r.status != solver::QpStatus::Infeasible || p.vars.featureLines.empty() || attempt >= 5)
      break;
    if (attempt >= 3) {
      // Last resorts: sharp features only guide the field; then boundaries too.
      const bool keepBoundary = attempt == 3;
      releaseFeatureLines(
          p.vars, [&](size_t i) { return !(keepBoundary && p.vars.featureLineOnBoundary[i]); });
      r.featuresReleased = keepBoundary ? "sharp" : "all";
      rebuildEqualities(p);
      continue;
    }
    std::vector<char> releasedVertex(mesh.numVertices(), 0), blamed(nf, 0);
    Index culprits = 0;
    auto blame = [&](Index f) {
      if (blamed[f]) return;
      blamed[f] = 1;
      ++culprits;
      for (Index v : mesh.faces[f]) releasedVertex[v] = 1;
    };
    for (Index f = 0; f < nf; ++f) {
      if (!faceDone[f]) continue;
      const TriangleConstraints tc =
          orientationConstraints(mesh, layout, p.vars, f, p.faceEdgeLength[f], options.orientation);
      if (!session.feasibleWithEqualities(tc.rows)) blame(f);
    }
    Index dropped = culprits ? releaseFeatureLinesAt(p.vars, layout, releasedVertex) : 0;
    // No feature line at a single infeasible triangle: the conflict spans several. The interior
    // point's multipliers diverge on exactly the rows that cannot hold together (a Farkas
    // certificate), so the triangles of the rows with the largest multipliers are blamed.
    if (dropped == 0 &&
        r.orientationDuals.size() == static_cast<Index>(r.orientationRowFace.size()) &&
        r.orientationDuals.size() > 0) {
      const double zMax = r.orientationDuals.maxCoeff();
      for (Index i = 0; i < r.orientationDuals.size(); ++i)
        if (r.orientationDuals[i] >= 1e-3 * zMax) blame(r.orientationRowFace[i]);
      dropped = releaseFeatureLinesAt(p.vars, layout, releasedVertex);
    }
    if (dropped == 0) attempt = std::max(attempt, 2);  // nothing local to release: the last resorts
    rebuildEqualities(p);
    r.releasedFaces += culprits;
  }
  r.map.uv = cornerUVs(layout, p.vars, r.x);
  r.energy = solver::objective(p.qp, r.x) + p.energy.constant;
  return r;
}

}  // namespace rmiq::param
