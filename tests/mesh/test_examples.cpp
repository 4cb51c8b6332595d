// SPDX-License-Identifier: MIT
// Built-in meshes: clean manifolds with the topology they promise, outward oriented.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <tuple>

#include "mesh/connectivity.h"
#include "mesh/examples.h"
#include "mesh/io.h"
#include "mesh/prepare.h"
#include "mesh/topology.h"

using namespace rmiq;

namespace {

double signedVolume(const TriMesh& m) {
  double v = 0;
  for (const auto& f : m.faces)
    v += m.positions[f[0]].dot(m.positions[f[1]].cross(m.positions[f[2]])) / 6.0;
  return v;
}

// Validates through the same path as a file would take.
InputSummary validated(const TriMesh& m) {
  MeshFile f;
  f.path = "example";
  f.mesh = toPolyMesh(m);
  return prepareTriMesh(f).summary;
}

}  // namespace

TEST(Examples, Topology) {
  struct Case {
    std::string name;
    long chi, genus;
    Index loops;
  };
  for (const Case& c : {Case{"sphere", 2, 0, 0}, Case{"torus", 0, 1, 0}, Case{"genus3", -4, 3, 0},
                        Case{"cube", 2, 0, 0}, Case{"disk", 1, 0, 1}, Case{"cylinder", 0, 0, 2},
                        Case{"random-sphere", 2, 0, 0}}) {
    SCOPED_TRACE(c.name);
    const TriMesh m = examples::byName(c.name);
    const InputSummary s = validated(m);
    EXPECT_EQ(s.eulerCharacteristic, c.chi);
    EXPECT_EQ(s.genus, c.genus);
    EXPECT_EQ(s.boundaryLoops, c.loops);
    EXPECT_EQ(s.components, 1);
    EXPECT_TRUE(s.repairs.empty());
    if (c.loops == 0 && c.name != "random-sphere") {
      EXPECT_GT(signedVolume(m), 0) << "outward orientation";
    }
    Connectivity conn(m);  // navigable
    EXPECT_EQ(conn.numEdges(), s.edges);
  }
}

TEST(Examples, GenusK) {
  for (int k : {1, 2, 5}) {
    const InputSummary s = validated(examples::genus(k, 2));
    EXPECT_EQ(s.genus, k);
    EXPECT_EQ(s.eulerCharacteristic, 2 - 2 * k);
  }
}

TEST(Examples, RandomSphereIsThePapersAndSeeded) {
  const TriMesh a = examples::randomSphere(7), b = examples::randomSphere(7),
                c = examples::randomSphere(8);
  EXPECT_EQ(a.numVertices(), 254);  // paper Fig. 7
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_NE(a.positions, c.positions);
  for (const Vec3& p : a.positions) EXPECT_TRUE((p.array() >= 0).all() && (p.array() < 1).all());
}

TEST(Examples, ConnectivityRotation) {
  const TriMesh m = examples::disk(4);
  const Connectivity conn(m);
  Index boundary = 0;
  for (Index v = 0; v < m.numVertices(); ++v) {
    Index valence = 0;
    conn.forEachOutgoing(v, [&](Index h) {
      EXPECT_EQ(conn.from(h), v);
      ++valence;
    });
    EXPECT_GE(valence, 1);
    boundary += conn.isBoundaryVertex(v);
  }
  EXPECT_EQ(boundary, 6 * 4);
}

TEST(Examples, SplitIntoQuadsKeepsTopology) {
  const PolyMesh q = splitIntoQuads(toPolyMesh(examples::torus(8, 4)));
  const TopologyStats t = analyzeTopology(q);
  EXPECT_EQ(q.numFaces(), 3 * 64);
  EXPECT_EQ(t.eulerCharacteristic, 0);
  EXPECT_TRUE(t.manifold());
  EXPECT_EQ(t.inconsistentEdges, 0);
}

// The edge table groups halfedges by their unordered endpoint pair, edges in the order of
// (smaller, larger) endpoint, each group by halfedge index, self-loops left out: checked
// against a plain sort on a random halfedge soup with repeated and non-manifold pairs.
TEST(Examples, EdgeTableGroupsHalfedgesInPairOrder) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<Index> vertex(0, 40);
  std::vector<Index> from(3000), to(3000);
  for (size_t h = 0; h < from.size(); ++h) from[h] = vertex(rng), to[h] = vertex(rng);
  const EdgeTable t = buildEdgeTable(from, to);

  std::vector<std::tuple<Index, Index, Index>> sorted;
  for (Index h = 0; h < Index(from.size()); ++h)
    if (from[h] != to[h])
      sorted.emplace_back(std::min(from[h], to[h]), std::max(from[h], to[h]), h);
  std::sort(sorted.begin(), sorted.end());
  ASSERT_EQ(t.halfedges.size(), sorted.size());
  Index edges = 0;
  for (size_t i = 0; i < sorted.size(); ++i) {
    const auto [a, b, h] = sorted[i];
    EXPECT_EQ(t.halfedges[i], h);
    if (i > 0 && (std::get<0>(sorted[i - 1]) != a || std::get<1>(sorted[i - 1]) != b)) ++edges;
    EXPECT_EQ(t.edgeOf[h], edges);
    EXPECT_TRUE(t.edgeStart[edges] <= Index(i) && Index(i) < t.edgeStart[edges + 1]);
  }
  EXPECT_EQ(t.numEdges(), edges + 1);
  for (Index h = 0; h < Index(from.size()); ++h)
    if (from[h] == to[h]) {
      EXPECT_EQ(t.edgeOf[h], kInvalid);
    }
}
