// SPDX-License-Identifier: MIT
// The interior point's Newton matrix M = H + C^T diag(w) C, formed every iteration with a new w.
// Its pattern does not change within a solve, so it is built once; each iteration then forms
// M column by column: column j starts from H's, and every row r of C with a term in column j
// adds w_r a_rj a_r(i >= j) into a dense accumulator of n values (in cache), which is then
// gathered into the pattern. The generic sparse product (sort and merge per column, every
// iteration) spent about half of the Input_wheel remesh (edge-rel 0.05, 1303 separators of ~66
// terms) in Eigen's conservative_sparse_sparse_product; a precomputed position in M for every
// product a_ri a_rj (scattered in row order) still spent 23% of Input_wheel edge-rel 0.1 in
// its random writes into M and its 4 bytes per product.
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
  std::vector<int> colStart_;    // per column: its terms in colTerm_ (ascending rows)
  std::vector<int> colTerm_;     // the terms, column by column
  std::vector<int> termRow_;     // row of each term
  std::vector<double> acc_;      // the dense accumulator of one column
  std::vector<double> acc2_;     // the second thread's
  Index split_ = 0;              // columns [0, split_) on one thread, the rest on another
  // Columns: pairs of terms sharing a row <= 4e7 (the work of the symbolic product). Dense:
  // more pairs (rows of hundreds of terms), n <= 8000: they are accumulated in a dense lower
  // triangle and gathered into the pattern. Generic: Eigen's product every time.
  enum class Mode { Columns, Dense, Generic } mode_ = Mode::Columns;
  SparseMatrix h_, c_;     // Dense: H's lower triangle; Generic: H and C
  Eigen::MatrixXd dense_;  // Dense: the accumulator
};

}  // namespace rmiq::solver
