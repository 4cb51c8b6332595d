// SPDX-License-Identifier: MIT
#include "extract/extract.h"
#include "mesh/union_find.h"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <optional>

#include "extract/cells.h"
#include "extract/fold_holes.h"
#include "extract/grid_loops.h"
#include "extract/quad_squares.h"
#include "mesh/connectivity.h"
#include "mesh/error.h"
#include "mesh/predicates.h"

namespace rmiq::extract {
namespace {

// A grid point g seen at corner `corner` of the open face with root cell `root`.
struct CornerCandidate {
  Index root;
  int corner;  // 0..3 counter-clockwise from the lower-left, in the root cell's chart
  Index point;
  bool operator<(const CornerCandidate& o) const {
    if (root != o.root) return root < o.root;
    if (corner != o.corner) return corner < o.corner;
    return point < o.point;
  }
  bool operator==(const CornerCandidate& o) const {
    return root == o.root && corner == o.corner && point == o.point;
  }
};

// How trustworthy a grid point's copy is when several copies of one grid point
// (inside a fold-over) are merged: one lying only in positively oriented triangles wins.
bool inPositiveRegion(const GridPoints& gp, Index g, const Connectivity& conn,
                      const std::vector<int>& orientation) {
  const Index x = gp.element(g);
  switch (gp.kind(g)) {
    case GridPointKind::Face:
      return orientation[x] > 0;
    case GridPointKind::Edge: {
      const Index h = conn.edgeHalfedge(x), o = conn.opposite(h);
      return orientation[Connectivity::face(h)] > 0 &&
             (o == kInvalid || orientation[Connectivity::face(o)] > 0);
    }
    case GridPointKind::Vertex: {
      bool ok = true;
      conn.forEachOutgoing(x, [&](Index h) { ok = ok && orientation[Connectivity::face(h)] > 0; });
      return ok;
    }
  }
  return false;
}

}  // namespace

ExtractResult extractQuadMesh(const ParamMesh& map, const ExtractOptions& options) {
  const TriMesh& mesh = map.mesh;
  RMIQ_ASSERT(map.uv.size() == 3 * mesh.faces.size());
  const Connectivity conn(mesh);
  ExtractResult result;
  ExtractStats& st = result.stats;

  // 1. Exact, consistent map (sanitize.h).
  const SanitizedMap sm = sanitizeMap(map, conn, options.sanitize);
  st.triangles = mesh.numFaces();
  st.seamEdges = sm.seamEdges;
  st.rotationHistogram = sm.rotationHistogram;
  st.undeterminedRotations = sm.undeterminedRotations;
  st.cones = Index(sm.coneVertices.size());
  st.nonIntegerCones = sm.nonIntegerCones;
  st.inconsistentVertices = sm.inconsistentVertices;
  st.snappedBoundaryCoords = sm.snappedBoundaryCoords;
  st.quantum = sm.quantum;
  std::vector<int> orientation(mesh.numFaces());
  for (Index f = 0; f < mesh.numFaces(); ++f) {
    orientation[f] = orient2d(sm.uv[3 * f], sm.uv[3 * f + 1], sm.uv[3 * f + 2]);
    st.flippedTriangles += orientation[f] < 0;
    st.degenerateTriangles += orientation[f] == 0;
  }

  // 2. Grid points and the open faces (cells merged across edges).
  const GridPoints gp(mesh, conn, sm, orientation);
  st.gridPoints = gp.size();
  st.gridPointsOnVertices = gp.numOnVertices();
  st.gridPointsOnEdges = gp.numOnEdges();
  st.gridPointsInFaces = gp.numInFaces();
  const Cells cells(mesh, sm, orientation, options.maxGridSquares);
  st.cells = cells.size();
  RotationUnionFind uf(cells.size());
  st.unbridgedDegenerate = connectCells(conn, sm, orientation, cells, uf);

  // 3. Corners: every grid point is a corner of the (up to) 4 squares around it in
  //    each triangle whose closure holds it; name the corner in the root's chart.
  std::vector<CornerCandidate> cand;
  cand.reserve(size_t(cells.size()) + size_t(gp.size()) * 4);
  for (Index f = 0; f < mesh.numFaces(); ++f) {
    if (orientation[f] == 0) continue;
    gp.forEachInClosedFace(f, [&](const IPoint& p, Index g) {
      static constexpr int du[4] = {0, -1, -1, 0}, dv[4] = {0, 0, -1, -1};
      for (int k = 0; k < 4; ++k) {
        const Index c = cells.at(f, p.u + du[k], p.v + dv[k]);
        if (c == kInvalid) continue;
        int r = 0;
        const Index root = uf.find(c, &r);
        cand.push_back({root, (k + r) & 3, g});
      }
    });
  }
  std::sort(cand.begin(), cand.end());
  cand.erase(std::unique(cand.begin(), cand.end()), cand.end());

  // 4. Open faces in the order of their first cell; closed ones have all 4 corners.
  std::vector<Index> firstCell(cells.size(), kInvalid);  // per root
  std::vector<Index> roots;
  for (Index c = 0; c < cells.size(); ++c) {
    int r = 0;
    const Index root = uf.find(c, &r);
    if (firstCell[root] == kInvalid) firstCell[root] = c, roots.push_back(root);
  }
  st.openFaces = Index(roots.size());
  std::vector<Index> candStart(cells.size() + 1, 0);  // per root: range in cand
  for (const CornerCandidate& c : cand) ++candStart[c.root + 1];
  std::partial_sum(candStart.begin(), candStart.end(), candStart.begin());

  auto cornersOf = [&](Index root) {
    std::array<bool, 4> has{};
    for (Index i = candStart[root]; i < candStart[root + 1]; ++i) has[cand[i].corner] = true;
    return int(has[0]) + has[1] + has[2] + has[3];
  };

  // Fold-overs: the preimage of an open square splits into components, each covering
  // the square an integer number of times (crossing a fold curve adds a sheet of
  // each sign). A component with flipped cells covering it 0 times is a flap of a
  // fold; its corners are copies of grid points that belong to the quads around it.
  std::vector<bool> hasFlipped(cells.size(), false);
  for (Index c = 0; c < cells.size(); ++c)
    if (orientation[cells.face(c)] < 0) {
      int r = 0;
      hasFlipped[uf.find(c, &r)] = true;
    }
  std::vector<double> coverage(cells.size(), 0.0);
  for (Index c = 0; c < cells.size(); ++c) {
    int r = 0;
    const Index root = uf.find(c, &r);
    if (!hasFlipped[root]) continue;
    const Index f = cells.face(c);
    const Vec2 tri[3] = {sm.uv[3 * f], sm.uv[3 * f + 1], sm.uv[3 * f + 2]};
    coverage[root] += clippedSignedArea(tri, cells.square(c).u, cells.square(c).v);
  }
  enum class Kind { Quad, Flap, Unclosed };
  std::vector<Kind> kind(cells.size(), Kind::Unclosed);
  for (Index root : roots) {
    const int found = cornersOf(root);
    if (uf.conflict(root)) continue;
    if (!hasFlipped[root]) {
      if (found == 4) kind[root] = Kind::Quad;
      continue;
    }
    const long times = std::lround(coverage[root]);
    if (times == 0)
      kind[root] = Kind::Flap, ++st.foldFlaps;
    else if (times == 1 && found == 4)
      kind[root] = Kind::Quad;
  }
  // Several copies of one grid point at one corner (a fold-over): they are one vertex.
  UnionFind same(gp.size());
  for (Index root : roots) {
    if (kind[root] == Kind::Unclosed) continue;
    for (Index i = candStart[root] + 1; i < candStart[root + 1]; ++i)
      if (cand[i].corner == cand[i - 1].corner)
        st.mergedGridPoints += same.unite(cand[i - 1].point, cand[i].point);
  }
  // Representative of each merged group: a copy inside positively oriented triangles if any.
  std::vector<Index> representative(gp.size(), kInvalid);
  for (Index g = 0; g < gp.size(); ++g) {
    Index& rep = representative[same.find(g)];
    if (rep == kInvalid || (!inPositiveRegion(gp, rep, conn, orientation) &&
                            inPositiveRegion(gp, g, conn, orientation)))
      rep = g;
  }

  auto report = [&](Index root, int found) {
    ++st.unclosedFaces;
    if (Index(st.unclosed.size()) >= options.maxReported) return;
    UnclosedFace u;
    const Index c = firstCell[root];
    u.triangle = cells.face(c);
    const auto& t = mesh.faces[u.triangle];
    u.position = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3.0;
    u.square = cells.square(c);
    u.cornersFound = found;
    u.rotationConflict = uf.conflict(root);
    st.unclosed.push_back(u);
  };

  std::vector<Index> outIndex(gp.size(), kInvalid);
  std::vector<std::array<Index, 4>> quads;
  std::vector<Index> pending;  // open faces not closed on their own (see fold_holes.h)
  std::vector<std::pair<std::array<Index, 4>, Index>> quadRoot;  // emitted quad -> its open face
  for (Index root : roots) {
    if (kind[root] == Kind::Flap) continue;
    if (kind[root] == Kind::Unclosed) {
      pending.push_back(root);
      continue;
    }
    std::array<Index, 4> q{};
    for (Index i = candStart[root]; i < candStart[root + 1]; ++i)
      q[cand[i].corner] = representative[same.find(cand[i].point)];
    bool distinct = true;
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) distinct = distinct && q[a] != q[b];
    if (!distinct) {
      pending.push_back(root);
      continue;
    }
    quads.push_back(q);
    quadRoot.push_back({q, root});
  }
  // Duplicates (one quad split into two open faces by an unbridged degeneracy).
  {
    std::vector<std::pair<std::array<Index, 4>, Index>> keyed;
    for (Index i = 0; i < Index(quads.size()); ++i) {
      std::array<Index, 4> k = quads[i];
      std::rotate(k.begin(), std::min_element(k.begin(), k.end()), k.end());
      keyed.push_back({k, i});
    }
    std::sort(keyed.begin(), keyed.end());
    std::vector<bool> drop(quads.size(), false);
    for (size_t i = 1; i < keyed.size(); ++i)
      if (keyed[i].first == keyed[i - 1].first) drop[keyed[i].second] = true, ++st.duplicateQuads;
    Index w = 0;
    for (Index i = 0; i < Index(quads.size()); ++i)
      if (!drop[i]) quads[w++] = quads[i];
    quads.resize(w);
  }

  // Quads that would make the output non-manifold (an edge used twice in one
  // direction, or by more than two quads: overlapping faces at a fold-over) are dropped,
  // except the 4 quads of a vertex pair joined by two edges (2 quads in each direction):
  // those are set aside for splitDoubleEdges below.
  std::vector<std::array<Index, 4>> doubledQuads;
  // Per pair {a, b}: its two quads with a -> b and their side there, one on each strip along
  // the loop of the two edges.
  using DoubledSides = std::array<std::pair<std::array<Index, 4>, int>, 2>;
  std::vector<DoubledSides> doubledSides;
  {
    std::vector<std::pair<std::uint64_t, Index>> directed, undirected;
    auto key = [](Index a, Index b) {
      return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
    };
    for (Index i = 0; i < Index(quads.size()); ++i)
      for (int k = 0; k < 4; ++k) {
        const Index a = quads[i][k], b = quads[i][(k + 1) % 4];
        directed.push_back({key(a, b), i});
        undirected.push_back({key(std::min(a, b), std::max(a, b)), i});
      }
    std::sort(directed.begin(), directed.end());
    std::sort(undirected.begin(), undirected.end());
    // Groups of equal keys: calls fn(first, end) for each.
    auto forEachGroup = [](const std::vector<std::pair<std::uint64_t, Index>>& v, auto&& fn) {
      for (size_t i = 0; i < v.size();) {
        size_t j = i;
        while (j < v.size() && v[j].first == v[i].first) ++j;
        fn(i, j);
        i = j;
      }
    };
    std::vector<std::uint64_t> doubledKeys;  // undirected keys of 4 quads, 2 per direction
    forEachGroup(undirected, [&](size_t i, size_t j) {
      if (j - i != 4) return;
      const Index a = Index(undirected[i].first >> 32),
                  b = Index(std::uint32_t(undirected[i].first));
      int forward = 0;
      DoubledSides sides;  // the two quads with a -> b and their sides there
      for (size_t k = i; k < j; ++k) {
        const auto& q = quads[undirected[k].second];
        for (int c = 0; c < 4; ++c)
          if (q[c] == a && q[(c + 1) % 4] == b && forward < 2) sides[forward++] = {q, c};
      }
      if (forward != 2) return;
      doubledKeys.push_back(undirected[i].first);
      doubledSides.push_back(sides);
    });
    auto isDoubled = [&](std::uint64_t undirectedKey) {
      return std::binary_search(doubledKeys.begin(), doubledKeys.end(), undirectedKey);
    };
    auto undirectedOf = [&](std::uint64_t k) {
      const Index a = Index(k >> 32), b = Index(std::uint32_t(k));
      return key(std::min(a, b), std::max(a, b));
    };
    std::vector<bool> drop(quads.size(), false), doubled(quads.size(), false);
    forEachGroup(directed, [&](size_t i, size_t j) {
      const bool d = isDoubled(undirectedOf(directed[i].first));
      if (j - i > 1)
        for (size_t k = i; k < j; ++k) (d ? doubled : drop)[directed[k].second] = true;
    });
    forEachGroup(undirected, [&](size_t i, size_t j) {
      if (j - i > 2 && !isDoubled(undirected[i].first))
        for (size_t k = i; k < j; ++k) drop[undirected[k].second] = true;
    });
    Index w = 0;
    for (Index i = 0; i < Index(quads.size()); ++i) {
      if (drop[i]) {
        ++st.nonManifoldQuads;
        continue;
      }
      if (doubled[i]) {
        doubledQuads.push_back(quads[i]);
        continue;
      }
      quads[w++] = quads[i];
    }
    quads.resize(w);
  }

  // Open faces covering their square n times (fold-overs around cones): the n quads
  // filling the hole they leave among the quads around them.
  {
    std::vector<FoldHoleGroup> groups;
    std::vector<Index> groupRoot, filledBy;
    for (Index root : pending) {
      if (uf.conflict(root)) continue;
      FoldHoleGroup h;
      h.sheets = hasFlipped[root] ? int(std::lround(coverage[root])) : 1;
      if (h.sheets < 1) continue;
      for (Index i = candStart[root]; i < candStart[root + 1]; ++i)
        h.corners[cand[i].corner].push_back(representative[same.find(cand[i].point)]);
      for (auto& c : h.corners) {
        std::sort(c.begin(), c.end());
        c.erase(std::unique(c.begin(), c.end()), c.end());
      }
      groups.push_back(std::move(h));
      groupRoot.push_back(root);
    }
    std::vector<bool> closed;
    const size_t firstFill = quads.size();
    st.foldQuads = closeFoldHoles(groups, options.foldHoles, quads, closed, &filledBy);
    // A corner that all sheets of a closed group share: the other copies seen there
    // (used by no quad) are copies of that one vertex, as in the merges above.
    std::vector<bool> used(gp.size(), false);
    for (const auto& q : quads)
      for (Index g : q) used[g] = true;
    for (size_t i = 0; i < groups.size(); ++i) {
      if (!closed[i]) continue;
      const Index root = groupRoot[i];
      for (int k = 0; k < 4; ++k) {
        Index shared = kInvalid;
        bool single = true;
        for (size_t j = firstFill; j < quads.size(); ++j) {
          if (filledBy[j - firstFill] != Index(i)) continue;
          if (shared == kInvalid) shared = quads[j][k];
          single = single && quads[j][k] == shared;
        }
        if (!single || shared == kInvalid) continue;
        for (Index c = candStart[root]; c < candStart[root + 1]; ++c) {
          if (cand[c].corner != k || used[representative[same.find(cand[c].point)]]) continue;
          st.mergedGridPoints += same.unite(shared, cand[c].point);
          representative[same.find(shared)] = shared;
        }
      }
    }
    st.dissolvedDoublets = dissolveFoldDoublets(quads, firstFill);
    std::vector<bool> done(cells.size(), false);
    for (size_t i = 0; i < groups.size(); ++i) done[groupRoot[i]] = closed[i];
    st.closedFoldGroups = Index(std::count(closed.begin(), closed.end(), true));
    for (Index root : pending)
      if (!done[root]) report(root, cornersOf(root));
  }

  // Vertex pairs joined by two edges: the loops of their grid lines (for the search to
  // lengthen, grid_loops.h), and a sheet of quads through one of the two edges (double_edges.h).
  std::vector<SurfacePoint> sheetPoints;  // grid point ids gp.size() + i
  if (!doubledQuads.empty()) {
    QuadSquares squares(cells, uf, sm, orientation, std::move(quadRoot));
    for (const DoubledSides& sides : doubledSides) {
      std::optional<GridLoop> loop;
      // The straight line along either strip (a cone at a or b bends a strip; a mesh vertex on
      // the line leaves it undecided, and other offsets follow).
      for (const auto& [quad, k] : sides)
        for (const auto& [along, across] :
             {std::pair{0.375, 0.5}, {0.375, 0.4375}, {0.3125, 0.5625}}) {
          if (loop) break;
          std::array<double, 4> w{};
          w[k] = 1 - along - across, w[(k + 1) & 3] = along, w[(k + 3) & 3] = across;
          const std::optional<QuadSquares::Chart> chart = squares.find(quad, w, true);
          if (!chart) continue;
          const Vec2 step = chart->corners[(k + 1) & 3] - chart->corners[k];
          loop = traceGridLoop(conn, sm, chart->face, chart->point, step, 2);
        }
      if (loop) result.doubledEdgeLoops.push_back(std::move(*loop));
    }
    std::vector<std::array<Index, 4>> all = quads;
    all.insert(all.end(), doubledQuads.begin(), doubledQuads.end());
    DoubleEdgeSplit split = options.splitDoubleEdges
                                ? splitDoubleEdges(all, gp.size(),
                                                   [&](Index q, const std::array<double, 4>& w) {
                                                     return squares.locate(all[q], w);
                                                   })
                                : DoubleEdgeSplit{};
    st.doubledEdgePairs = Index(doubledSides.size());
    if (split.ok) {
      quads = std::move(split.quads);
      sheetPoints = std::move(split.newPoints);
      st.sheetQuads = split.addedQuads;
    } else {
      st.nonManifoldQuads += Index(doubledQuads.size());
    }
  }

  // 5. Output: used grid points in grid point order, positions on the input triangles.
  outIndex.resize(gp.size() + sheetPoints.size(), kInvalid);
  for (const auto& q : quads)
    for (Index g : q) outIndex[g] = 0;
  auto pointAt = [&](const SurfacePoint& loc) {
    const auto& t = mesh.faces[loc.face];
    return Vec3(loc.bary[0] * mesh.positions[t[0]] + loc.bary[1] * mesh.positions[t[1]] +
                loc.bary[2] * mesh.positions[t[2]]);
  };
  auto pointOf = [&](Index g) { return pointAt(gp.location(g)); };
  // Optional QEx-compatible placement of a merged grid point with one copy on a cone.
  std::vector<Index> coneCopy(gp.size(), kInvalid);  // per class root: the copy on a cone vertex
  std::vector<int> coneCopies(gp.size(), 0);
  if (options.coneCopyWeight != 0) {
    std::vector<bool> isCone(mesh.numVertices(), false);
    for (Index v : sm.coneVertices) isCone[v] = true;
    for (Index g = 0; g < gp.size(); ++g)
      if (gp.kind(g) == GridPointKind::Vertex && isCone[gp.element(g)]) {
        const Index c = same.find(g);
        coneCopy[c] = g, ++coneCopies[c];
      }
  }
  PolyMesh& out = result.quads;
  for (Index g = 0; g < gp.size(); ++g) {
    if (outIndex[g] == kInvalid) {
      st.unusedGridPoints += representative[same.find(g)] == g;
      continue;
    }
    outIndex[g] = out.numVertices();
    Vec3 p = pointOf(g);
    const Index c = same.find(g);
    if (coneCopies[c] == 1 && coneCopy[c] != g) {
      p = (1.0 - options.coneCopyWeight) * p + options.coneCopyWeight * pointOf(coneCopy[c]);
      ++st.blendedVertices;
    }
    out.positions.push_back(p);
    result.vertexLocation.push_back(gp.location(g));
  }
  for (size_t i = 0; i < sheetPoints.size(); ++i) {  // all used (the split's own vertices)
    outIndex[gp.size() + Index(i)] = out.numVertices();
    out.positions.push_back(pointAt(sheetPoints[i]));
    result.vertexLocation.push_back(sheetPoints[i]);
  }
  for (const auto& q : quads)
    out.addFace({outIndex[q[0]], outIndex[q[1]], outIndex[q[2]], outIndex[q[3]]});
  st.quads = out.numFaces();
  return result;
}

}  // namespace rmiq::extract
