// SPDX-License-Identifier: MIT
// Sparse Cholesky on two cores by one level of nested dissection, for the large positive
// definite systems of the cross field (complex Hermitian) and the relaxed parametrization.
//
// A vertex separator S of the graph of A (METIS, through cholmod_bisect) splits the other
// unknowns into two parts that share no entry:
//     A = [A11 0 A1S; 0 A22 A2S; AS1 AS2 ASS].
// Each part i is factored on its own thread together with the separator: the principal
// submatrix Bi = [Aii AiS; ASi ASS] is positive definite (as every principal submatrix of A),
// and with S ordered last (CAMD) the trailing block of its factor gives
//     Ci = Lss,i Lss,i^H = ASS - ASi Aii^-1 AiS,
// so the Schur complement of both parts is C1 + C2 - ASS, factored densely. A solve is one
// forward and one backward solve with each part's factor (in parallel) and two dense
// triangular solves with the separator's. Systems below `minSize`, or whose separator is
// too large to pay for its dense work, get one supernodal factorization (CHOLMOD, AMD).
#pragma once
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <complex>
#include <memory>

#include "mesh/meshes.h"

namespace rmiq::solver {

struct SplitCholeskyOptions {
  // Smaller systems: one factorization. The split's results differ from one factorization's
  // in the last bits, and the remesher's coarse scale ladder is chaotic in them: with the
  // split from 30000 on (botijo, face, rolling_stage and Input_wheel split too), all 18 sweep
  // results of the first three changed, their quads by a geometric mean factor of 1.02, 1.37
  // and 1.18 (face 0.2: 343 -> 1222), and Input_wheel (56k unknowns, whose searches stop on
  // time) failed at three sizes on a loaded machine. From 70000 on botijo (82k), rolling_stage
  // (100k) and igea (269k) split: botijo field 0.41 -> 0.3 s, relaxed -0.15 s; igea field
  // 2.7 -> 2.2-2.6 s, relaxed 2.8 -> 2.2-2.4 s.
  Index minSize = 70000;
  double maxSeparatorFraction = 0.02;  // a separator of more unknowns than this fraction: one
  Index maxSeparator = 2000;           // nor more than this many (its dense blocks: 3 k^2 scalars)
  bool split = true;                   // false: always one factorization
};

template <class Scalar>
class SplitCholesky {
 public:
  using SparseMatrix = Eigen::SparseMatrix<Scalar>;  // column major, the lower triangle is read
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  explicit SplitCholesky(const SplitCholeskyOptions& options = {});
  ~SplitCholesky();
  SplitCholesky(const SplitCholesky&) = delete;
  SplitCholesky& operator=(const SplitCholesky&) = delete;

  // Symbolic analysis (partition, orderings) for the pattern of A; false if CHOLMOD failed.
  bool analyzePattern(const SparseMatrix& A);
  // Numeric factorization of an A with the analysed pattern; false if A is not positive
  // definite (or CHOLMOD failed). A split that fails is redone as one factorization.
  bool factorize(const SparseMatrix& A);
  Vector solve(const Vector& b) const;
  // W = L^-1 P B for a sparse B, so that B^H A^-1 B = W^H W (the rows of W are in an order of
  // the factors, the same for every call after one analysis). A column only touches the
  // supernodes on the paths from its entries to the roots.
  SparseMatrix forwardSolve(const SparseMatrix& B) const;
  SparseMatrix forwardSolveDense(const SparseMatrix& B) const;  // the same, by dense solves

  // Unknowns in the separator (0: one factorization).
  Index separatorSize() const;
  // The largest part's share of the unknowns (1 for one factorization).
  double largestPartFraction() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

extern template class SplitCholesky<double>;
extern template class SplitCholesky<std::complex<double>>;

}  // namespace rmiq::solver
