// SPDX-License-Identifier: MIT
// Stage 9 (quad mesh half): is a polygon mesh a valid quad mesh, and does it
// have the topology of (and lie close to) its reference triangle mesh?
// Definitions follow the independent checker qmeval (shared/tools/qmeval).
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mesh/meshes.h"
#include "mesh/topology.h"
#include "verify/bvh.h"
#include "verify/reference_surface.h"

namespace rmiq::verify {

struct QuadCheckOptions {
  Index samples = 100000;            // area samples per surface for the distances
  std::uint64_t seed = 20130701;     // sampling seed
  double degenerateAreaRel = 1e-12;  // zero-area face: area below this times diag^2
  int threads = 0;                   // 0 = hardware concurrency
  // The sampled distances (2 x `samples` closest-point queries, most of the check's time: 0.2 s
  // of a botijo attempt) do not enter the verdict. `IfValid` skips them when another test
  // failed; `Skip` always (the remesher's attempts: only the result it returns is measured,
  // by `measureDistances`).
  enum class Distances { Measure, IfValid, Skip };
  Distances distances = Distances::Measure;
};

struct QuadCheckReport {
  // mesh
  Index vertices = 0, faces = 0, quads = 0, nonQuadFaces = 0, unreferencedVertices = 0;
  std::map<Index, Index> faceDegreeHistogram;
  Index degenerateFaces = 0;  // repeated vertex or zero area
  double surfaceArea = 0, bboxDiagonal = 0;
  TopologyStats topology;
  // valence (unique incident edges); interior regular = 4, boundary regular = 3
  std::map<Index, Index> interiorValence, boundaryValence;
  Index irregularInterior = 0, irregularBoundary = 0;
  // quality (quads only): scaled Jacobian per corner, min over the quad
  double sjMin = 0, sjMean = 0;
  Index foldedQuads = 0;  // SJ <= 0 at some corner
  // The folded quads, and with a reference also the flipped ones, ascending (each once).
  std::vector<Index> badQuads;
  double angleDevMeanDeg = 0, angleDevMaxDeg = 0;
  double edgeLengthMean = 0, edgeLengthCv = 0;
  // reference (only when a reference mesh is given)
  bool hasReference = false;
  long refEulerCharacteristic = 0, refGenus = 0;
  Index refBoundaryLoops = 0, refComponents = 0;
  Index flippedQuads = 0;
  double hausdorff = 0, hausdorffRel = 0, meanDistanceRel = 0;
  bool distancesMeasured = false;  // false: skipped (QuadCheckOptions::distances)
  bool topologyMatches = true;
  std::vector<std::string> topologyMismatch;
  // verdict
  bool valid = false;
  std::vector<std::string> reasons;
};

// Scaled Jacobian of quad f: the minimum over its corners of the corner's normalized cross
// product against the quad's average normal (<= 0: folded). The definition `checkQuadMesh` uses.
double quadScaledJacobian(const PolyMesh& quads, Index f);

// Quad f turned against the surface: its vector area against the (pseudo-)normal of the
// surface at the point closest to its centroid (the sum of the unit normals of the triangles
// tied closest); also true where those normals cancel (opposite sheets equally close: the side
// is undetermined). `diagonal`: of the surface's bounding box (ties). `hint` (optional, in and
// out): a surface triangle near the centroid to start the search from (TriangleBvh::closest),
// replaced by the closest one; the verdict does not depend on it.
bool quadAgainstSurface(const PolyMesh& quads, Index f, const TriangleBvh& surface, double diagonal,
                        Index* hint = nullptr);

QuadCheckReport checkQuadMesh(const PolyMesh& quads, const TriMesh* reference,
                              const QuadCheckOptions& options = {});
// The same against a reference built once (several quad meshes against one surface).
QuadCheckReport checkQuadMesh(const PolyMesh& quads, const ReferenceSurface& reference,
                              const QuadCheckOptions& options = {});

// The two-sided sampled distances of `quads` to `reference` into `report` (hausdorff,
// hausdorffRel, meanDistanceRel, distancesMeasured), as checkQuadMesh measures them.
void measureDistances(const PolyMesh& quads, const ReferenceSurface& reference,
                      const QuadCheckOptions& options, QuadCheckReport& report);

}  // namespace rmiq::verify
