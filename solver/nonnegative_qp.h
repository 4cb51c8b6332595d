// SPDX-License-Identifier: MIT
// The dual of a QP with few inequalities: min 1/2 z'Kz - b'z subject to z >= 0, K = C H^-1 C'
// symmetric positive semidefinite (solver/qp.cpp's low-rank path: the multipliers of the
// rows C y >= d, and Kz - b = C y - d their slacks). A primal active-set method (Lawson and
// Hanson's NNLS, for a quadratic): the free set's Cholesky factor is extended by blocks and
// downdated by Givens rotations, so a lazy loop's next solve starts from the last multipliers
// and costs a few updates of one factor instead of an interior point's dense k x k
// factorization at each of its 15-20 iterations.
#pragma once
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "mesh/types.h"
#include "solver/qp.h"

namespace rmiq::solver {

struct NonnegativeQpOptions {
  // Optimal once every slack (Kz - b)_i of a bound z_i = 0 is at least -feasibilityTolerance.
  double feasibilityTolerance = 1e-10;
  // A row joins the free set only if its part orthogonal to the free rows keeps at least this
  // fraction of its squared norm (K_ii): dependent rows would make the factor singular.
  double dependenceTolerance = 1e-10;
  int maxIterations = 20000;     // free-set changes (each adds a block or removes rows)
  int maxBlock = 32;             // violated rows added at once (the most violated)
  double startThreshold = 1e-6;  // start multipliers below this times the largest are 0
};

struct NonnegativeQpResult {
  bool solved = false;  // false: stopped (rows that cannot hold together, or the iteration limit)
  Vector z;
  int iterations = 0;
  Index freeRows = 0;  // positive multipliers of the result
  std::string message;
};

// K given by the blocks the method needs (between the free rows and the candidates to join
// them) and products with the free columns: K = W'W is never formed for thousands of rows.
class NonnegativeQpMatrix {
 public:
  virtual ~NonnegativeQpMatrix() = default;
  virtual Index size() const = 0;  // m
  // K(rows, cols).
  virtual Eigen::MatrixXd block(const std::vector<Index>& rows,
                                const std::vector<Index>& cols) const = 0;
  // K(:, cols) x (all m rows).
  virtual Vector times(const std::vector<Index>& cols, const Vector& x) const = 0;
};

// `start` (optional, any size up to K's): multipliers to start from (a previous solve with the
// first rows); negative and tiny ones (NonnegativeQpOptions::startThreshold) are taken as 0.
NonnegativeQpResult solveNonnegativeQp(const NonnegativeQpMatrix& K, const Vector& b,
                                       const Vector& start,
                                       const NonnegativeQpOptions& options = {});
// The same for a dense K.
NonnegativeQpResult solveNonnegativeQp(const Eigen::MatrixXd& K, const Vector& b,
                                       const Vector& start,
                                       const NonnegativeQpOptions& options = {});

}  // namespace rmiq::solver
