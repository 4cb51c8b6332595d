// SPDX-License-Identifier: MIT
// The interior point's Newton matrix M = H + C^T diag(w) C, formed every iteration with a new w.
// Its pattern does not change within a solve, so it is built once, with the position in M of
// every product a_ri a_rj; each iteration then scatters w_r a_ri a_rj into a copy of H's values.
// The generic sparse product (sort and merge per column, every iteration) spent about half of
// the Input_wheel remesh (edge-rel 0.05, 1303 separators of ~66 terms) in Eigen's
// conservative_sparse_sparse_product.
#pragma once
#include <Eigen/Dense>
#include <vector>

#include "solver/qp.h"

namespace rmiq::solver {

class NormalMatrix {
 public:
  // H: symmetric n x n (both triangles or the lower one are read: its lower triangle is used).
  // C: m x n. The lower triangle of the result is what SparseCholesky reads.
  // maxPairs, maxDense: the limits of the modes below (tests force each mode with them).
  NormalMatrix(const SparseMatrix& H, const SparseMatrix& C, double maxPairs = 4e7,
               Index maxDense = 8000);
  // Lower triangle of H + C^T diag(w) C (w.size() == C.rows()); valid until the next call.
  const SparseMatrix& assemble(const Vector& w);

 private:
  SparseMatrix m_;               // pattern of the lower triangle of H + C^T C
  std::vector<double> hValues_;  // H on that pattern
  std::vector<int> rowStart_;    // per row of C: its terms in cols_/vals_
  std::vector<int> cols_;        // column of each term, ascending within a row
  std::vector<double> vals_;     // coefficient of each term
  std::vector<int> slot_;        // per pair (a >= b) of terms of a row, in row order
  // Slots: pairs <= 4e7. Dense: more pairs (rows of hundreds of terms), n <= 8000: they are
  // accumulated in a dense lower triangle and gathered into the pattern. Generic: Eigen's
  // product every time.
  enum class Mode { Slots, Dense, Generic } mode_ = Mode::Slots;
  SparseMatrix h_, c_;     // Dense: H's lower triangle; Generic: H and C
  Eigen::MatrixXd dense_;  // Dense: the accumulator
};

}  // namespace rmiq::solver
