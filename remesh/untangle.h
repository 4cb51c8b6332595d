// SPDX-License-Identifier: MIT
// Local untangling of quads folded on the surface. Next to a cone the map is conical, so a
// quad corner at the cone that the map opens beyond 180 degrees on the surface stays folded
// at every density. The vertices of folded quads (and their neighbours) are moved to the
// average of their neighbours and projected back onto the input surface, a few times; only
// those vertices move, the connectivity (and so the topology) does not change. Stage 9 then
// verifies the result as before.
#pragma once
#include "mesh/meshes.h"

namespace rmiq::remesh {

struct UntangleOptions {
  int iterations = 20;
  int ringGrowth = 2;  // also move the vertices this many edge rings around the folded quads
};

// Returns the number of quads still folded afterwards.
Index untangleFoldedQuads(PolyMesh& quads, const TriMesh& surface,
                          const UntangleOptions& options = {});

}  // namespace rmiq::remesh
