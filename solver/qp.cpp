// SPDX-License-Identifier: MIT
// Equality elimination + Cholesky, and a Mehrotra predictor-corrector interior-point
// method for the inequalities (Nocedal & Wright, Numerical Optimization, 16.6).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <thread>

#include "mesh/two_threads.h"
#include "solver/active_set.h"
#include "solver/cholesky.h"
#include "solver/dense_cholesky.h"
#include "solver/elimination.h"
#include "solver/nonnegative_qp.h"
#include "solver/normal_matrix.h"
#include "solver/qp.h"

namespace rmiq::solver {
namespace {

constexpr double kEmptyRow = 1e-12;        // row coefficients below this (relative) vanish
constexpr double kDeterminedSlack = 1e-9;  // a determined row may miss its bound by this much

SparseMatrix rowsToMatrix(const std::vector<LinearRow>& rows, Index n, Vector& rhs) {
  std::vector<Eigen::Triplet<double>> t;
  rhs.resize(static_cast<Index>(rows.size()));
  for (size_t i = 0; i < rows.size(); ++i) {
    for (auto [v, a] : rows[i].terms) t.emplace_back(static_cast<Index>(i), v, a);
    rhs[i] = rows[i].rhs;
  }
  SparseMatrix m(static_cast<Index>(rows.size()), n);
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

double maxStep(const Vector& x, const Vector& dx) {
  double a = 1.0;
  for (Index i = 0; i < x.size(); ++i)
    if (dx[i] < 0) a = std::min(a, -x[i] / dx[i]);
  return a;
}

void finish(const QuadraticProblem& p, const std::vector<LinearRow>& inequalities, QpResult& r) {
  r.objective = objective(p, r.x);
  r.maxEqualityViolation = 0;
  for (const LinearRow& row : p.equalities) {
    double v = -row.rhs;
    for (auto [k, a] : row.terms) v += a * r.x[k];
    r.maxEqualityViolation = std::max(r.maxEqualityViolation, std::fabs(v));
  }
  r.minInequalitySlack = std::numeric_limits<double>::infinity();
  for (const LinearRow& row : inequalities) {
    double v = -row.rhs;
    for (auto [k, a] : row.terms) v += a * r.x[k];
    r.minInequalitySlack = std::min(r.minInequalitySlack, v);
  }
}

}  // namespace

const char* toString(QpStatus s) {
  switch (s) {
    case QpStatus::Optimal:
      return "optimal";
    case QpStatus::Infeasible:
      return "infeasible";
    case QpStatus::IterationLimit:
      return "iteration_limit";
    case QpStatus::NumericalFailure:
      return "numerical_failure";
  }
  return "unknown";
}

double objective(const QuadraticProblem& p, const Vector& x) {
  return 0.5 * x.dot(p.Q * x) + p.c.dot(x);
}

struct QpSession::Impl {
  QuadraticProblem problem;  // Q, c and equalities
  QpOptions opt;
  AffineSubstitution sub;
  SparseMatrix H;
  Vector h, yFree;      // unconstrained minimizer of the reduced problem
  SparseCholesky chol;  // of H
  bool factored = false;
  // Small H = L L': J = L^-T for the active-set method.
  Eigen::MatrixXd denseJ;
  // Whether the inequality solves use the dense active set (a small session whose H factored).
  bool activeSet() const { return denseJ.rows() > 0 && denseJ.rows() == sub.T.cols(); }
  // Lazy loops append inequalities: L^-1 P C^T of the rows seen so far is kept and extended.
  mutable std::vector<LinearRow> cachedRows;
  mutable SparseMatrix cachedW;
  mutable Vector cachedZ;  // their multipliers in the last solve
  mutable Eigen::SparseMatrix<double, Eigen::RowMajor> Trows;  // T by rows, built on first use
};

namespace {

bool sameRow(const LinearRow& a, const LinearRow& b) {
  return a.rhs == b.rhs && a.terms == b.terms;
}

// [A(:, 0:first) B C ...] for column-major sparse matrices of equal height.
SparseMatrix hcat(const SparseMatrix& A, Index first,
                  const std::vector<const SparseMatrix*>& parts) {
  Index cols = first, entries = first ? A.leftCols(first).nonZeros() : 0;
  for (const SparseMatrix* p : parts) cols += p->cols(), entries += p->nonZeros();
  SparseMatrix M(first || parts.empty() ? A.rows() : parts[0]->rows(), cols);
  M.reserve(entries);
  Index c = 0;
  auto append = [&](const SparseMatrix& P, Index n) {
    for (Index j = 0; j < n; ++j, ++c) {
      M.startVec(c);
      for (SparseMatrix::InnerIterator it(P, j); it; ++it) M.insertBack(it.row(), c) = it.value();
    }
  };
  append(A, first);
  for (const SparseMatrix* p : parts) append(*p, p->cols());
  M.finalize();
  return M;
}

// [A B].
SparseMatrix hcat(const SparseMatrix& A, const SparseMatrix& B) {
  return hcat(A, A.cols(), {&B});
}

// K = W'W by blocks and products: rows of W reached by most columns (the top separators of the
// elimination tree) are kept dense (as in gramMatrix), the others sparse by columns and rows.
class SparseGram : public NonnegativeQpMatrix {
 public:
  // (W's short rows are read from W by columns and copied once by rows; no other copy.)
  explicit SparseGram(const SparseMatrix& W) : W_(W), m_(W.cols()), pos_(W.cols(), -1) {
    const Index n = W.rows(), longMin = std::max<Index>(32, m_ / 4);
    std::vector<Index> count(n, 0);
    for (Index k = 0; k < W.nonZeros(); ++k) ++count[W.innerIndexPtr()[k]];
    denseRow_.assign(n, -1);
    Index nl = 0;
    std::vector<int> start(n + 1, 0);
    for (Index r = 0; r < n; ++r) {
      if (count[r] > longMin) denseRow_[r] = nl++;
      start[r + 1] = start[r] + (denseRow_[r] < 0 ? static_cast<int>(count[r]) : 0);
    }
    dense_ = Eigen::MatrixXd::Zero(nl, m_);
    std::vector<int> cols(static_cast<size_t>(start[n]));
    std::vector<double> vals(cols.size());
    std::vector<int> next(start.begin(), start.end() - 1);
    for (Index j = 0; j < m_; ++j)
      for (SparseMatrix::InnerIterator it(W, j); it; ++it) {
        const Index r = it.row();
        if (denseRow_[r] >= 0) {
          dense_(denseRow_[r], j) = it.value();
        } else {
          cols[static_cast<size_t>(next[r])] = static_cast<int>(j);
          vals[static_cast<size_t>(next[r]++)] = it.value();
        }
      }
    shortRows_ = Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor>>(
        n, m_, start[n], start.data(), cols.data(), vals.data());
  }
  Index size() const override { return m_; }
  Eigen::MatrixXd block(const std::vector<Index>& rows,
                        const std::vector<Index>& cols) const override {
    const Index nr = static_cast<Index>(rows.size()), nc = static_cast<Index>(cols.size());
    Eigen::MatrixXd out = Eigen::MatrixXd::Zero(nr, nc);
    for (Index i = 0; i < nr; ++i) pos_[rows[i]] = i;
    for (Index j = 0; j < nc; ++j)
      for (SparseMatrix::InnerIterator it(W_, cols[j]); it; ++it) {
        if (denseRow_[it.row()] >= 0) continue;
        for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator jt(shortRows_, it.row());
             jt; ++jt) {
          const Index p = pos_[jt.col()];
          if (p >= 0) out(p, j) += it.value() * jt.value();
        }
      }
    for (Index i = 0; i < nr; ++i) pos_[rows[i]] = -1;
    if (dense_.rows() > 0) {
      Eigen::MatrixXd Dr(dense_.rows(), nr), Dc(dense_.rows(), nc);
      for (Index i = 0; i < nr; ++i) Dr.col(i) = dense_.col(rows[i]);
      for (Index j = 0; j < nc; ++j) Dc.col(j) = dense_.col(cols[j]);
      out.noalias() += Dr.transpose() * Dc;
    }
    return out;
  }
  Vector times(const std::vector<Index>& cols, const Vector& x) const override {
    Vector u = Vector::Zero(W_.rows());
    for (size_t j = 0; j < cols.size(); ++j)
      for (SparseMatrix::InnerIterator it(W_, cols[j]); it; ++it)
        if (denseRow_[it.row()] < 0) u[it.row()] += it.value() * x[static_cast<Index>(j)];
    Vector y = shortRows_.transpose() * u;
    if (dense_.rows() > 0) {
      Vector v = Vector::Zero(dense_.rows());
      for (size_t j = 0; j < cols.size(); ++j) v += dense_.col(cols[j]) * x[static_cast<Index>(j)];
      y.noalias() += dense_.transpose() * v;
    }
    return y;
  }

 private:
  const SparseMatrix& W_;
  Index m_;
  mutable std::vector<Index> pos_;  // position of a row in block()'s rows, else -1
  std::vector<Index> denseRow_;     // per row of W: its row in dense_, or -1 (a short row)
  Eigen::MatrixXd dense_;           // the long rows of W
  Eigen::SparseMatrix<double, Eigen::RowMajor> shortRows_;  // the others (long ones empty)
};

// The original variable of each column if T only selects variables (one entry 1 per column,
// as after eliminating fixes x_k = v), else nothing.
std::optional<std::vector<Index>> selectedColumns(const SparseMatrix& T) {
  std::vector<Index> kept;
  kept.reserve(static_cast<size_t>(T.cols()));
  for (Index j = 0; j < T.cols(); ++j) {
    SparseMatrix::InnerIterator it(T, j);
    if (!it || it.value() != 1.0) return std::nullopt;
    kept.push_back(static_cast<Index>(it.row()));
    if (++it) return std::nullopt;
  }
  return kept;
}

// Q restricted to the rows and columns `kept` (T' Q T for the selection T, without products).
SparseMatrix principalSubmatrix(const SparseMatrix& Q, const std::vector<Index>& kept) {
  std::vector<Index> newOf(static_cast<size_t>(Q.rows()), kInvalid);
  for (size_t j = 0; j < kept.size(); ++j)
    newOf[static_cast<size_t>(kept[j])] = static_cast<Index>(j);
  std::vector<Eigen::Triplet<double>> t;
  for (size_t j = 0; j < kept.size(); ++j)
    for (SparseMatrix::InnerIterator it(Q, kept[j]); it; ++it)
      if (const Index i = newOf[static_cast<size_t>(it.row())]; i != kInvalid && it.value() != 0)
        t.emplace_back(i, static_cast<Index>(j), it.value());
  SparseMatrix H(static_cast<Index>(kept.size()), static_cast<Index>(kept.size()));
  H.setFromTriplets(t.begin(), t.end());
  return H;
}

}  // namespace

// Large products compute the left and the right half of the columns on two threads: Eigen's
// sparse products evaluate every column of a result on its own (the same products, added in
// the same order), so the halves joined are bit for bit the one product (botijo's relaxed
// stage: 82k columns, 0.15 s on one thread).
SparseMatrix reducedHessian(const SparseMatrix& Tt, const SparseMatrix& Q, const SparseMatrix& T,
                            Index minTwoThreadNonZeros) {
  if (Q.nonZeros() < minTwoThreadNonZeros || T.cols() < 2 ||
      std::thread::hardware_concurrency() < 2)
    return SparseMatrix((Tt * Q * T).pruned());
  const Index half = Q.cols() / 2;
  const SparseMatrix Q1 = Q.leftCols(half), Q2 = Q.rightCols(Q.cols() - half);
  SparseMatrix A1, A2;  // the columns of Tt Q
  onTwoThreads([&] { A1 = Tt * Q1; }, [&] { A2 = Tt * Q2; });
  const SparseMatrix A = hcat(A1, A2);
  const Index mid = T.cols() / 2;
  const SparseMatrix T1 = T.leftCols(mid), T2 = T.rightCols(T.cols() - mid);
  SparseMatrix H1, H2;
  onTwoThreads([&] { H1 = (A * T1).pruned(); }, [&] { H2 = (A * T2).pruned(); });
  return hcat(H1, H2);
}

QpSession::QpSession(const QuadraticProblem& p, const QpOptions& opt)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.problem.Q = p.Q;
  m.problem.c = p.c;
  m.problem.equalities = p.equalities;
  m.opt = opt;
  m.sub = eliminateEqualities(p.numVariables(), p.equalities, opt.pivotTolerance);
  if (!m.sub.consistent) return;
  const SparseMatrix Tt = m.sub.T.transpose();
  // Fixed variables (branch-and-bound nodes): H is Q without their rows and columns.
  const std::optional<std::vector<Index>> kept = selectedColumns(m.sub.T);
  m.H = kept ? principalSubmatrix(p.Q, *kept) : reducedHessian(Tt, p.Q, m.sub.T);
  m.h = Tt * (p.c + p.Q * m.sub.x0);
  if (m.H.rows() == 0) {  // the equalities determine everything
    m.factored = true;
    m.yFree = Vector::Zero(0);
    return;
  }
  if (m.H.rows() <= opt.maxDenseActiveSet) {
    // Small: H = L L' densely, J = L^-T once per Hessian (every solve of the session starts
    // the active set from it). No sparse factorization: for a few hundred unknowns its
    // analysis cost as much as the dense one (branch-and-bound nodes).
    if (denseStart(m.H, m.h, m.denseJ, m.yFree)) {
      m.factored = true;
      return;
    }
  }
  m.chol.analyzePattern(m.H);
  m.factored = m.chol.factorize(m.H);
  if (m.factored) m.yFree = m.chol.solve(-m.h);
}

QpSession::~QpSession() = default;

QpResult solveQp(const QuadraticProblem& p, const QpOptions& opt) {
  return QpSession(p, opt).solve(p.inequalities);
}

bool QpSession::feasibleWithEqualities(const std::vector<LinearRow>& rows) const {
  const Impl& m = *impl_;
  if (m.Trows.rows() != m.sub.T.rows()) m.Trows = m.sub.T;
  return solver::feasibleWithEqualities(m.sub, m.Trows, rows, m.opt);
}

QpResult QpSession::solve(const std::vector<LinearRow>& inequalities) const {
  QpResult r = solve(inequalities, true);
  // A failed low-rank interior point is retried with the sparse one; the active set (small
  // sessions) would only repeat itself.
  if (r.status == QpStatus::NumericalFailure && !inequalities.empty() && !impl_->activeSet())
    r = solve(inequalities, false);
  return r;
}

namespace {

// Mehrotra predictor-corrector on  min 1/2 y'Hy + h'y  s.t.  C y - s = d,  s >= 0,  dual z >= 0.
// The two paths below differ only in how they solve the linearized KKT system (the low-rank
// one also keeps y implicit).
struct IpmState {
  Vector s, z;
  int iterations = 0;
  QpStatus status = QpStatus::IterationLimit;
  std::string message;
  // The iterate with the smallest residual measure so far: late in a degenerate problem the
  // barrier weights z/s overflow and the iteration can diverge after it had (nearly)
  // converged (Input_wheel --layout: residuals 1e-10 at iteration 18, NaN at 21).
  // The measure takes the dual residual relative to its first value (there scaleD = 1 + |h|
  // can be 1e5 times smaller than H y).
  double bestMeasure = std::numeric_limits<double>::infinity();
  double firstDualResidual = -1;
  int bestIteration = 0;  // the last iteration that halved the best measure
  Vector bestX, bestS, bestZ;
};

// On a failure or the iteration limit: back to the best iterate, accepted as optimal if its
// residuals are within the acceptable tolerance (the exact checks after the solve decide).
void restoreBest(IpmState& st, Vector& x, const QpOptions& opt) {
  if (st.status == QpStatus::Optimal || st.status == QpStatus::Infeasible || st.bestX.size() == 0)
    return;
  x = st.bestX, st.s = st.bestS, st.z = st.bestZ;
  if (st.bestMeasure <= opt.acceptableTolerance) {
    st.status = QpStatus::Optimal;
    st.message = "converged to the acceptable tolerance";
  }
}

// Past QpOptions::deadline: the iteration ends at its limit (restoreBest decides).
bool pastDeadline(const QpOptions& opt, IpmState& st) {
  if (opt.deadline == std::chrono::steady_clock::time_point::max() ||
      std::chrono::steady_clock::now() <= opt.deadline)
    return false;
  st.message = "stopped at the caller's deadline";
  return true;
}

double stepTo(const Vector& x, const Vector& dx, double tau) {
  return std::min(1.0, tau * maxStep(x, dx));
}

// Whether the iteration ends at this iterate: converged (dual residual norm rdNorm, primal
// residual rp and complementarity mu within tolerance) or unbounded duals (no interior point).
bool stops(IpmState& st, const Vector& x, double rdNorm, const Vector& rp, double mu,
           const QpOptions& opt, double scaleD, double scaleP) {
  if (st.firstDualResidual < 0) st.firstDualResidual = rdNorm;
  const double measure = std::max({rdNorm / std::max(scaleD, st.firstDualResidual),
                                   rp.lpNorm<Eigen::Infinity>() / scaleP, std::max(0.0, mu)});
  if (std::isfinite(measure) && measure < st.bestMeasure) {
    if (measure < 0.5 * st.bestMeasure) st.bestIteration = st.iterations;
    st.bestMeasure = measure;
    st.bestX = x, st.bestS = st.s, st.bestZ = st.z;
  }
  // Converged: the same measure (the dual residual relative to 1 + |h| alone kept degenerate
  // separator problems at the 200-iteration limit with residuals of 1e-10).
  if (measure <= opt.tolerance) {
    st.status = QpStatus::Optimal;
    return true;
  }
  // Stalled (no halving of the measure for 15 iterations) within the acceptable tolerance:
  // degenerate separator problems otherwise ran to the 200-iteration limit at 3e-9.
  if (st.iterations - st.bestIteration > 15 && st.bestMeasure <= opt.acceptableTolerance) {
    st.status = QpStatus::IterationLimit;
    return true;
  }
  if (!(st.z.lpNorm<Eigen::Infinity>() < 1e14)) {
    // Unbounded multipliers: no interior point, unless the iteration had converged to the
    // acceptable tolerance before (a feasible set without interior; restoreBest takes it).
    if (st.bestMeasure <= opt.acceptableTolerance) {
      st.status = QpStatus::IterationLimit;
      return true;
    }
    st.status = QpStatus::Infeasible;
    st.message = "the inequality constraints have no feasible point";
    return true;
  }
  return false;
}

// One Mehrotra predictor-corrector step around `newton(rc, dx, ds, dz)`, the linearized KKT
// solve for a complementarity target rc; advances the path's primal unknowns x, s and z.
template <class Newton>
bool predictorCorrector(Newton&& newton, double mu, Vector& x, IpmState& st) {
  Vector& s = st.s;
  Vector& z = st.z;
  const Index m = s.size();
  Vector dxA, dsA, dzA;
  newton(Vector(-s.cwiseProduct(z)), dxA, dsA, dzA);  // affine scaling (predictor)
  const double muAff = (s + maxStep(s, dsA) * dsA).dot(z + maxStep(z, dzA) * dzA) / m;
  const double sigma = std::pow(muAff / mu, 3);
  Vector dx, ds, dz;
  newton(Vector(-s.cwiseProduct(z) - dsA.cwiseProduct(dzA) + Vector::Constant(m, sigma * mu)), dx,
         ds, dz);
  const double tau = std::max(0.9, 1.0 - mu);
  const double ap = stepTo(s, ds, tau), ad = stepTo(z, dz, tau);
  x += ap * dx;
  s += ap * ds;
  z += ad * dz;
  if (x.allFinite() && z.allFinite()) return true;
  st.status = QpStatus::NumericalFailure;
  st.message = "the interior-point iteration diverged";
  return false;
}

}  // namespace

// Few inequalities (k): every iterate lies in the span y = yFree + Z a with Z = H^-1 C^T, so the
// dual residual H y + h - C^T z is exactly C^T (a - z), the primal one K a - s - b with K = C Z,
// b = d - C yFree, and every Newton system is the dense k x k (K + S/Z). No sparse solve is done
// inside the iteration; y is formed once at the end. (Equivalent to the Woodbury form of the
// full system, without its per-iteration solve with H.)
static void interiorPointInSpan(const Eigen::MatrixXd& K, const Vector& b, const SparseMatrix& Ct,
                                const QpOptions& opt, double scaleD, double scaleP, Vector& a,
                                IpmState& st) {
  const Index m = K.rows();
  a = Vector::Zero(m);
  st.s = (-b).cwiseMax(1.0);
  st.z = Vector::Ones(m);
  Vector& s = st.s;
  Vector& z = st.z;
  const double diagMax = std::max(1e-300, K.diagonal().cwiseAbs().maxCoeff());
  for (int it = 0; it < opt.maxIterations && !pastDeadline(opt, st); ++it) {
    st.iterations = it + 1;
    const Vector g = z - a;  // dy = Z (g + dz)
    const Vector rp = K * a - s - b;
    const double mu = s.dot(z) / m;
    if (stops(st, a, (Ct * g).lpNorm<Eigen::Infinity>(), rp, mu, opt, scaleD, scaleP)) return;
    // Dependent rows make K singular; once s/z underflows against K the system is semidefinite:
    // a growing diagonal shift only damps the step (the residuals decide convergence).
    const Vector sz = s.cwiseQuotient(z);
    auto shifted = [&](double shift) {
      Eigen::MatrixXd D = K;
      D.diagonal() += sz;
      D.diagonal().array() += shift;
      return D;
    };
    DenseCholesky small;  // (LLT: several times faster than LDLT at k ~ 1000)
    small.compute(shifted(0));
    for (double shift = 1e-14 * diagMax; !small.ok() && shift <= 1e-4 * diagMax; shift *= 100)
      small.compute(shifted(shift));
    if (!small.ok()) {
      st.status = QpStatus::NumericalFailure;
      st.message = "the interior-point system is singular";
      return;
    }
    const Vector Kg = K * g;
    auto step = [&](const Vector& rc, Vector& da, Vector& ds, Vector& dz) {
      dz = small.solve(Vector(rc.cwiseQuotient(z) - rp - Kg));
      da = g + dz;
      ds = (rc - s.cwiseProduct(dz)).cwiseQuotient(z);
    };
    if (!predictorCorrector(step, mu, a, st)) return;
  }
}

// Many inequalities: M = H + C^T (Z/S) C is factorized at every iteration.
static void interiorPointSparse(const SparseMatrix& H, const Vector& h, const SparseMatrix& C,
                                const Vector& d, const QpOptions& opt, double scaleD, double scaleP,
                                Vector& y, IpmState& st) {
  const Index m = C.rows();
  const SparseMatrix Ct = C.transpose();
  st.s = (C * y - d).cwiseMax(1.0);
  st.z = Vector::Ones(m);
  Vector& s = st.s;
  Vector& z = st.z;
  SparseCholesky chol;
  NormalMatrix normal(H, C);
  Index patternNnz = -1;
  for (int it = 0; it < opt.maxIterations && !pastDeadline(opt, st); ++it) {
    st.iterations = it + 1;
    const Vector rd = H * y + h - Ct * z;
    const Vector rp = C * y - s - d;
    const double mu = s.dot(z) / m;
    if (stops(st, y, rd.lpNorm<Eigen::Infinity>(), rp, mu, opt, scaleD, scaleP)) return;
    const Vector w = z.cwiseQuotient(s);
    const SparseMatrix& M = normal.assemble(w);  // lower triangle
    if (M.nonZeros() != patternNnz) chol.analyzePattern(M), patternNnz = M.nonZeros();
    // Large barrier weights make M numerically semidefinite late in the iteration: retry with a
    // growing diagonal shift (it only damps the Newton step; the residuals decide convergence).
    bool factored = chol.factorize(M);
    const double diagMax = M.diagonal().cwiseAbs().maxCoeff();
    for (double shift = 1e-14 * diagMax; !factored && shift <= 1e-6 * diagMax; shift *= 100) {
      SparseMatrix Ms = M;
      for (Index i = 0; i < Ms.rows(); ++i) Ms.coeffRef(i, i) += shift;
      factored = chol.factorize(Ms);
    }
    if (!factored) {
      st.status = QpStatus::NumericalFailure;
      st.message = "factorization of the interior-point system failed";
      return;
    }
    auto step = [&](const Vector& rc, Vector& dy, Vector& ds, Vector& dz) {
      const Vector v = (rc - z.cwiseProduct(rp)).cwiseQuotient(s);
      dy = chol.solve(Vector(-rd + Ct * v));
      ds = C * dy + rp;
      dz = (rc - z.cwiseProduct(ds)).cwiseQuotient(s);
    };
    if (!predictorCorrector(step, mu, y, st)) return;
  }
}

QpResult QpSession::solve(const std::vector<LinearRow>& inequalities, bool allowLowRank) const {
  const Impl& session = *impl_;
  const Index n = session.problem.numVariables();
  QpResult r;
  const AffineSubstitution& sub = session.sub;
  if (!sub.consistent) {
    r.status = QpStatus::Infeasible;
    r.message = "the equality constraints contradict each other";
    r.x = sub.x0;
    return r;
  }
  if (!session.factored) {
    r.status = QpStatus::NumericalFailure;
    r.message = "the reduced Hessian is not positive definite (unconstrained directions left?)";
    r.x = sub.x0;
    return r;
  }
  const SparseMatrix& T = sub.T;
  Vector gRhs;
  const SparseMatrix G = rowsToMatrix(inequalities, n, gRhs);
  auto done = [&](QpResult& res) { finish(session.problem, inequalities, res); };
  if (T.cols() == 0) {  // nothing free: x0 is the only candidate
    r.x = sub.x0;
    const Vector slack = G * r.x - gRhs;
    r.status =
        slack.size() == 0 || slack.minCoeff() >= 0 ? QpStatus::Optimal : QpStatus::Infeasible;
    if (r.status == QpStatus::Infeasible)
      r.message = "the equalities fix every variable and violate an inequality";
    done(r);
    return r;
  }
  // Presolve: a row the equalities determine completely (no free variable left) is either
  // violated (then that row alone is the certificate) or always holds and is dropped. Kept in
  // the interior point, such a row has no interior (s -> 0 with z free), which made the
  // iteration diverge or claim infeasibility on feasible problems (branch-and-bound nodes
  // whose fixes determine a separator).
  const SparseMatrix Call = G * T;
  const Vector dAll = gRhs - G * sub.x0;
  const Index kAll = Call.rows();
  Vector rowMax = Vector::Zero(kAll), gMax = Vector::Zero(kAll);
  for (Index j = 0; j < Call.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(Call, j); it; ++it)
      rowMax[it.row()] = std::max(rowMax[it.row()], std::fabs(it.value()));
  for (Index j = 0; j < G.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(G, j); it; ++it)
      gMax[it.row()] = std::max(gMax[it.row()], std::fabs(it.value()));
  std::vector<Index> kept;
  kept.reserve(static_cast<size_t>(kAll));
  for (Index i = 0; i < kAll; ++i) {
    if (rowMax[i] > kEmptyRow * std::max(1.0, gMax[i])) {
      kept.push_back(i);
      continue;
    }
    if (dAll[i] > kDeterminedSlack * (1.0 + std::fabs(gRhs[i]))) {
      r.status = QpStatus::Infeasible;
      r.message = "an inequality is determined by the equalities and violated";
      r.x = sub.x0 + T * session.yFree;
      r.duals = Vector::Zero(kAll);
      r.duals[i] = 1;
      done(r);
      return r;
    }
  }
  const bool allKept = static_cast<Index>(kept.size()) == kAll;
  std::vector<LinearRow> keptRowsStorage;
  if (!allKept)
    for (Index i : kept) keptRowsStorage.push_back(inequalities[static_cast<size_t>(i)]);
  const std::vector<LinearRow>& rows = allKept ? inequalities : keptRowsStorage;
  SparseMatrix C = Call;
  Vector d = dAll;
  if (!allKept) {  // the kept rows of G T and d
    SparseMatrix select(static_cast<Index>(kept.size()), kAll);
    std::vector<Eigen::Triplet<double>> ones;
    for (size_t i = 0; i < kept.size(); ++i) ones.emplace_back(static_cast<Index>(i), kept[i], 1.0);
    select.setFromTriplets(ones.begin(), ones.end());
    C = select * Call;
    d = select * dAll;
  }
  Vector y = session.yFree;
  if (C.rows() == 0) {
    r.x = T * y + sub.x0;
    r.status = y.allFinite() ? QpStatus::Optimal : QpStatus::NumericalFailure;
    r.duals = Vector::Zero(kAll);
    done(r);
    return r;
  }
  const QpOptions& opt = session.opt;
  const double scaleD = 1.0 + session.h.lpNorm<Eigen::Infinity>();
  const double scaleP = 1.0 + d.lpNorm<Eigen::Infinity>();
  // (dense k x k systems: only worth it while the inequalities are fewer than the unknowns)
  // From minActiveSetInSpanRows rows on, the dual active set solves the k x k problem by the
  // columns of K it needs (the free rows', never K itself), started from the session's last
  // multipliers; W = L^-1 P C^T is then the only memory that grows with k.
  const bool activeSetInSpan = C.rows() >= opt.minActiveSetInSpanRows;
  const bool denseInSpan =
      C.rows() <= opt.maxLowRankRows &&
      static_cast<double>(C.rows()) * static_cast<double>(T.cols()) <= opt.maxDenseLowRank;
  const bool lowRank = allowLowRank && C.rows() <= T.cols() && (activeSetInSpan || denseInSpan);
  IpmState st;
  bool sparse = !lowRank;
  if (session.activeSet()) {
    const ActiveSetResult as =
        solveDenseActiveSet(session.denseJ, y, Eigen::SparseMatrix<double, Eigen::RowMajor>(C), d,
                            opt.tolerance, opt.maxActiveSetIterations);
    y = as.y;
    st.status = as.status;
    st.message = as.message;
    st.iterations = as.iterations;
    st.z = as.duals;
    sparse = false;
  } else if (lowRank) {
    // K = C H^-1 C^T = W^T W with W = L^-1 P C^T (sparse forward solves); the columns of rows
    // seen in an earlier solve of this session are reused.
    size_t reuse = std::min(session.cachedRows.size(), rows.size());
    for (size_t i = 0; i < reuse; ++i)
      if (!sameRow(session.cachedRows[i], rows[i])) {
        reuse = i;
        break;
      }
    const Index k = C.rows(), old = static_cast<Index>(reuse);
    SparseMatrix W(T.cols(), k);
    bool wFits = true;
    if (k > old) {
      // In blocks of columns while W stays within its budget (its fill is the rows' reach in
      // the factor: Input_wheel about 800 of 55890 entries per column).
      std::vector<SparseMatrix> parts;
      double entries = old ? static_cast<double>(session.cachedW.leftCols(old).nonZeros()) : 0.0;
      const Index block = denseInSpan ? k - old : std::max<Index>(1, opt.forwardSolveBlock);
      for (Index from = old; from < k && wFits; from += block) {
        const Index cols = std::min(block, k - from);
        parts.push_back(
            session.chol.forwardSolve(SparseMatrix(C.middleRows(from, cols).transpose())));
        entries += static_cast<double>(parts.back().nonZeros());
        wFits = entries <= opt.maxLowRankEntries;
      }
      if (wFits) {
        std::vector<const SparseMatrix*> fresh;
        for (const SparseMatrix& p : parts) fresh.push_back(&p);
        W = hcat(session.cachedW, old, fresh);
        parts.clear();
      }
    } else {
      W = session.cachedW.leftCols(k);
    }
    sparse = !wFits;  // (W over its budget: the sparse interior point)
    if (wFits) {
      const SparseMatrix Ct = C.transpose();
      const Vector b = d - C * y;
      Vector a;
      bool solved = false;
      if (activeSetInSpan) {
        NonnegativeQpOptions nno;
        nno.feasibilityTolerance = opt.tolerance * scaleP;
        const SparseGram K(W);
        NonnegativeQpResult nn = solveNonnegativeQp(
            K, b, session.cachedZ.head(std::min<Index>(old, session.cachedZ.size())), nno);
        if (nn.solved) {
          solved = true;
          a = std::move(nn.z);
          st.status = QpStatus::Optimal;
          st.iterations = nn.iterations;
          st.z = a;
        }
      }
      // (the active set stops on violated rows dependent on the free ones: the interior point
      // decides, on the dense K while it is small, else on the sparse system)
      if (!solved && denseInSpan) {
        interiorPointInSpan(gramMatrix(W), b, Ct, opt, scaleD, scaleP, a, st);
        restoreBest(st, a, opt);
        solved = true;
      }
      if (solved) y += session.chol.solve(Vector(Ct * a));  // H^-1 C^T a
      sparse = !solved;
      session.cachedRows = rows;
      session.cachedW = std::move(W);
      session.cachedZ = st.z;
    }
  }
  if (sparse) {
    interiorPointSparse(session.H, session.h, C, d, opt, scaleD, scaleP, y, st);
    restoreBest(st, y, opt);
  }
  r.status = st.status;
  r.message = st.message;
  r.iterations = st.iterations;
  if (allKept) {
    r.duals = st.z;
  } else {
    r.duals = Vector::Zero(kAll);
    for (size_t i = 0; i < kept.size(); ++i) r.duals[kept[i]] = st.z[static_cast<Index>(i)];
  }
  r.x = T * y + sub.x0;
  done(r);
  return r;
}

bool feasibleWithEqualities(const AffineSubstitution& sub,
                            const Eigen::SparseMatrix<double, Eigen::RowMajor>& Trows,
                            const std::vector<LinearRow>& rows, const QpOptions& opt) {
  if (!sub.consistent) return false;
  std::vector<Index> local(sub.numFree(), kInvalid);
  Index k = 0;
  std::vector<LinearRow> localRows;  // the rows over the k local variables
  for (const LinearRow& row : rows) {
    LinearRow r;
    r.rhs = row.rhs;
    for (auto [v, a] : row.terms) {
      r.rhs -= a * sub.x0[v];
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(Trows, v); it; ++it) {
        Index& l = local[it.col()];
        if (l == kInvalid) l = k++;
        r.terms.emplace_back(l, a * it.value());
      }
    }
    localRows.push_back(std::move(r));
  }
  if (k == 0) {
    for (const LinearRow& r : localRows)
      if (r.rhs > 1e-12 * std::max(1.0, std::fabs(r.rhs))) return false;
    return true;
  }
  // min 1/2 |y|^2 subject to the rows: H = I, so Z = A^T and K = A A^T, dense and tiny (no
  // sparse factorization for a handful of variables).
  const Index m = static_cast<Index>(localRows.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, k);
  Vector b(m);
  for (Index i = 0; i < m; ++i) {
    for (auto [l, a] : localRows[i].terms) A(i, l) += a;
    b[i] = localRows[i].rhs;
  }
  Vector a;
  IpmState st;
  interiorPointInSpan(A * A.transpose(), b, A.transpose().sparseView(), opt, 1.0,
                      1.0 + b.lpNorm<Eigen::Infinity>(), a, st);
  return st.status == QpStatus::Optimal;
}

}  // namespace rmiq::solver
