// SPDX-License-Identifier: MIT
// What every check of a quad mesh against its reference triangle mesh needs from the
// reference, built once: its triangles in a BVH, its bounding-box diagonal and its topology.
// The remesher builds it on a second thread while the field is computed and uses it for the
// untangling and the verification of every attempt (stage 9).
#pragma once
#include <vector>

#include "mesh/meshes.h"
#include "mesh/topology.h"
#include "verify/bvh.h"

namespace rmiq::verify {

struct ReferenceSurface {
  explicit ReferenceSurface(const TriMesh& mesh);
  TriangleBvh bvh;              // one triangle per face of the mesh, in its order
  std::vector<Vec3> positions;  // the mesh's vertices (the distance samples start with them)
  double diagonal = 0;          // of the vertices' bounding box
  TopologyStats topology;
};

}  // namespace rmiq::verify
