// SPDX-License-Identifier: MIT
// Internal to solver/: sparse forward solves with a CHOLMOD supernodal LL^H factor.
#pragma once
#include <cholmod.h>
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <algorithm>
#include <vector>

#include "mesh/meshes.h"

namespace rmiq::solver {

// The supernodal elimination tree of a factor, for the reach of a sparse right-hand side.
struct SupernodeTree {
  std::vector<int> superOf;   // factor column -> its supernode
  std::vector<int> parent;    // supernode -> parent supernode, -1 at a root
  std::vector<int> position;  // original row -> factor column (the inverse of Perm)
};

inline SupernodeTree supernodeTree(const cholmod_factor& L) {
  SupernodeTree t;
  const auto n = static_cast<size_t>(L.n);
  const auto ns = static_cast<size_t>(L.nsuper);
  const int* super = static_cast<const int*>(L.super);
  const int* pi = static_cast<const int*>(L.pi);
  const int* rows = static_cast<const int*>(L.s);
  const int* perm = static_cast<const int*>(L.Perm);
  t.superOf.resize(n);
  t.parent.assign(ns, -1);
  t.position.resize(n);
  for (size_t s = 0; s < ns; ++s) {
    for (int k = super[s]; k < super[s + 1]; ++k)
      t.superOf[static_cast<size_t>(k)] = static_cast<int>(s);
  }
  for (size_t s = 0; s < ns; ++s) {
    const int ncols = super[s + 1] - super[s];
    // The first row below the diagonal block lies in the parent.
    if (pi[s + 1] - pi[s] > ncols)
      t.parent[s] = t.superOf[static_cast<size_t>(rows[pi[s] + ncols])];
  }
  for (size_t k = 0; k < n; ++k) t.position[static_cast<size_t>(perm[k])] = static_cast<int>(k);
  return t;
}

// The supernodes of a CHOLMOD supernodal LL^H factor: supernode s holds the factor columns
// [firstColumn(s), firstColumn(s) + columns(s)) as a dense column-major block of height(s)
// rows, its diagonal block on top, the rows below it listed by rowsBelow(s).
template <class Scalar>
struct Supernodes {
  using Mat = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vec = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  explicit Supernodes(const cholmod_factor& L)
      : count(L.nsuper),
        super(static_cast<const int*>(L.super)),
        pi(static_cast<const int*>(L.pi)),
        px(static_cast<const int*>(L.px)),
        rows(static_cast<const int*>(L.s)),
        x(static_cast<const Scalar*>(L.x)) {}

  int firstColumn(size_t s) const { return super[s]; }
  int columns(size_t s) const { return super[s + 1] - super[s]; }
  int height(size_t s) const { return pi[s + 1] - pi[s]; }
  const int* rowIndex(size_t s) const { return rows + pi[s]; }
  const int* rowsBelow(size_t s) const { return rowIndex(s) + columns(s); }
  Eigen::Map<const Mat> block(size_t s) const {
    return Eigen::Map<const Mat>(x + px[s], height(s), columns(s));
  }

  // Forward substitution through s: its columns of x := diagonal block^-1 x, then the rows
  // below lose the block below times them.
  void forwardStep(size_t s, Eigen::Ref<Vec> v, Vec& update) const {
    const int k1 = firstColumn(s), ncols = columns(s), nrows = height(s);
    const Eigen::Map<const Mat> b = block(s);
    auto vs = v.segment(k1, ncols);
    b.topRows(ncols).template triangularView<Eigen::Lower>().solveInPlace(vs);
    if (nrows > ncols) {
      update.noalias() = b.bottomRows(nrows - ncols) * vs;
      const int* below = rowsBelow(s);
      for (int r = 0; r < nrows - ncols; ++r) v[below[r]] -= update[r];
    }
  }

  // Backward substitution through s (with L^H): its columns of x lose the block below's
  // adjoint times the rows below, then := diagonal block^-H x.
  void backwardStep(size_t s, Eigen::Ref<Vec> v, Vec& gathered) const {
    const int k1 = firstColumn(s), ncols = columns(s), nrows = height(s);
    const Eigen::Map<const Mat> b = block(s);
    auto vs = v.segment(k1, ncols);
    if (nrows > ncols) {
      gathered.resize(nrows - ncols);
      const int* below = rowsBelow(s);
      for (int r = 0; r < nrows - ncols; ++r) gathered[r] = v[below[r]];
      vs.noalias() -= b.bottomRows(nrows - ncols).adjoint() * gathered;
    }
    b.topRows(ncols).template triangularView<Eigen::Lower>().adjoint().solveInPlace(vs);
  }

  size_t count;
  const int *super, *pi, *px, *rows;
  const Scalar* x;
};

// Columns [first, last) of W = L^-1 P B into `out` (rows in factor order). Column by column:
// only the supernodes on the paths from the column's entries to the roots are touched (in
// increasing order, which is bottom-up), each with a dense triangular solve of its diagonal
// block and a product with the block below it. For the local rows of the relaxed stage this
// is a small part of the factor; a dense solve would read all of it twice. Every column goes
// through the same operations whichever thread solves it.
template <class Scalar>
void supernodalForward(const cholmod_factor& L, const SupernodeTree& tree,
                       const Eigen::SparseMatrix<Scalar>& B, Index first, Index last,
                       std::vector<Eigen::Triplet<Scalar>>& out) {
  using Vec = typename Supernodes<Scalar>::Vec;
  const Supernodes<Scalar> sn(L);
  Vec x = Vec::Zero(static_cast<Index>(L.n));
  std::vector<char> reached(L.nsuper, 0);
  std::vector<int> reach;
  Vec update;
  for (Index j = first; j < last; ++j) {
    reach.clear();
    for (typename Eigen::SparseMatrix<Scalar>::InnerIterator it(B, j); it; ++it) {
      const int k = tree.position[static_cast<size_t>(it.row())];
      x[k] += it.value();
      for (int s = tree.superOf[static_cast<size_t>(k)]; s >= 0 && !reached[static_cast<size_t>(s)];
           s = tree.parent[static_cast<size_t>(s)]) {
        reached[static_cast<size_t>(s)] = 1;
        reach.push_back(s);
      }
    }
    std::sort(reach.begin(), reach.end());  // a parent has a larger index than its children
    for (int s : reach) sn.forwardStep(static_cast<size_t>(s), x, update);
    for (int s : reach) {
      reached[static_cast<size_t>(s)] = 0;
      for (int k = sn.firstColumn(s); k < sn.firstColumn(s) + sn.columns(s); ++k) {
        if (x[k] != Scalar(0)) out.emplace_back(k, j, x[k]);
        x[k] = Scalar(0);
      }
    }
  }
}

// x := L^-1 x and x := L^-H x for a dense x in factor order, supernode by supernode with
// Eigen's kernels. (CHOLMOD's own solves call OpenBLAS once per supernode, and OpenBLAS
// serialises concurrent callers on a lock: two parts solved on two threads were slower than
// one after the other.)
template <class Scalar>
void supernodalSolveL(const cholmod_factor& L, Scalar* xp) {
  const Supernodes<Scalar> sn(L);
  Eigen::Map<typename Supernodes<Scalar>::Vec> x(xp, static_cast<Index>(L.n));
  typename Supernodes<Scalar>::Vec update;
  for (size_t s = 0; s < sn.count; ++s) sn.forwardStep(s, x, update);
}

template <class Scalar>
void supernodalSolveLt(const cholmod_factor& L, Scalar* xp) {
  const Supernodes<Scalar> sn(L);
  Eigen::Map<typename Supernodes<Scalar>::Vec> x(xp, static_cast<Index>(L.n));
  typename Supernodes<Scalar>::Vec gathered;
  for (size_t s = sn.count; s-- > 0;) sn.backwardStep(s, x, gathered);
}

}  // namespace rmiq::solver
