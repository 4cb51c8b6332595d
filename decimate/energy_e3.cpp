// SPDX-License-Identifier: MIT
// E3 on M_- (paper Sec. 3.2, Eq. (E3), k = 2): the energy of the composed map surface ->
// M_relaxed -> M_- -> g, summed over the overlay pieces s ∩ f(t). On a piece, the relaxed
// map is linear (Jacobian J_t in t's chart and the cross-field frame R_t), the chart change
// chart(s) -> chart(t) is a quarter turn R plus a translation, and g is linear on s; so the
// Jacobian of the composition, written in t's frame, is R grad g_s R^T J_t and is compared with
// the target H_t = I / h_t of E2. Unlike E4 (which assumes J_t ~ H_t everywhere, i.e. uniform
// isotropic sizing) this keeps a non-uniform sizing field.
#include <cmath>

#include "decimate/decimate.h"
#include "param/energy.h"

namespace rmiq::decimate {

namespace {

double twiceArea(const Vec2* p) {
  const Vec2 a = p[1] - p[0], b = p[2] - p[0];
  return a.x() * b.y() - a.y() * b.x();
}

// Surface area per unit parametric area of every relaxed triangle: A_t / (parametric area of t)
// turns a piece's parametric area into A_{t ∩ f(s)} (f_relaxed is linear on t).
std::vector<double> surfacePerParamArea(const DecimatedMap& map, const E3Sizing& sizing) {
  const RelaxedDomain& d = map.relaxed;
  std::vector<double> k(d.numFaces(), 0.0);
  for (Index t = 0; t < d.numFaces(); ++t) {
    const double a = 0.5 * twiceArea(&d.uv[3 * t]);
    if (a > 0) k[t] = sizing.area[t] / a;
  }
  return k;
}

// ||M||^2_alpha as in E2 / E4 (the 1/2 of the paper's definition folded in).
double alphaNorm2(const Eigen::Matrix2d& M, double alpha) {
  return alpha * (M(0, 0) * M(0, 0) + M(1, 1) * M(1, 1)) +
         (1 - alpha) * (M(0, 1) * M(0, 1) + M(1, 0) * M(1, 0));
}

}  // namespace

E3Sizing buildE3Sizing(const DecimatedMap& map, const param::Energy& energy,
                       const std::vector<double>& edgeLength) {
  const Index T = map.relaxed.numFaces();
  E3Sizing z;
  z.jacobian.resize(T);
  z.area.assign(energy.area.begin(), energy.area.end());
  z.edgeLength = edgeLength;
  for (Index t = 0; t < T; ++t) z.jacobian[t] = param::faceJacobian(energy, t, map.relaxed.uv);
  return z;
}

double energyE3(const DecimatedMap& map, const OverlayPieces& overlay,
                const std::vector<Vec2>& cornerUV, const E3Sizing& sizing, double alpha) {
  const std::vector<double> k = surfacePerParamArea(map, sizing);
  double e = 0;
  for (Index s = 0; s < map.numFaces(); ++s) {
    const Eigen::Matrix<double, 2, 3> G = faceGradient(map, s);
    Eigen::Matrix2d D;  // D(i, j) = d g_i / d x_j on s
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        D(i, j) = G(j, 0) * cornerUV[3 * s][i] + G(j, 1) * cornerUV[3 * s + 1][i] +
                  G(j, 2) * cornerUV[3 * s + 2][i];
    for (Index p = overlay.faceStart[s]; p < overlay.faceStart[s + 1]; ++p) {
      const OverlayPiece& piece = overlay.pieces[p];
      const Index t = piece.relaxedFace;
      const Eigen::Matrix2d R = piece.toRelaxed.matrix();
      const Eigen::Matrix2d M = R * D * R.transpose() * sizing.jacobian[t] -
                                Eigen::Matrix2d::Identity() / sizing.edgeLength[t];
      e += piece.area * k[t] * alphaNorm2(M, alpha);
    }
  }
  return e;
}

// Per piece, M = R D R^T J - H is linear in x = (u0, v0, u1, v1, u2, v2):
//   M(a, b) = sum_{k, i} R(a, i) N(k, b) x[2k + i] - H(a, b),   N = G^T R^T J (3 x 2),
// so the piece adds w sum_ab omega_ab (L_ab x - H_ab)^2 with L_ab(2k + i) = R(a, i) N(k, b).
std::vector<E3FaceTerm> e3FaceTerms(const DecimatedMap& map, const OverlayPieces& overlay,
                                    const E3Sizing& sizing, double alpha) {
  const std::vector<double> k = surfacePerParamArea(map, sizing);
  std::vector<E3FaceTerm> terms(map.numFaces());
  for (Index s = 0; s < map.numFaces(); ++s) {
    const Eigen::Matrix<double, 2, 3> G = faceGradient(map, s);
    E3FaceTerm& term = terms[s];
    for (Index p = overlay.faceStart[s]; p < overlay.faceStart[s + 1]; ++p) {
      const OverlayPiece& piece = overlay.pieces[p];
      const Index t = piece.relaxedFace;
      const double w = piece.area * k[t];
      if (w == 0) continue;
      const Eigen::Matrix2d R = piece.toRelaxed.matrix();
      const Eigen::Matrix<double, 3, 2> N = G.transpose() * (R.transpose() * sizing.jacobian[t]);
      const double invH = 1.0 / sizing.edgeLength[t];
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
          Eigen::Matrix<double, 6, 1> L;
          for (int c = 0; c < 3; ++c)
            for (int i = 0; i < 2; ++i) L[2 * c + i] = R(a, i) * N(c, b);
          const double target = a == b ? invH : 0.0;
          const double ww = w * (a == b ? alpha : 1 - alpha);
          term.hessian.noalias() += (2 * ww) * L * L.transpose();
          term.gradient.noalias() += (-2 * ww * target) * L;
          term.constant += ww * target * target;
        }
    }
  }
  return terms;
}

// x' = scale B x + T with B = diag(Q, Q, Q), Q the quarter turn of `change`, T a common
// translation (invisible to the form): value'(x') = scale^2 value(x) gives
// hessian' = B hessian B^T, gradient' = scale B gradient, constant' = scale^2 constant.
E3FaceTerm inChart(const E3FaceTerm& term, const Rigid& change, double scale) {
  Eigen::Matrix<double, 6, 6> B = Eigen::Matrix<double, 6, 6>::Zero();
  const Eigen::Matrix2d Q = change.matrix();
  for (int c = 0; c < 3; ++c) B.block<2, 2>(2 * c, 2 * c) = Q;
  E3FaceTerm out;
  out.hessian = B * term.hessian * B.transpose();
  out.gradient = scale * (B * term.gradient);
  out.constant = scale * scale * term.constant;
  return out;
}

}  // namespace rmiq::decimate
