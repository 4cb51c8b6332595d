// SPDX-License-Identifier: MIT
#include "solver/cholesky.h"

#include <algorithm>
#include <exception>
#include <new>
#include <stdexcept>
#include <thread>

#ifdef RMIQ_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#else
#include <Eigen/SparseCholesky>
#endif

namespace rmiq::solver {

#ifdef RMIQ_HAVE_CHOLMOD
namespace {

// Eigen's wrapper keeps the CHOLMOD factor to itself; the sparse forward solve reads its
// supernodes.
struct SupernodalLlt : Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> {
  const cholmod_factor* factor() const { return this->m_cholmodFactor; }
};

// The supernodal elimination tree of a factor, for the reach of a sparse right-hand side.
struct SupernodeTree {
  std::vector<int> superOf;   // factor column -> its supernode
  std::vector<int> parent;    // supernode -> parent supernode, -1 at a root
  std::vector<int> position;  // original row -> factor column (the inverse of Perm)
};

SupernodeTree supernodeTree(const cholmod_factor& L) {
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

}  // namespace
#endif

struct SparseCholesky::Impl {
#ifdef RMIQ_HAVE_CHOLMOD
  SupernodalLlt llt;
  mutable SupernodeTree tree;  // built on the first sparse forward solve after an analysis
#else
  Eigen::SimplicialLLT<SparseMatrix, Eigen::Lower> llt;
#endif
};

SparseCholesky::SparseCholesky() : impl_(std::make_unique<Impl>()) {
#ifdef RMIQ_HAVE_CHOLMOD
  cholmod_common& c = impl_->llt.cholmod();
  c.print = 0;  // CHOLMOD prints warnings on stdout; failures are our status
  // AMD alone: METIS (tried by default) costs more than it saves on these mesh-like patterns
  // (igea: AMD 1.7-2.4 s, METIS 3.3 s, NESDIS 3.5 s for the relaxed Hessian).
  c.nmethods = 1;
  c.method[0].ordering = CHOLMOD_AMD;
  c.postorder = 1;
#endif
}
SparseCholesky::~SparseCholesky() = default;

void SparseCholesky::analyzePattern(const SparseMatrix& A) {
  impl_->llt.analyzePattern(A);
#ifdef RMIQ_HAVE_CHOLMOD
  impl_->tree = {};
#endif
}

bool SparseCholesky::factorize(const SparseMatrix& A) {
  impl_->llt.factorize(A);
  return impl_->llt.info() == Eigen::Success;
}

Vector SparseCholesky::solve(const Vector& b) const {
  return impl_->llt.solve(b);
}

#ifdef RMIQ_HAVE_CHOLMOD
// Column by column: only the supernodes on the paths from the column's entries to the roots
// are touched (in increasing order, which is bottom-up), each with a dense triangular solve of
// its diagonal block and a product with the block below it. For the local rows of the relaxed
// stage this is a small part of the factor; a dense solve would read all of it twice.
SparseMatrix SparseCholesky::forwardSolve(const SparseMatrix& B) const {
  const cholmod_factor* L = impl_->llt.factor();
  if (L == nullptr || !L->is_super || !L->is_ll || L->itype != CHOLMOD_INT ||
      L->xtype != CHOLMOD_REAL)
    return forwardSolveDense(B);
  SupernodeTree& tree = impl_->tree;
  if (tree.parent.size() != L->nsuper) tree = supernodeTree(*L);
  const int* super = static_cast<const int*>(L->super);
  const int* pi = static_cast<const int*>(L->pi);
  const int* px = static_cast<const int*>(L->px);
  const int* rows = static_cast<const int*>(L->s);
  const double* Lx = static_cast<const double*>(L->x);
  const Index n = static_cast<Index>(L->n);
  // Columns [first, last) into `out`; every column by the same operations whichever thread
  // solves it, so the result does not depend on the split.
  auto solveColumns = [&](Index first, Index last, std::vector<Eigen::Triplet<double>>& out) {
    Vector x = Vector::Zero(n);
    std::vector<char> reached(L->nsuper, 0);
    std::vector<int> reach;
    Vector local, update;
    for (Index j = first; j < last; ++j) {
      reach.clear();
      for (SparseMatrix::InnerIterator it(B, j); it; ++it) {
        const int k = tree.position[static_cast<size_t>(it.row())];
        x[k] += it.value();
        for (int s = tree.superOf[static_cast<size_t>(k)];
             s >= 0 && !reached[static_cast<size_t>(s)]; s = tree.parent[static_cast<size_t>(s)]) {
          reached[static_cast<size_t>(s)] = 1;
          reach.push_back(s);
        }
      }
      std::sort(reach.begin(), reach.end());  // a parent has a larger index than its children
      for (int s : reach) {
        const int k1 = super[s], ncols = super[s + 1] - k1, nrows = pi[s + 1] - pi[s];
        const Eigen::Map<const Eigen::MatrixXd> block(Lx + px[s], nrows, ncols);
        local = x.segment(k1, ncols);
        block.topRows(ncols).triangularView<Eigen::Lower>().solveInPlace(local);
        x.segment(k1, ncols) = local;
        if (nrows > ncols) {
          update.noalias() = block.bottomRows(nrows - ncols) * local;
          const int* below = rows + pi[s] + ncols;
          for (int r = 0; r < nrows - ncols; ++r) x[below[r]] -= update[r];
        }
      }
      for (int s : reach) {
        reached[static_cast<size_t>(s)] = 0;
        for (int k = super[s]; k < super[s + 1]; ++k) {
          if (x[k] != 0) out.emplace_back(k, j, x[k]);
          x[k] = 0;
        }
      }
    }
  };
  // Two halves on two threads when there are enough columns to pay for the second one
  // (igea's lazy rounds: 0.8 s of forward solves for 195 rows).
  const Index k = B.cols();
  std::vector<Eigen::Triplet<double>> out, second;
  if (k >= 32 && std::thread::hardware_concurrency() > 1) {
    std::exception_ptr failed;  // (out of memory) rethrown here, not std::terminate
    std::thread helper([&] {
      try {
        solveColumns(k / 2, k, second);
      } catch (...) {
        failed = std::current_exception();
      }
    });
    try {
      solveColumns(0, k / 2, out);
    } catch (...) {
      helper.join();
      throw;
    }
    helper.join();
    if (failed) std::rethrow_exception(failed);
    out.insert(out.end(), second.begin(), second.end());
  } else {
    solveColumns(0, k, out);
  }
  SparseMatrix W(n, B.cols());
  W.setFromTriplets(out.begin(), out.end());
  return W;
}

SparseMatrix SparseCholesky::forwardSolveDense(const SparseMatrix& B) const {
  // Without the supernodes: W = L^-1 P B through CHOLMOD's own permutation and L solves.
  cholmod_common& c = const_cast<SupernodalLlt&>(impl_->llt).cholmod();
  cholmod_factor* L = const_cast<cholmod_factor*>(impl_->llt.factor());
  if (L == nullptr) throw std::logic_error("SparseCholesky::forwardSolve before factorize");
  Eigen::MatrixXd dense(B);
  cholmod_dense b = Eigen::viewAsCholmod(dense);
  cholmod_dense* pb = cholmod_solve(CHOLMOD_P, L, &b, &c);
  cholmod_dense* w = pb ? cholmod_solve(CHOLMOD_L, L, pb, &c) : nullptr;
  if (w == nullptr) {
    cholmod_free_dense(&pb, &c);
    throw std::bad_alloc();  // CHOLMOD's only failure here: out of memory
  }
  const Eigen::Map<const Eigen::MatrixXd> wm(static_cast<const double*>(w->x), B.rows(), B.cols());
  SparseMatrix W = wm.sparseView();
  cholmod_free_dense(&pb, &c);
  cholmod_free_dense(&w, &c);
  return W;
}
#else
SparseMatrix SparseCholesky::forwardSolve(const SparseMatrix& B) const {
  return forwardSolveDense(B);
}

SparseMatrix SparseCholesky::forwardSolveDense(const SparseMatrix& B) const {
  // Eigen's factor is P A P' = L L'.
  Eigen::MatrixXd pb = impl_->llt.permutationP() * Eigen::MatrixXd(B);
  impl_->llt.matrixL().solveInPlace(pb);
  return pb.sparseView();
}
#endif

Eigen::MatrixXd gramMatrix(const SparseMatrix& W) {
  const Eigen::SparseMatrix<double, Eigen::RowMajor> R = W;
  const Index k = W.cols();
  // A row of m entries costs m^2 / 2 scattered updates, or k^2 / 2 in the dense product (many
  // times faster per entry): dense from a quarter of the columns on.
  std::vector<Index> longRows;
  for (Index r = 0; r < R.rows(); ++r)
    if (4 * R.row(r).nonZeros() > k) longRows.push_back(r);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(k, k);
  if (!longRows.empty()) {
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(static_cast<Index>(longRows.size()), k);
    for (size_t i = 0; i < longRows.size(); ++i)
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(R, longRows[i]); it; ++it)
        D(static_cast<Index>(i), it.col()) = it.value();
    K.selfadjointView<Eigen::Lower>().rankUpdate(D.transpose());
  }
  size_t next = 0;  // the next long row
  for (Index r = 0; r < R.rows(); ++r) {
    if (next < longRows.size() && longRows[next] == r) {
      ++next;
      continue;
    }
    const Index begin = R.outerIndexPtr()[r], end = R.outerIndexPtr()[r + 1];
    const int* col = R.innerIndexPtr();
    const double* val = R.valuePtr();
    for (Index a = begin; a < end; ++a)  // columns ascending: (col[a], col[b]) lies below
      for (Index b = begin; b <= a; ++b) K(col[a], col[b]) += val[a] * val[b];
  }
  for (Index j = 0; j < k; ++j)
    for (Index i = 0; i < j; ++i) K(i, j) = K(j, i);
  return K;
}

const char* SparseCholesky::backend() {
#ifdef RMIQ_HAVE_CHOLMOD
  return "cholmod-supernodal";
#else
  return "eigen-simplicial";
#endif
}

}  // namespace rmiq::solver
