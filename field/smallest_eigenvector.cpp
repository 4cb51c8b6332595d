// SPDX-License-Identifier: MIT
#include "field/smallest_eigenvector.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <vector>

namespace rmiq::field {
namespace {

using Complex = std::complex<double>;

// a^H M b, M = diag(mass) (vectorized; no temporaries).
Complex innerM(const CVecE& a, const Eigen::VectorXcd& massC, const CVecE& b) {
  return a.dot(massC.cwiseProduct(b));
}

}  // namespace

Eigenvector smallestEigenvector(const Eigen::SparseMatrix<Complex>& A, const Eigen::VectorXd& mass,
                                const std::function<CVecE(const CVecE&)>& solve, const CVecE& start,
                                const EigenvectorOptions& options) {
  Eigenvector out;
  const Eigen::VectorXcd massC = mass.cast<Complex>();
  auto normM = [&](const CVecE& v) { return std::sqrt(std::max(0.0, innerM(v, massC, v).real())); };
  CVecE z = start / normM(start);
  CVecE Az = A * z;
  double lambda = z.dot(Az).real();  // z^H A z (Eigen's dot conjugates the first argument)
  CVecE p;                           // the previous direction (empty at first)
  for (int it = 0; it < options.maxIterations; ++it) {
    CVecE w = solve(Az - lambda * massC.cwiseProduct(z));
    out.iterations = it + 1;
    // An M-orthonormal basis of span{z, w, p} (Gram-Schmidt twice; a direction that is
    // numerically in the span of the others is dropped).
    std::vector<CVecE> basis{z}, Abasis{Az};
    for (CVecE* v : {&w, p.size() ? &p : nullptr}) {
      if (!v) continue;
      CVecE& u = *v;
      const double before = normM(u);
      for (int pass = 0; pass < 2; ++pass)
        for (const CVecE& b : basis) u -= innerM(b, massC, u) * b;
      const double after = normM(u);
      if (!(after > 1e-10 * before) || !(after > 0)) continue;
      u /= after;
      Abasis.push_back(A * u);
      basis.push_back(std::move(u));
    }
    const int k = static_cast<int>(basis.size());
    if (k == 1) break;  // the residual vanished: z is an eigenvector
    Eigen::MatrixXcd G(k, k);
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) G(i, j) = basis[i].dot(Abasis[j]);
    G = 0.5 * (G + G.adjoint()).eval();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> ritz(G);
    if (ritz.info() != Eigen::Success) break;
    const Eigen::VectorXcd c = ritz.eigenvectors().col(0);
    CVecE step = CVecE::Zero(z.size()), Astep = CVecE::Zero(z.size());
    for (int i = 1; i < k; ++i) step += c[i] * basis[i], Astep += c[i] * Abasis[i];
    // The new iterate and the direction it moved in (LOBPCG's p: the part outside z).
    z = c[0] * basis[0] + step;
    Az = c[0] * Abasis[0] + Astep;
    p = std::move(step);
    const double s = normM(z);
    z /= s, Az /= s;
    const double next = z.dot(Az).real();
    const bool done = std::abs(lambda - next) <= options.tolerance * std::abs(next);
    lambda = next;
    if (done) break;
  }
  // The phase inverse iteration converges to: the start vector's component along z.
  const Complex proj = innerM(z, massC, start);
  if (std::abs(proj) > 0) z *= proj / std::abs(proj);
  out.z = std::move(z);
  out.lambda = lambda;
  return out;
}

}  // namespace rmiq::field
