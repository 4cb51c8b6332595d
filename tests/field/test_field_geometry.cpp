// SPDX-License-Identifier: MIT
// The per-face frames and per-halfedge angles of computeFieldGeometry on a mesh large enough for
// its two-thread path: every value is the one computed for that face or halfedge on its own,
// in both halves, and the angle defects add up to 2 pi chi (Gauss-Bonnet).
#include <gtest/gtest.h>

#include <cmath>

#include "field/field_geometry.h"
#include "mesh/connectivity.h"
#include "mesh/examples.h"

namespace rmiq::field {
namespace {

TEST(FieldGeometry, BothHalvesOfALargeMeshHoldTheirOwnValues) {
  const TriMesh mesh = examples::torus(160, 80);  // 25600 faces: above the two-thread size
  ASSERT_GE(mesh.numFaces(), 20000);
  const Connectivity conn(mesh);
  const FieldGeometry g = computeFieldGeometry(mesh, conn);
  const Index nf = mesh.numFaces();
  for (Index f = 0; f < nf; ++f) {
    const Eigen::Matrix3d F = faceFrame(mesh, f);
    ASSERT_EQ(g.e1[f], Vec3(F.col(0))) << "face " << f;
    ASSERT_EQ(g.e2[f], Vec3(F.col(1))) << "face " << f;
    ASSERT_EQ(g.normal[f], Vec3(F.col(2))) << "face " << f;
    const auto& t = mesh.faces[f];
    const Vec3 a = mesh.positions[t[1]] - mesh.positions[t[0]];
    const Vec3 b = mesh.positions[t[2]] - mesh.positions[t[0]];
    ASSERT_EQ(g.area[f], 0.5 * a.cross(b).norm()) << "face " << f;
    for (int i = 0; i < 3; ++i) {
      const Vec3 d = mesh.positions[t[(i + 1) % 3]] - mesh.positions[t[i]];
      ASSERT_EQ(g.alpha[3 * f + i], std::atan2(d.dot(g.e2[f]), d.dot(g.e1[f])));
    }
  }
  for (Index h = 0; h < 3 * nf; ++h) {
    const Index o = conn.opposite(h);
    ASSERT_NE(o, kInvalid);  // closed
    ASSERT_EQ(g.transport[h], wrapAngle(g.alpha[o] + kPi - g.alpha[h])) << "halfedge " << h;
  }
  double defect = 0;
  for (double d : g.defect) defect += d;
  EXPECT_NEAR(defect, 0.0, 1e-8);  // chi = 0
}

}  // namespace
}  // namespace rmiq::field
