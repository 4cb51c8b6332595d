// SPDX-License-Identifier: MIT
// Stage 1c: matchings (period jumps) and cones of a cross field (paper Sec. 2, "transition
// functions" and "singular points"; Ray et al. 2008 / Bommes et al. 2009 for the index).
//
// Matching. For an interior halfedge h from face i = face(h) to j = face(opposite h):
//     x = theta_i + rho_h - theta_j,   r_h = round(x / (pi/2)) mod 4,
// i.e. the cross of i, transported into j, is the cross of j turned by r_h quarter turns, so
// the transition from chart i to chart j is g_ij(a) = R90^{r_h} a + t_ij (paper Eq. (1)).
// r[opposite h] = -r[h] mod 4. delta_h = r_h pi/2 - x in [-pi/4, pi/4] is the field's rotation
// relative to parallel transport across the edge.
//
// Index (in quarters, an exact integer). Interior vertex v with angle defect K_v:
//     q_v = 4 I_v = (2/pi) (K_v + sum over the ccw ring of delta),  valence = 4 - q_v.
// Boundary vertex (fan of angle Theta from the outgoing to the incoming boundary edge,
// phi_0 / phi_1 the field's deviation from those edges, in [-pi/4, pi/4]):
//     k_v = (2/pi) (Theta - sum delta - phi_0 + phi_1)  quads meet at v,  q_v = 2 - k_v,
// so a straight boundary point of a boundary-aligned field has q = 0 and a right-angle
// boundary corner q = 1 (index 1/4). With these definitions sum_v q_v = 4 chi exactly
// (Poincare-Hopf with boundary; the delta terms cancel edge by edge and the phi terms cancel
// along every boundary edge), also for fields that are not boundary aligned.
// Cones are the vertices with q != 0. Interior q >= 4 (index >= 1, valence <= 0) and boundary
// q >= 2 (no quad at the vertex) cannot be meshed.
//
// Splitting such cones (SingularityOptions::splitCones, on by default). Lowering the integer
// matching of a halfedge b -> v by one quarter (delta -= pi/2, the opposite halfedge's
// delta += pi/2) moves one quarter of index from v to b: q_v - 1, q_b + 1, and the sum stays
// 4 chi. While a vertex has valence <= 0 (interior: below minValence), one quarter at a time
// goes to the best neighbour across a non-feature interior edge: one that can take it
// (valence >= minValence, on the boundary >= 1, after), preferring
// no feature vertex, then the lowest q (a negative cone cancels), then the edge whose field
// turns the least after the change; if no neighbour can take it, the quarter travels along the
// shortest path of such edges to the nearest vertex that can (every vertex in between gets
// +1 and -1). The field angles of the faces around the changed edges (SingularityOptions::
// smoothRings face rings, without faces at feature or boundary edges and hard-constrained
// ones) are then re-smoothed with the matchings fixed: least squares of the edge rotations
// delta (weights 3|e|^2 / (A_i + A_j) as in the field), a sparse solve. Changing angles with
// the matchings fixed cannot change any index. Singularities::angle is the field the returned
// matchings belong to. With splitCones off (or where no path exists), a valence <= 0 cone is
// refused with Error(Unsupported) when refuseNonPositiveValence is set.
//
// Feature sectors. Feature edges cut the ring of a vertex into sectors; each gets its quad
// count k_s by the boundary formula. A feature vertex whose sectors are not all k_s = 2
// (the iso-line does not pass straight) is a field corner; the stage's feature vertices are
// the feature graph's ends/corners/junctions plus these corners. All of them, like the cones,
// are fixed points of the later map.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "field/cross_field.h"
#include "field/features.h"
#include "mesh/connectivity.h"
#include "mesh/meshes.h"

namespace rmiq::field {

struct SingularityOptions {
  bool splitCones = true;  // move quarters of valence <= 0 cones to neighbours (see above)
  // Split interior cones of valence below this too (>= 1). The paper's condition is 1; a
  // valence-1 cone (index 3/4) is a vertex of one quad whose two edges there coincide, a quad
  // with a repeated corner that extraction cannot close and the quad check calls degenerate,
  // so remesh asks for 2. Boundary vertices keep at least one quad.
  int minValence = 1;
  int smoothRings = 2;  // face rings around changed edges re-smoothed after splitting (0: none)
  // Cancel opposite cones close together (index +1/4 and -1/4 joined by a path of at most
  // this many interior non-feature edges, off the features and the boundary) by moving the
  // quarter along it, then re-smooth as above; 0: off. Such dipoles are noise of the field
  // (Input_wheel: 251 pairs one edge apart among 693 cones), and two cones an edge apart need
  // a grid finer than that edge before rounding can keep them apart. remesh uses 2.
  int dipoleEdges = 0;
  // Faces re-smoothed after cancelling dipoles whose longest path has n > smoothRings edges:
  // this many times n rings around the changed edges; 0: smoothRings only. A quarter moved
  // along a long path with a narrow band re-smoothed leaves the field twisting across the band
  // (botijo edge-rel 0.1, paths of up to 25 edges: 446 quads with 2 rings, 379 with 8), and the
  // relaxed map flips triangles there that need orientation rows (face `--layout`, paths of 19
  // edges: 2777 rows with 1 ring per edge, 800 with 4, 49 with the whole surface). With 4 the
  // sweep (78 of 78 valid either way) had 0.99x the quads of 1 but took 259 s instead of 237 s
  // outside Input_wheel (other folds at other scales: botijo 0.1 4.1 -> 10.5 s; face --layout
  // 4.8 -> 1.6 s), Input_wheel --layout 191 -> 250 s, and igea's band at edge-rel 0.2 took 2 s.
  int smoothRingsPerPathEdge = 1;
  bool refuseNonPositiveValence = true;  // throw Error(Unsupported) for valence <= 0 cones left
};

struct Cone {
  Index vertex = kInvalid;
  int quarters = 0;  // index * 4
  int valence =
      4;  // quads at the vertex in the future quad mesh (4 - q inside, 2 - q on the boundary)
  bool boundary = false;
};

struct Singularities {
  std::vector<std::int8_t> matching;   // per halfedge r in {0,1,2,3}; -1 on boundary halfedges
  std::vector<int> quarters;           // per vertex: index * 4 (interior and boundary, see above)
  std::vector<Cone> cones;             // q != 0, ascending vertex
  std::vector<Index> featureVertices;  // ascending: feature-graph vertices plus field corners
  std::vector<Index> fieldCorners;     // ascending: feature vertices found by k_s != 2 only
  // ascending: vertices with a feature sector of k_s <= 0 (no quad fits between two feature
  // edges, e.g. a crease angle far below 45 degrees); valid, but the map cannot keep both
  // feature curves on iso-lines there.
  std::vector<Index> emptyFeatureSectors;
  // Per face: the cross field of these matchings: the input angles, re-smoothed around the
  // split cones (equal to the input when splitCones == 0).
  std::vector<double> angle;
  Index splitCones = 0;    // vertices of valence < minValence (or <= 0) whose index was moved away
  Index quarterMoves = 0;  // matchings changed by one quarter turn (edges; a path counts each)
  Index cancelledDipoles = 0;    // +1/4, -1/4 cone pairs removed (SingularityOptions::dipoleEdges)
  int longestCancelledPath = 0;  // edges of the longest such path
  Index smoothedFaces = 0;       // faces whose angle was re-smoothed
  long quarterSum = 0;           // == 4 * chi (checked)
  long eulerCharacteristic = 0;  // V - E + F of the mesh
};

Singularities computeMatchingsAndCones(const TriMesh& mesh, const Connectivity& conn,
                                       const FeatureGraph& features, const CrossField& field,
                                       const SingularityOptions& options = {});
Singularities computeMatchingsAndCones(const TriMesh& mesh, const Connectivity& conn,
                                       const FieldGeometry& geo, const FeatureGraph& features,
                                       const CrossField& field,
                                       const SingularityOptions& options = {});

// "1/4", "-1/2", "3/4", "-1", "5/4" for q quarters.
std::string quarterFraction(int q);

}  // namespace rmiq::field
