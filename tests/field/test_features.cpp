// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "field/features.h"
#include "mesh/error.h"
#include "mesh/examples.h"

namespace rmiq::field {
namespace {

TEST(Features, CubeHasTwelveSharpCurvesAndEightJunctions) {
  const TriMesh m = examples::cube(8);
  const Connectivity conn(m);
  const FeatureGraph g = detectFeatures(m, conn);
  EXPECT_EQ(g.boundaryEdges, 0);
  EXPECT_EQ(g.sharpEdges, 12 * 8);
  ASSERT_EQ(g.featureVertices.size(), 8u);
  for (Index v : g.featureVertices) {
    EXPECT_EQ(g.kind[v], FeatureVertexKind::Junction);
    EXPECT_EQ(g.valence[v], 3);
    EXPECT_NEAR(m.positions[v].cwiseAbs().minCoeff(), 0.5, 1e-12);  // a corner of the cube
  }
}

TEST(Features, NoSharpEdgesWhenDetectionIsOff) {
  const TriMesh m = examples::cube(4);
  const Connectivity conn(m);
  FeatureOptions o;
  o.detectSharpEdges = false;
  const FeatureGraph g = detectFeatures(m, conn, o);
  EXPECT_TRUE(g.edges.empty());
  EXPECT_TRUE(g.featureVertices.empty());
}

TEST(Features, DiskBoundaryIsAFeatureWithoutCorners) {
  const TriMesh m = examples::disk(12);
  const Connectivity conn(m);
  const FeatureGraph g = detectFeatures(m, conn);
  EXPECT_EQ(g.boundaryEdges, 72);
  EXPECT_EQ(g.sharpEdges, 0);
  EXPECT_TRUE(g.featureVertices.empty());
}

TEST(Features, SmoothSphereHasNone) {
  const TriMesh m = examples::sphere(3);
  const Connectivity conn(m);
  EXPECT_TRUE(detectFeatures(m, conn).edges.empty());
}

TEST(Features, UserEdgesFromFileWithEndsAndCorners) {
  const TriMesh m = examples::sphere(2);
  const Connectivity conn(m);
  // A chain of three edges: two ends and (maybe) corners in between.
  std::vector<std::array<Index, 2>> chain;
  std::vector<Index> used = {0};
  Index v = 0;
  for (int k = 0; k < 3; ++k) {
    Index next = kInvalid;
    conn.forEachOutgoing(v, [&](Index h) {
      bool fresh = true;
      for (Index u : used) fresh = fresh && u != conn.to(h);
      if (next == kInvalid && fresh) next = conn.to(h);
    });
    chain.push_back({v, next});
    used.push_back(next);
    v = next;
  }
  const std::string path = std::string(RMIQ_BINARY_DIR) + "/test_field_edges.txt";
  {
    std::ofstream out(path);
    out << "# feature edges\n";
    for (const auto& e : chain) out << e[0] << ' ' << e[1] << "  # edge\n";
  }
  const auto read = readFeatureEdgeFile(path);
  ASSERT_EQ(read, chain);
  FeatureOptions o;
  o.detectSharpEdges = false;
  const FeatureGraph g = detectFeatures(m, conn, o, read);
  EXPECT_EQ(g.userEdges, 3);
  EXPECT_EQ(g.kind[chain[0][0]], FeatureVertexKind::ChainEnd);
  EXPECT_EQ(g.kind[chain[2][1]], FeatureVertexKind::ChainEnd);
  std::remove(path.c_str());
}

TEST(Features, RejectsPairThatIsNoEdge) {
  const TriMesh m = examples::sphere(2);
  const Connectivity conn(m);
  // Vertex 0 and a vertex far away on the sphere.
  Index far = 0;
  for (Index v = 0; v < m.numVertices(); ++v)
    if (m.positions[v].dot(m.positions[0]) < m.positions[far].dot(m.positions[0])) far = v;
  try {
    detectFeatures(m, conn, {}, {{0, far}});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Mismatch);
  }
}

TEST(Features, MalformedFileIsReportedWithLine) {
  const std::string path = std::string(RMIQ_BINARY_DIR) + "/test_field_bad_edges.txt";
  {
    std::ofstream out(path);
    out << "1 2\n3\n";
  }
  try {
    readFeatureEdgeFile(path);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Unreadable);
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos);
  }
  std::remove(path.c_str());
}

TEST(Features, ScanNoiseIsInBrokenPiecesAndCreasesAreNot) {
  // remesh::RemeshOptions::noisySharpFragmentation (0.3) tells the two apart.
  const TriMesh cube = examples::cube(8);
  const FeatureGraph creases = detectFeatures(cube, Connectivity(cube));
  EXPECT_EQ(creases.sharpEdges, 96);
  EXPECT_EQ(sharpFragmentation(creases), 0.0);  // every crease ends at a corner
  const TriMesh smooth = examples::sphere(4);
  EXPECT_EQ(sharpFragmentation(detectFeatures(smooth, Connectivity(smooth))), 0.0);
  const TriMesh scan = examples::noisySphere();
  const FeatureGraph noise = detectFeatures(scan, Connectivity(scan));
  std::printf("[features] noisy sphere: %d sharp edges, %.3f chain ends per sharp edge\n",
              static_cast<int>(noise.sharpEdges), sharpFragmentation(noise));
  EXPECT_GT(noise.sharpEdges, 20);
  EXPECT_GT(sharpFragmentation(noise), 0.3);
}

}  // namespace
}  // namespace rmiq::field

namespace rmiq::field {
namespace {

TEST(Features, SmallSharpComponentsAreDroppedOnRequest) {
  // The cube's 12 creases form one component of 96 edges: kept at any threshold up to 96.
  const TriMesh m = examples::cube(8);
  const Connectivity conn(m);
  FeatureOptions o;
  o.minSharpComponentEdges = 96;
  EXPECT_EQ(detectFeatures(m, conn, o).sharpEdges, 96);
  o.minSharpComponentEdges = 97;
  const FeatureGraph g = detectFeatures(m, conn, o);
  EXPECT_EQ(g.sharpEdges, 0);
  EXPECT_EQ(g.droppedSharpEdges, 96);
  EXPECT_TRUE(g.featureVertices.empty());
}

}  // namespace
}  // namespace rmiq::field
