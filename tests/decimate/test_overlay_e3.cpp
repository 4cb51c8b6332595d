// SPDX-License-Identifier: MIT
// Stage 4, the full overlay of M_- and M_relaxed and the energy E3 on it (paper Sec. 3.2):
// the pieces tile both meshes (area), agree with the map back (chart changes), E3 of the
// identity is E2 of the relaxed map (uniform and non-uniform sizing), E3 reduces to E4 when the
// relaxed map is exactly the target, and the per-face quadratic forms are E3.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "mesh/examples.h"
#include "tests/support/front.h"

using namespace rmiq;

namespace {

const char* const kMeshes[] = {"sphere", "torus", "genus3", "cube", "disk", "cylinder"};

struct Case {
  dtest::Front f;
  param::RelaxedMap r;
  decimate::DecimatedMap d;
};

// nonUniform: per-vertex target edge lengths growing linearly along x by a factor 2.
Case run(const std::string& name, double edgeRel, bool nonUniform = false) {
  Case c{dtest::front(examples::byName(name)), {}, {}};
  param::RelaxedOptions o;
  o.sizing.edgeRel = edgeRel;
  if (nonUniform) {
    const auto& P = c.f.mesh.positions;
    double lo = P[0].x(), hi = P[0].x();
    for (const Vec3& p : P) lo = std::min(lo, p.x()), hi = std::max(hi, p.x());
    const double h = edgeRel * boundingBoxDiagonal(P);
    for (const Vec3& p : P)
      o.sizing.vertexSizing.push_back(h * (0.67 + 0.67 * (p.x() - lo) / (hi - lo)));
  }
  c.r = param::computeRelaxedMap(c.f.mesh, c.f.conn, c.f.features, c.f.cross, c.f.sing, c.f.layout,
                                 o);
  c.d = decimate::decimate(c.r, c.f.conn, c.f.features, c.f.sing);
  return c;
}

double twiceArea(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

Vec3 barycentric(const Vec2& p, const Vec2* t) {
  const double A = twiceArea(t[0], t[1], t[2]);
  const double l1 = twiceArea(t[0], p, t[2]) / A, l2 = twiceArea(t[0], t[1], p) / A;
  return Vec3(1 - l1 - l2, l1, l2);
}

double alphaNorm2(const Eigen::Matrix2d& M, double alpha) {
  return alpha * (M(0, 0) * M(0, 0) + M(1, 1) * M(1, 1)) +
         (1 - alpha) * (M(0, 1) * M(0, 1) + M(1, 0) * M(1, 0));
}

// The energy of the zero map, sum_t A_t ||H_t||^2_alpha: the scale below which E2 is rounding
// (the cube and the cylinder are developable, their relaxed map is the target up to 1e-25).
double energyScale(const Case& c) {
  double e = 0;
  for (Index t = 0; t < c.f.mesh.numFaces(); ++t)
    e += c.r.problem.energy.area[t] /
         (c.r.problem.faceEdgeLength[t] * c.r.problem.faceEdgeLength[t]);
  return e;
}

// E2 of the relaxed map recomputed per input triangle from its Jacobian (param/energy.h).
double relaxedE2(const Case& c, double alpha) {
  const param::Energy& E = c.r.problem.energy;
  double e = 0;
  for (Index t = 0; t < c.f.mesh.numFaces(); ++t) {
    const Eigen::Matrix2d M = param::faceJacobian(E, t, c.r.map.uv) -
                              Eigen::Matrix2d::Identity() / c.r.problem.faceEdgeLength[t];
    e += E.area[t] * alphaNorm2(M, alpha);
  }
  return e;
}

// A map g of M_-: every corner moved independently (not a seamless map; E3 is defined per face).
std::vector<Vec2> randomMap(const decimate::DecimatedMap& d, std::mt19937& rng) {
  std::normal_distribution<double> N(0.0, 0.2);
  std::vector<Vec2> g = d.mesh.uv;
  for (Index s = 0; s < d.numFaces(); ++s) {
    const Vec2* P = &d.mesh.uv[3 * s];
    const double size = std::sqrt(0.5 * twiceArea(P[0], P[1], P[2]));
    for (int i = 0; i < 3; ++i) g[3 * s + i] += size * Vec2(N(rng), N(rng));
  }
  return g;
}

Eigen::Matrix<double, 6, 1> faceVector(const std::vector<Vec2>& g, Index s) {
  Eigen::Matrix<double, 6, 1> x;
  for (int i = 0; i < 3; ++i) x[2 * i] = g[3 * s + i].x(), x[2 * i + 1] = g[3 * s + i].y();
  return x;
}

}  // namespace

TEST(DecimateOverlay, PiecesTileBothMeshes) {
  for (const std::string name : kMeshes) {
    SCOPED_TRACE(name);
    const Case c = run(name, 0.1);
    const auto& d = c.d;
    const decimate::OverlayPieces ov = decimate::buildOverlayPieces(d);
    EXPECT_EQ(ov.startFailures, 0);
    ASSERT_EQ(static_cast<Index>(ov.faceStart.size()), d.numFaces() + 1);
    std::vector<double> relaxedSum(d.relaxed.numFaces(), 0.0);
    double worstMinus = 0, worstRelaxed = 0;
    for (Index s = 0; s < d.numFaces(); ++s) {
      double sum = 0;
      for (Index p = ov.faceStart[s]; p < ov.faceStart[s + 1]; ++p) {
        const decimate::OverlayPiece& piece = ov.pieces[p];
        EXPECT_EQ(piece.minusFace, s);
        EXPECT_GT(piece.area, 0);
        sum += piece.area;
        relaxedSum[piece.relaxedFace] += piece.area;
      }
      const Vec2* P = &d.mesh.uv[3 * s];
      const double A = 0.5 * twiceArea(P[0], P[1], P[2]);
      worstMinus = std::max(worstMinus, std::abs(sum - A) / A);
    }
    for (Index t = 0; t < d.relaxed.numFaces(); ++t) {
      const Vec2* T = &d.relaxed.uv[3 * t];
      const double A = 0.5 * twiceArea(T[0], T[1], T[2]);
      worstRelaxed = std::max(worstRelaxed, std::abs(relaxedSum[t] - A) / A);
    }
    EXPECT_LT(worstMinus, 1e-9);
    EXPECT_LT(worstRelaxed, 1e-9);
    EXPECT_NEAR(ov.minusAreaError, worstMinus, 1e-15);  // the overlay's own report agrees
    EXPECT_NEAR(ov.relaxedAreaError, worstRelaxed, 1e-15);
    std::printf(
        "[overlay] %s: %d relaxed, %d M_- faces, %d pieces, %d extra sheets, %d boundary contacts, "
        "worst "
        "relative area error M_- %.2e relaxed %.2e\n",
        name.c_str(), static_cast<int>(d.relaxed.numFaces()), static_cast<int>(d.numFaces()),
        static_cast<int>(ov.numPieces()), static_cast<int>(ov.extraSheets),
        static_cast<int>(ov.boundaryContacts), worstMinus, worstRelaxed);
  }
}

TEST(DecimateOverlay, PiecesAgreeWithTheMapBack) {
  // Points inside a piece, mapped by the piece's chart change, land where locateOnInput (the
  // barycenter walk of Psi_s) puts them: same relaxed triangle and same uv. Two points per
  // piece, so the quarter turn of the chart change is checked too.
  for (const std::string name : kMeshes) {
    SCOPED_TRACE(name);
    const Case c = run(name, 0.1);
    const auto& d = c.d;
    decimate::OverlayOptions o;
    o.polygons = true;
    const decimate::OverlayPieces ov = decimate::buildOverlayPieces(d, o);
    ASSERT_EQ(static_cast<Index>(ov.polygonStart.size()), ov.numPieces() + 1);
    Index checked = 0, bad = 0;
    for (Index p = 0; p < ov.numPieces(); ++p) {
      const decimate::OverlayPiece& piece = ov.pieces[p];
      const Vec2 corner = ov.polygonVertices[ov.polygonStart[p]];
      for (const Vec2& q : {piece.centroid, Vec2(0.5 * (piece.centroid + corner))}) {
        const Vec2 inT = piece.toRelaxed(q);
        // only points clearly inside t: on a relaxed edge the walk may pick either side
        if (barycentric(inT, &d.relaxed.uv[3 * piece.relaxedFace]).minCoeff() < 1e-6) continue;
        const Vec3 b = barycentric(q, &d.mesh.uv[3 * piece.minusFace]);
        const decimate::RelaxedPoint r = decimate::locateOnInput(d, piece.minusFace, b);
        ++checked;
        bad +=
            !r.ok || r.face != piece.relaxedFace || (r.uv - inT).norm() > 1e-9 * (1 + inT.norm());
      }
    }
    EXPECT_EQ(bad, 0);
    EXPECT_GT(checked, ov.numPieces() / 2);
  }
}

TEST(DecimateE3, IdentityGivesTheRelaxedE2) {
  // Same quantity measured on finer pieces: for g = identity the composed map is the relaxed
  // map, piece by piece (uniform and non-uniform sizing, alpha 0.5 and 0.2).
  for (bool nonUniform : {false, true})
    for (const std::string name : kMeshes) {
      SCOPED_TRACE(name + (nonUniform ? " non-uniform" : " uniform"));
      const Case c = run(name, 0.1, nonUniform);
      const auto& d = c.d;
      const decimate::OverlayPieces ov = decimate::buildOverlayPieces(d);
      const decimate::E3Sizing z =
          decimate::buildE3Sizing(d, c.r.problem.energy, c.r.problem.faceEdgeLength);
      const double tol = 1e-9 * energyScale(c);
      for (double alpha : {0.5, 0.2}) {
        const double e2 = relaxedE2(c, alpha), e3 = decimate::energyE3(d, ov, d.mesh.uv, z, alpha);
        EXPECT_NEAR(e3, e2, std::max(1e-9 * e2, tol)) << "alpha " << alpha;
        if (alpha == 0.5) {
          EXPECT_NEAR(e2, c.r.energy,
                      std::max(1e-6 * e2, tol));  // the stage-3 objective is this E2
          std::printf("[E3] %s %s: E2 relaxed %.10g, E3(identity) %.10g, E4(identity) %.3g\n",
                      name.c_str(), nonUniform ? "non-uniform" : "uniform", e2, e3,
                      decimate::energyE4(d, d.mesh.uv, alpha));
        }
      }
    }
}

TEST(DecimateE3, IsE4WhenTheRelaxedMapIsExactlyTheTarget) {
  // With J_t = H_t on every relaxed triangle (and A_t = h_t^2 x its parametric area, as for
  // such a map) the composed Jacobian is R (grad g - I) R^T / h: E3(g) = E4(g) for every g.
  std::mt19937 rng(11);
  for (const std::string name : kMeshes) {
    SCOPED_TRACE(name);
    const Case c = run(name, 0.1);
    const auto& d = c.d;
    const decimate::OverlayPieces ov = decimate::buildOverlayPieces(d);
    decimate::E3Sizing z;
    for (Index t = 0; t < d.relaxed.numFaces(); ++t) {
      const Vec2* T = &d.relaxed.uv[3 * t];
      const double h = 0.5 + 0.01 * (t % 7);
      z.edgeLength.push_back(h);
      z.jacobian.push_back(Eigen::Matrix2d::Identity() / h);
      z.area.push_back(h * h * 0.5 * twiceArea(T[0], T[1], T[2]));
    }
    for (int k = 0; k < 3; ++k) {
      const std::vector<Vec2> g = randomMap(d, rng);
      const double e3 = decimate::energyE3(d, ov, g, z, 0.3), e4 = decimate::energyE4(d, g, 0.3);
      EXPECT_NEAR(e3, e4, 1e-9 * e4);
    }
  }
}

TEST(DecimateE3, FaceTermsAreTheEnergy) {
  // sum_s E3_s(x_s) = energyE3 at random maps; every form is positive semidefinite and
  // translation invariant; E3 >= 0; inChart matches a rotated, scaled and shifted chart.
  std::mt19937 rng(5);
  for (const std::string name : kMeshes) {
    SCOPED_TRACE(name);
    const Case c = run(name, 0.1, true);
    const auto& d = c.d;
    const decimate::OverlayPieces ov = decimate::buildOverlayPieces(d);
    const decimate::E3Sizing z =
        decimate::buildE3Sizing(d, c.r.problem.energy, c.r.problem.faceEdgeLength);
    const double alpha = 0.3;
    const std::vector<decimate::E3FaceTerm> terms = decimate::e3FaceTerms(d, ov, z, alpha);
    ASSERT_EQ(static_cast<Index>(terms.size()), d.numFaces());
    for (int k = 0; k < 3; ++k) {
      const std::vector<Vec2> g = randomMap(d, rng);
      double sum = 0;
      for (Index s = 0; s < d.numFaces(); ++s) sum += terms[s].value(faceVector(g, s));
      const double e3 = decimate::energyE3(d, ov, g, z, alpha);
      EXPECT_GE(e3, 0);
      EXPECT_NEAR(sum, e3, 1e-9 * e3);
    }
    // identity: the form gives E2 as well
    double id = 0;
    for (Index s = 0; s < d.numFaces(); ++s) id += terms[s].value(faceVector(d.mesh.uv, s));
    EXPECT_NEAR(id, relaxedE2(c, alpha), std::max(1e-9 * id, 1e-9 * energyScale(c)));
    Index notPsd = 0, notInvariant = 0, badChart = 0;
    std::uniform_real_distribution<double> U(-50, 50);
    for (Index s = 0; s < d.numFaces(); ++s) {
      const auto& H = terms[s].hessian;
      const double scale = H.norm();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(0.5 * (H + H.transpose()));
      notPsd += eig.eigenvalues().minCoeff() < -1e-10 * scale;
      Eigen::Matrix<double, 6, 1> shift;
      shift << 1, 0, 1, 0, 1, 0;
      notInvariant +=
          (H * shift).norm() > 1e-10 * scale ||
          std::abs(terms[s].gradient.dot(shift)) > 1e-10 * (terms[s].gradient.norm() + 1e-300);
      // another chart: x' = 2.5 (R90^r x + t) per corner
      const decimate::Rigid change{static_cast<int>(s % 4), Vec2(U(rng), U(rng))};
      const decimate::E3FaceTerm moved = decimate::inChart(terms[s], change, 2.5);
      const Eigen::Matrix<double, 6, 1> x = faceVector(randomMap(d, rng), s);
      Eigen::Matrix<double, 6, 1> xm;
      for (int i = 0; i < 3; ++i) xm.segment<2>(2 * i) = 2.5 * change(Vec2(x.segment<2>(2 * i)));
      const double v = terms[s].value(x), vm = moved.value(xm);
      badChart += std::abs(vm - 6.25 * v) >
                  1e-8 * (6.25 * std::abs(v) + 0.5 * std::abs(xm.dot(moved.hessian * xm)));
    }
    EXPECT_EQ(notPsd, 0);
    EXPECT_EQ(notInvariant, 0);
    EXPECT_EQ(badChart, 0);
  }
}

TEST(DecimateOverlay, WithoutCollapsesEveryTriangleIsItsOwnPiece) {
  // M_- = M_relaxed: every edge of s lies on a relaxed edge, the degenerate case of the
  // clipping (neighbours touch s along whole edges); exactly one piece per triangle.
  for (const std::string name : {"sphere", "torus", "cube", "disk"}) {
    SCOPED_TRACE(name);
    Case c{dtest::front(examples::byName(name)), {}, {}};
    c.r = dtest::relax(c.f, 0.1);
    decimate::DecimateOptions o;
    o.collapses = false;
    o.splitIntegerCritical = false;
    c.d = decimate::decimate(c.r, c.f.conn, c.f.features, c.f.sing, o);
    const decimate::OverlayPieces ov = decimate::buildOverlayPieces(c.d);
    ASSERT_EQ(ov.numPieces(), c.d.numFaces());
    for (Index s = 0; s < c.d.numFaces(); ++s) {
      const decimate::OverlayPiece& p = ov.pieces[ov.faceStart[s]];
      EXPECT_EQ(p.relaxedFace, s);
      EXPECT_TRUE(p.toRelaxed.isIdentity());
    }
    EXPECT_EQ(ov.minusAreaError, 0.0);
    EXPECT_EQ(ov.boundaryContacts, 0);
  }
}
