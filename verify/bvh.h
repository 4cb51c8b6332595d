// SPDX-License-Identifier: MIT
// Bounding-volume hierarchy over triangles for exact closest-point queries
// (Hausdorff distances and the flipped-quad test of `rmiq check`).
#pragma once
#include <array>
#include <vector>

#include "mesh/types.h"

namespace rmiq::verify {

struct Triangle3 {
  Vec3 a, b, c;
};

// Closest point on the closed triangle (Ericson, Real-Time Collision Detection 5.1.5).
Vec3 closestPointOnTriangle(const Vec3& p, const Triangle3& t);

struct ClosestHit {
  double distanceSquared;
  Index triangle;
  Vec3 point;
};

class TriangleBvh {
 public:
  explicit TriangleBvh(std::vector<Triangle3> triangles);
  Index size() const { return static_cast<Index>(triangles_.size()); }
  const Triangle3& triangle(Index i) const { return triangles_[i]; }
  const std::vector<Triangle3>& triangles() const { return triangles_; }  // in the given order
  ClosestHit closest(const Vec3& p) const;
  // The same distance, starting from triangle `hint` (kInvalid: none): its distance prunes the
  // search from the first box, so a hint near the answer (the last query's triangle, for a
  // point that moved a little) visits fewer boxes. Only among triangles exactly as close as
  // each other can the triangle (and the point, in its last bits) differ from closest(p).
  ClosestHit closest(const Vec3& p, Index hint) const;
  // closest(p, hint) and, in `ties`, every triangle whose squared distance to p is at most
  // d (1 + relTol) + absTol (d the closest one's), in the order within() lists them: one
  // traversal instead of closest() and then within().
  ClosestHit closestAndTies(const Vec3& p, double relTol, double absTol, std::vector<Index>& ties,
                            Index hint = kInvalid) const;
  // Every triangle whose distance to p is at most sqrt(maxDistanceSquared).
  void within(const Vec3& p, double maxDistanceSquared, std::vector<Index>& out) const;

 private:
  struct Node {
    Vec3 lo, hi;
    Index left = kInvalid, right = kInvalid;  // children, or kInvalid for a leaf
    Index begin = 0, end = 0;                 // leaf range in order_
  };
  Index build(Index begin, Index end, std::vector<Node>& nodes, int depth);
  ClosestHit hintHit(const Vec3& p, Index hint) const;
  // The traversal of closest() and closestAndTies(), nearer child first: a node whose box is at
  // squared distance d from p is skipped if skip(d); visit(i, leafBegin) takes the triangle at
  // position i of order_.
  template <class Skip, class Visit>
  void nearestFirst(const Vec3& p, Skip&& skip, Visit&& visit) const;
  std::vector<Triangle3> triangles_;
  std::vector<Vec3> centroid_, lo_, hi_;  // per triangle, only during the build
  std::vector<Index> order_;
  std::vector<Node> nodes_;
};

}  // namespace rmiq::verify
