// SPDX-License-Identifier: MIT
#include "solver/split_cholesky.h"

#include <algorithm>
#include <new>
#include <stdexcept>
#include <thread>

#include "mesh/two_threads.h"
#include "solver/supernodal.h"

namespace rmiq::solver {

namespace {

template <class Scalar>
constexpr int kXtype = std::is_same_v<Scalar, double> ? CHOLMOD_REAL : CHOLMOD_COMPLEX;

template <class Scalar>
using Dense = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

// A itself, or a compressed copy in `storage`: the parts read A's values by position.
template <class SparseMatrix>
const SparseMatrix& compressedOf(const SparseMatrix& A, SparseMatrix& storage) {
  if (A.isCompressed()) return A;
  storage = A;
  storage.makeCompressed();
  return storage;
}

struct Common {
  cholmod_common c;
  Common() {
    cholmod_start(&c);
    c.print = 0;  // CHOLMOD prints warnings on stdout; failures are our status
    c.supernodal = CHOLMOD_SUPERNODAL;
    c.final_asis = 1;
  }
  ~Common() { cholmod_finish(&c); }
  Common(const Common&) = delete;
  Common& operator=(const Common&) = delete;
};

// A dense column vector seen by CHOLMOD.
template <class Scalar>
cholmod_dense denseView(Scalar* x, Index n) {
  cholmod_dense d{};
  d.nrow = d.d = d.nzmax = static_cast<size_t>(n);
  d.ncol = 1;
  d.x = x;
  d.xtype = kXtype<Scalar>;
  d.dtype = CHOLMOD_DOUBLE;
  return d;
}

}  // namespace

// One part: its interior unknowns (local 0 .. interior-1, in increasing global order) and the
// separator (local interior .., in separator order), as the lower triangle of Bi.
template <class Scalar>
struct SplitPart {
  Common common;
  cholmod_factor* L = nullptr;
  std::vector<int> global;  // local -> global unknown
  int interior = 0;
  std::vector<int> colPtr, rowIdx;
  std::vector<Scalar> values;
  std::vector<Index> source;     // entry -> position in A's values
  std::vector<char> conjugate;   // entry holds the conjugate (it lies above the diagonal in A)
  std::vector<int> position;     // local -> factor position (the inverse of L->Perm)
  std::vector<int> trailingSep;  // trailing factor position (from interior on) -> separator index
  Dense<Scalar> Lss;             // trailing block of the factor (factor order)
  SupernodeTree tree;            // for sparse forward solves

  ~SplitPart() {
    if (L) cholmod_free_factor(&L, &common.c);
  }
  int size() const { return static_cast<int>(global.size()); }
  void ensureTree() {  // after each analysis, on the first sparse forward solve
    if (tree.parent.size() != L->nsuper) tree = supernodeTree(*L);
  }
  cholmod_sparse view() {
    cholmod_sparse s{};
    s.nrow = s.ncol = global.size();
    s.nzmax = rowIdx.size();
    s.p = colPtr.data();
    s.i = rowIdx.data();
    s.x = values.empty() ? nullptr : values.data();
    s.stype = -1;
    s.itype = CHOLMOD_INT;
    s.xtype = values.empty() ? CHOLMOD_PATTERN : kXtype<Scalar>;
    s.dtype = CHOLMOD_DOUBLE;
    s.sorted = 1;
    s.packed = 1;
    return s;
  }
};

template <class Scalar>
struct SplitCholesky<Scalar>::Impl {
  SplitCholeskyOptions options;
  Index n = 0;
  std::vector<std::unique_ptr<SplitPart<Scalar>>> parts;  // one, or two and a separator
  std::vector<int> separator;                             // separator index -> global unknown
  std::vector<int> sepIndex;                              // global -> separator index or -1
  struct SepEntry {
    int row, col;
    Index source;
  };
  std::vector<SepEntry> sepEntries;  // the lower triangle of ASS
  Eigen::LLT<Dense<Scalar>> schur;   // of C1 + C2 - ASS
  bool factored = false;

  bool split() const { return parts.size() == 2; }
  Index k() const { return static_cast<Index>(separator.size()); }

  void clearSplit() {
    parts.clear();
    separator.clear();
    sepEntries.clear();
  }

  // A part of all unknowns, no separator.
  std::unique_ptr<SplitPart<Scalar>> wholePart(const SparseMatrix& A) const {
    auto part = std::make_unique<SplitPart<Scalar>>();
    part->global.resize(static_cast<size_t>(n));
    for (Index i = 0; i < n; ++i) part->global[static_cast<size_t>(i)] = static_cast<int>(i);
    part->interior = static_cast<int>(n);
    buildPart(A, *part);
    return part;
  }

  // One factorization, no separator.
  bool analyzeWhole(const SparseMatrix& A) {
    clearSplit();
    parts.push_back(wholePart(A));
    return analyzePart(*parts[0]);
  }

  // Bi's lower triangle from the lower triangle of A (local order), with its source positions.
  void buildPart(const SparseMatrix& A, SplitPart<Scalar>& part) const {
    std::vector<int> local(static_cast<size_t>(n), -1);
    for (int l = 0; l < part.size(); ++l) local[static_cast<size_t>(part.global[l])] = l;
    struct Entry {
      int row;
      char conj;
      Index source;
    };
    // Bucketed by column (a counting sort), then each column sorted by row: the order of one
    // sort by (column, row), without sorting all entries (the keys are distinct).
    auto forEachEntry = [&](auto&& visit) {
      for (Index c = 0; c < A.outerSize(); ++c) {
        const int lc = local[static_cast<size_t>(c)];
        if (lc < 0) continue;
        for (Index p = A.outerIndexPtr()[c]; p < A.outerIndexPtr()[c + 1]; ++p) {
          const Index r = A.innerIndexPtr()[p];
          const int lr = local[static_cast<size_t>(r)];
          if (r < c || lr < 0) continue;
          if (lr >= lc)
            visit(lc, Entry{lr, 0, p});
          else
            visit(lr, Entry{lc, 1, p});
        }
      }
    };
    const size_t cols = part.global.size();
    part.colPtr.assign(cols + 1, 0);
    forEachEntry([&](int col, const Entry&) { ++part.colPtr[static_cast<size_t>(col) + 1]; });
    for (size_t c = 0; c < cols; ++c) part.colPtr[c + 1] += part.colPtr[c];
    std::vector<Entry> entries(static_cast<size_t>(part.colPtr[cols]));
    std::vector<int> next(part.colPtr.begin(), part.colPtr.end() - 1);
    forEachEntry([&](int col, const Entry& e) { entries[static_cast<size_t>(next[col]++)] = e; });
    part.rowIdx.resize(entries.size());
    part.source.resize(entries.size());
    part.conjugate.resize(entries.size());
    for (size_t c = 0; c < cols; ++c) {
      const auto first = entries.begin() + part.colPtr[c],
                 last = entries.begin() + part.colPtr[c + 1];
      std::sort(first, last, [](const Entry& a, const Entry& b) { return a.row < b.row; });
    }
    for (size_t e = 0; e < entries.size(); ++e) {
      part.rowIdx[e] = entries[e].row;
      part.source[e] = entries[e].source;
      part.conjugate[e] = entries[e].conj;
    }
  }

  // Orders and analyses one part; with a separator it must end up last in the factor.
  bool analyzePart(SplitPart<Scalar>& part) const {
    cholmod_common& c = part.common.c;
    cholmod_sparse B = part.view();
    B.xtype = CHOLMOD_PATTERN;
    B.x = nullptr;
    if (!split()) {
      // AMD alone: METIS (tried by default) costs more than it saves on these mesh-like
      // patterns (igea: AMD 1.7-2.4 s, METIS 3.3 s, NESDIS 3.5 s for the relaxed Hessian).
      c.nmethods = 1;
      c.method[0].ordering = CHOLMOD_AMD;
      c.postorder = 1;
      part.L = cholmod_analyze(&B, &c);
    } else {
      std::vector<int> member(static_cast<size_t>(part.size()), 0), perm(member.size());
      std::fill(member.begin() + part.interior, member.end(), 1);
      if (!cholmod_camd(&B, nullptr, 0, member.data(), perm.data(), &c)) return false;
      c.nmethods = 1;
      c.method[0].ordering = CHOLMOD_GIVEN;
      // The postorder keeps the separator last when it is a chain at the top of the tree, as
      // usual; otherwise the analysis is redone without it.
      for (int postorder : {1, 0}) {
        c.postorder = postorder;
        part.L = cholmod_analyze_p(&B, perm.data(), nullptr, 0, &c);
        if (part.L == nullptr) return false;
        const int* P = static_cast<const int*>(part.L->Perm);
        bool last = true;
        for (int t = part.interior; t < part.size() && last; ++t) last = P[t] >= part.interior;
        if (last) break;
        cholmod_free_factor(&part.L, &c);
      }
    }
    if (part.L == nullptr) return false;
    const int* P = static_cast<const int*>(part.L->Perm);
    part.position.resize(static_cast<size_t>(part.size()));
    for (int t = 0; t < part.size(); ++t) part.position[static_cast<size_t>(P[t])] = t;
    part.trailingSep.clear();
    for (int t = part.interior; t < part.size(); ++t)
      part.trailingSep.push_back(P[t] - part.interior);
    part.tree = {};
    return true;
  }

  bool factorPart(const SparseMatrix& A, SplitPart<Scalar>& part) const {
    part.values.resize(part.rowIdx.size());
    const Scalar* a = A.valuePtr();
    for (size_t e = 0; e < part.values.size(); ++e)
      part.values[e] =
          part.conjugate[e] ? Eigen::numext::conj(a[part.source[e]]) : a[part.source[e]];
    cholmod_sparse B = part.view();
    cholmod_common& c = part.common.c;
    if (!cholmod_factorize(&B, part.L, &c) || c.status != CHOLMOD_OK || part.L->minor < part.L->n)
      return false;
    if (!split()) return true;
    // The trailing k x k block, from the supernodes that hold its columns.
    const int nk = part.size() - part.interior;
    part.Lss = Dense<Scalar>::Zero(nk, nk);
    const cholmod_factor& L = *part.L;
    if (!L.is_super) return false;
    const Supernodes<Scalar> sn(L);
    for (size_t s = 0; s < sn.count; ++s) {
      const int k1 = sn.firstColumn(s), k2 = k1 + sn.columns(s);
      if (k2 <= part.interior) continue;
      const Eigen::Map<const Dense<Scalar>> b = sn.block(s);
      const int* rows = sn.rowIndex(s);
      for (int j = std::max(k1, part.interior); j < k2; ++j)
        for (int i = j - k1; i < sn.height(s); ++i)
          part.Lss(rows[i] - part.interior, j - part.interior) = b(i, j - k1);
    }
    return true;
  }

  // Forward half of a split solve: ys[i] = Li^-1 P [bi; 0] (its trailing part is
  // -Lss,i^-1 Wi^H yi), yS = Ls^-1 (bS - W1^H y1 - W2^H y2).
  void forward(const Vector& b, std::vector<Vector>& ys, Vector& yS) const {
    ys.resize(2);
    auto run = [&](size_t p) {
      SplitPart<Scalar>& part = *parts[p];
      Vector z = Vector::Zero(part.size());
      for (int l = 0; l < part.interior; ++l)
        z[part.position[static_cast<size_t>(l)]] = b[part.global[l]];
      supernodalSolveL(*part.L, z.data());
      ys[p] = std::move(z);
    };
    onTwoThreads([&] { run(0); }, [&] { run(1); });
    Vector r(k());
    for (Index j = 0; j < k(); ++j) r[j] = b[separator[static_cast<size_t>(j)]];
    for (size_t p = 0; p < 2; ++p) {
      const Vector u = parts[p]->Lss.template triangularView<Eigen::Lower>() * ys[p].tail(k());
      for (Index t = 0; t < k(); ++t) r[parts[p]->trailingSep[static_cast<size_t>(t)]] += u[t];
    }
    yS = schur.matrixL().solve(r);
  }
};

template <class Scalar>
SplitCholesky<Scalar>::SplitCholesky(const SplitCholeskyOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
}
template <class Scalar>
SplitCholesky<Scalar>::~SplitCholesky() = default;

template <class Scalar>
bool SplitCholesky<Scalar>::analyzePattern(const SparseMatrix& Ain) {
  Impl& m = *impl_;
  SparseMatrix storage;
  const SparseMatrix& A = compressedOf(Ain, storage);
  m.n = A.rows();
  m.clearSplit();
  m.factored = false;
  std::vector<int> side(static_cast<size_t>(m.n), 0);  // 0, 1 or 2 (separator)
  bool split =
      m.options.split && m.n >= m.options.minSize && std::thread::hardware_concurrency() > 1;
  if (split) {
    const auto whole = m.wholePart(A);  // the pattern for METIS
    cholmod_sparse B = whole->view();
    const auto ns = cholmod_bisect(&B, nullptr, 0, 1, side.data(), &whole->common.c);
    Index count[3] = {0, 0, 0};
    for (int s : side) ++count[s >= 0 && s <= 2 ? s : 2];
    split = ns > 0 && whole->common.c.status == CHOLMOD_OK && count[0] > 0 && count[1] > 0 &&
            static_cast<double>(count[2]) <=
                m.options.maxSeparatorFraction * static_cast<double>(m.n) &&
            count[2] <= m.options.maxSeparator;
    // The parts must not touch (a separator's definition; checked, not assumed).
    for (Index c = 0; split && c < A.outerSize(); ++c)
      for (typename SparseMatrix::InnerIterator it(A, c); it; ++it)
        if (side[static_cast<size_t>(c)] + side[static_cast<size_t>(it.row())] == 1) split = false;
  }
  if (split) {
    m.sepIndex.assign(static_cast<size_t>(m.n), -1);
    for (Index i = 0; i < m.n; ++i)
      if (side[static_cast<size_t>(i)] == 2) {
        m.sepIndex[static_cast<size_t>(i)] = static_cast<int>(m.separator.size());
        m.separator.push_back(static_cast<int>(i));
      }
    for (int p = 0; p < 2; ++p) {
      auto part = std::make_unique<SplitPart<Scalar>>();
      for (Index i = 0; i < m.n; ++i)
        if (side[static_cast<size_t>(i)] == p) part->global.push_back(static_cast<int>(i));
      part->interior = part->size();
      part->global.insert(part->global.end(), m.separator.begin(), m.separator.end());
      m.buildPart(A, *part);
      m.parts.push_back(std::move(part));
    }
    for (Index c = 0; c < A.outerSize(); ++c) {
      const int sc = m.sepIndex[static_cast<size_t>(c)];
      if (sc < 0) continue;
      for (Index p = A.outerIndexPtr()[c]; p < A.outerIndexPtr()[c + 1]; ++p) {
        const Index r = A.innerIndexPtr()[p];
        const int sr = m.sepIndex[static_cast<size_t>(r)];
        if (r >= c && sr >= 0) m.sepEntries.push_back({sr, sc, p});
      }
    }
    bool ok[2] = {false, false};
    onTwoThreads([&] { ok[0] = m.analyzePart(*m.parts[0]); },
                 [&] { ok[1] = m.analyzePart(*m.parts[1]); });
    if (ok[0] && ok[1]) return true;
  }
  return m.analyzeWhole(A);
}

template <class Scalar>
bool SplitCholesky<Scalar>::factorize(const SparseMatrix& Ain) {
  Impl& m = *impl_;
  m.factored = false;
  if (m.parts.empty()) throw std::logic_error("SplitCholesky::factorize before analyzePattern");
  SparseMatrix storage;
  const SparseMatrix& A = compressedOf(Ain, storage);
  if (!m.split()) return m.factored = m.factorPart(A, *m.parts[0]);
  // A split that fails (a part, or the Schur complement by rounding on a nearly singular A)
  // falls back to one factorization, so the split never refuses a matrix the plain
  // factorization accepts.
  auto whole = [&] { return m.factored = m.analyzeWhole(A) && m.factorPart(A, *m.parts[0]); };
  bool ok[2] = {false, false};
  onTwoThreads([&] { ok[0] = m.factorPart(A, *m.parts[0]); },
               [&] { ok[1] = m.factorPart(A, *m.parts[1]); });
  if (!ok[0] || !ok[1]) return whole();
  // S = C1 + C2 - ASS, Ci = Lss,i Lss,i^H in the separator's order.
  const Index k = m.k();
  Dense<Scalar> S = Dense<Scalar>::Zero(k, k);
  for (const auto& part : m.parts) {
    Dense<Scalar> C(k, k);
    C.template triangularView<Eigen::Lower>() =
        part->Lss.template triangularView<Eigen::Lower>() * part->Lss.adjoint();
    for (Index b = 0; b < k; ++b) {
      const int sb = part->trailingSep[static_cast<size_t>(b)];
      for (Index a = b; a < k; ++a) {
        const int sa = part->trailingSep[static_cast<size_t>(a)];
        if (sa >= sb)
          S(sa, sb) += C(a, b);
        else
          S(sb, sa) += Eigen::numext::conj(C(a, b));
      }
    }
  }
  for (const auto& e : m.sepEntries) S(e.row, e.col) -= A.valuePtr()[e.source];
  m.schur.compute(S);  // reads the lower triangle
  if (m.schur.info() != Eigen::Success) return whole();
  return m.factored = true;
}

template <class Scalar>
typename SplitCholesky<Scalar>::Vector SplitCholesky<Scalar>::solve(const Vector& b) const {
  const Impl& m = *impl_;
  if (!m.factored) throw std::logic_error("SplitCholesky::solve without a factorization");
  Vector x(m.n);
  if (!m.split()) {
    SplitPart<Scalar>& part = *m.parts[0];
    Vector bb = b;
    cholmod_dense bd = denseView(bb.data(), bb.size());
    cholmod_dense* xs = cholmod_solve(CHOLMOD_A, part.L, &bd, &part.common.c);
    if (xs == nullptr) throw std::bad_alloc();
    x = Eigen::Map<const Vector>(static_cast<const Scalar*>(xs->x), m.n);
    cholmod_free_dense(&xs, &part.common.c);
    return x;
  }
  std::vector<Vector> ys;
  Vector yS;
  m.forward(b, ys, yS);
  const Vector xS = m.schur.matrixU().solve(yS);
  auto back = [&](size_t p) {
    SplitPart<Scalar>& part = *m.parts[p];
    const Index k = m.k();
    Vector xt(k);
    for (Index t = 0; t < k; ++t) xt[t] = xS[part.trailingSep[static_cast<size_t>(t)]];
    Vector w = ys[p];
    w.tail(k) = part.Lss.adjoint().template triangularView<Eigen::Upper>() * xt;
    supernodalSolveLt(*part.L, w.data());
    for (int l = 0; l < part.interior; ++l)
      x[part.global[l]] = w[part.position[static_cast<size_t>(l)]];
  };
  onTwoThreads([&] { back(0); }, [&] { back(1); });
  for (Index j = 0; j < m.k(); ++j) x[m.separator[static_cast<size_t>(j)]] = xS[j];
  return x;
}

template <class Scalar>
typename SplitCholesky<Scalar>::SparseMatrix SplitCholesky<Scalar>::forwardSolve(
    const SparseMatrix& B) const {
  const Impl& m = *impl_;
  if (!m.factored) throw std::logic_error("SplitCholesky::forwardSolve without a factorization");
  using Triplet = Eigen::Triplet<Scalar>;
  std::vector<Triplet> out;
  if (!m.split()) {
    SplitPart<Scalar>& part = *m.parts[0];
    part.ensureTree();
    // Two halves of the columns on two threads when there are enough to pay for the second.
    const Index cols = B.cols();
    if (cols >= 32 && std::thread::hardware_concurrency() > 1) {
      std::vector<Triplet> second;
      onTwoThreads([&] { supernodalForward(*part.L, part.tree, B, 0, cols / 2, out); },
                   [&] { supernodalForward(*part.L, part.tree, B, cols / 2, cols, second); });
      out.insert(out.end(), second.begin(), second.end());
    } else {
      supernodalForward(*part.L, part.tree, B, 0, cols, out);
    }
    SparseMatrix W(m.n, B.cols());
    W.setFromTriplets(out.begin(), out.end());
    return W;
  }
  // Rows of W: part 1's interior (its factor order), part 2's, then the separator.
  const Index k = m.k(), cols = B.cols();
  std::vector<std::vector<Triplet>> interior(2);
  std::vector<Dense<Scalar>> trailing(2);
  std::vector<SparseMatrix> Bp(2);  // B's rows in each part (local order)
  for (size_t p = 0; p < 2; ++p) {
    SplitPart<Scalar>& part = *m.parts[p];
    part.ensureTree();
    std::vector<int> local(static_cast<size_t>(m.n), -1);
    for (int l = 0; l < part.interior; ++l) local[static_cast<size_t>(part.global[l])] = l;
    std::vector<Triplet> t;
    for (Index c = 0; c < cols; ++c)
      for (typename SparseMatrix::InnerIterator it(B, c); it; ++it)
        if (local[static_cast<size_t>(it.row())] >= 0)
          t.emplace_back(local[static_cast<size_t>(it.row())], c, it.value());
    Bp[p].resize(part.size(), cols);
    Bp[p].setFromTriplets(t.begin(), t.end());
    trailing[p] = Dense<Scalar>::Zero(k, cols);
  }
  // Columns first..last of part p's solve, into interior[p] (through `w`) and trailing[p].
  auto run = [&](size_t p, Index first, Index last, std::vector<Triplet>& w) {
    SplitPart<Scalar>& part = *m.parts[p];
    std::vector<Triplet> all;
    supernodalForward(*part.L, part.tree, Bp[p], first, last, all);
    const Index offset = p == 0 ? 0 : m.parts[0]->interior;
    for (const Triplet& e : all) {
      if (e.row() < part.interior)
        w.emplace_back(offset + e.row(), e.col(), e.value());
      else
        trailing[p](e.row() - part.interior, e.col()) = e.value();
    }
  };
  // Every column is solved on its own (its workspace is cleared after it), so any split of the
  // columns between the threads gives the same W. One thread solves the smaller part and the
  // last columns of the larger one, the other the first columns of the larger part, in
  // proportion to the parts' factor entries: a part each left the smaller part's thread idle
  // most of the time (botijo's relaxed Hessian: 1.7M and 3.2M entries).
  const double size0 = static_cast<double>(m.parts[0]->L->xsize),
               size1 = static_cast<double>(m.parts[1]->L->xsize);
  const size_t large = size1 >= size0 ? 1 : 0, small = 1 - large;
  const double sl = std::max(size0, size1), ss = std::min(size0, size1);
  // The larger part's columns split..cols go to the smaller part's thread: both then have
  // about (sl + ss) / 2 entries' worth of columns.
  const Index split =
      sl > 0 ? std::clamp<Index>(std::lround(static_cast<double>(cols) * (sl + ss) / (2 * sl)), 0,
                                 cols)
             : cols;
  std::vector<Triplet> head, tail;
  onTwoThreads(
      [&] {
        run(small, 0, cols, interior[small]);
        run(large, split, cols, tail);
      },
      [&] { run(large, 0, split, head); });
  interior[large] = std::move(head);
  interior[large].insert(interior[large].end(), tail.begin(), tail.end());
  Dense<Scalar> R = Dense<Scalar>::Zero(k, cols);
  for (Index c = 0; c < cols; ++c)
    for (typename SparseMatrix::InnerIterator it(B, c); it; ++it)
      if (m.sepIndex[static_cast<size_t>(it.row())] >= 0)
        R(m.sepIndex[static_cast<size_t>(it.row())], c) += it.value();
  for (size_t p = 0; p < 2; ++p) {
    const Dense<Scalar> U = m.parts[p]->Lss.template triangularView<Eigen::Lower>() * trailing[p];
    for (Index t = 0; t < k; ++t)
      R.row(m.parts[p]->trailingSep[static_cast<size_t>(t)]) += U.row(t);
  }
  m.schur.matrixL().solveInPlace(R);
  out = std::move(interior[0]);
  out.insert(out.end(), interior[1].begin(), interior[1].end());
  const Index first = m.n - k;
  for (Index c = 0; c < cols; ++c)
    for (Index j = 0; j < k; ++j)
      if (R(j, c) != Scalar(0)) out.emplace_back(first + j, c, R(j, c));
  SparseMatrix W(m.n, cols);
  W.setFromTriplets(out.begin(), out.end());
  return W;
}

template <class Scalar>
typename SplitCholesky<Scalar>::SparseMatrix SplitCholesky<Scalar>::forwardSolveDense(
    const SparseMatrix& B) const {
  const Impl& m = *impl_;
  if (!m.factored) throw std::logic_error("SplitCholesky::forwardSolve without a factorization");
  Dense<Scalar> W(m.n, B.cols());
  for (Index c = 0; c < B.cols(); ++c) {
    const Vector b = B.col(c);
    if (!m.split()) {
      SplitPart<Scalar>& part = *m.parts[0];
      Vector bb = b;
      cholmod_dense bd = denseView(bb.data(), bb.size());
      cholmod_dense* pb = cholmod_solve(CHOLMOD_P, part.L, &bd, &part.common.c);
      cholmod_dense* w = pb ? cholmod_solve(CHOLMOD_L, part.L, pb, &part.common.c) : nullptr;
      cholmod_free_dense(&pb, &part.common.c);
      if (w == nullptr) throw std::bad_alloc();
      W.col(c) = Eigen::Map<const Vector>(static_cast<const Scalar*>(w->x), m.n);
      cholmod_free_dense(&w, &part.common.c);
      continue;
    }
    std::vector<Vector> ys;
    Vector yS;
    m.forward(b, ys, yS);
    const Index i0 = m.parts[0]->interior, i1 = m.parts[1]->interior;
    W.col(c) << ys[0].head(i0), ys[1].head(i1), yS;
  }
  return W.sparseView();
}

template <class Scalar>
Index SplitCholesky<Scalar>::separatorSize() const {
  return impl_->k();
}

template <class Scalar>
double SplitCholesky<Scalar>::largestPartFraction() const {
  const Impl& m = *impl_;
  if (!m.split() || m.n == 0) return 1.0;
  return static_cast<double>(std::max(m.parts[0]->interior, m.parts[1]->interior)) /
         static_cast<double>(m.n);
}

template class SplitCholesky<double>;
template class SplitCholesky<std::complex<double>>;

}  // namespace rmiq::solver
