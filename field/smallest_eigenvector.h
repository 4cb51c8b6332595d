// SPDX-License-Identifier: MIT
// The eigenvector of the smallest eigenvalue of A z = lambda M z (A Hermitian positive
// definite, sparse; M diagonal positive), for the smoothest cross field (Knoeppel et al. 2013,
// Sec. 5: the field of least energy per unit area).
//
// Method: LOBPCG with block size one (Knyazev, "Toward the optimal preconditioned eigensolver:
// locally optimal block preconditioned conjugate gradient method", SIAM J. Sci. Comput. 23,
// 2001), preconditioned by the exact solve with A: each step is one solve w = A^-1 r with the
// residual r = A z - lambda M z, then the Rayleigh-Ritz step on span{z, w, p} (p the previous
// step's direction). Inverse iteration, z <- A^-1 M z, uses the same one solve per step but
// only span{z}: its error shrinks by lambda_1 / lambda_2 per step, LOBPCG's about by the
// square of that ratio's conjugate-gradient factor, so it needs far fewer solves when the
// eigengap is small (botijo: the inverse iteration was stopped at its limit of 30 steps).
#pragma once
#include <Eigen/Sparse>
#include <complex>
#include <functional>

namespace rmiq::field {

using CVecE = Eigen::VectorXcd;

struct EigenvectorOptions {
  int maxIterations = 30;
  // Stop when the Rayleigh quotient changes by less than this (relative) in a step.
  double tolerance = 1e-5;
};

struct Eigenvector {
  CVecE z;             // M-normalized; phase such that z^H M start is real and positive
  double lambda = 0;   // its Rayleigh quotient z^H A z / z^H M z
  int iterations = 0;  // solves with A
};

// `A` Hermitian (both triangles stored), `mass` the diagonal of M, `solve` applies A^-1.
Eigenvector smallestEigenvector(const Eigen::SparseMatrix<std::complex<double>>& A,
                                const Eigen::VectorXd& mass,
                                const std::function<CVecE(const CVecE&)>& solve, const CVecE& start,
                                const EigenvectorOptions& options = {});

}  // namespace rmiq::field
