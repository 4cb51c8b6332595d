// SPDX-License-Identifier: MIT
// Equality elimination + Cholesky, and a Mehrotra predictor-corrector interior-point
// method for the inequalities (Nocedal & Wright, Numerical Optimization, 16.6).
#include <algorithm>
#include <cmath>
#include <limits>

#include "solver/cholesky.h"
#include "solver/elimination.h"
#include "solver/qp.h"

namespace rmiq::solver {
namespace {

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
    case QpStatus::Optimal: return "optimal";
    case QpStatus::Infeasible: return "infeasible";
    case QpStatus::IterationLimit: return "iteration_limit";
    case QpStatus::NumericalFailure: return "numerical_failure";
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
  Vector h, yFree;  // unconstrained minimizer of the reduced problem
  SparseCholesky chol;  // of H
  bool factored = false;
  // Lazy loops append inequalities: H^-1 C^T of the rows seen so far is kept and extended.
  mutable std::vector<LinearRow> cachedRows;
  mutable Eigen::MatrixXd cachedZ;
  mutable Eigen::SparseMatrix<double, Eigen::RowMajor> Trows;  // T by rows, built on first use
};

namespace {

bool sameRow(const LinearRow& a, const LinearRow& b) { return a.rhs == b.rhs && a.terms == b.terms; }

}  // namespace

QpSession::QpSession(const QuadraticProblem& p, const QpOptions& opt) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.problem.Q = p.Q;
  m.problem.c = p.c;
  m.problem.equalities = p.equalities;
  m.opt = opt;
  m.sub = eliminateEqualities(p.numVariables(), p.equalities, opt.pivotTolerance);
  if (!m.sub.consistent) return;
  const SparseMatrix Tt = m.sub.T.transpose();
  m.H = (Tt * p.Q * m.sub.T).pruned();
  m.h = Tt * (p.c + p.Q * m.sub.x0);
  if (m.H.rows() == 0) {  // the equalities determine everything
    m.factored = true;
    m.yFree = Vector::Zero(0);
    return;
  }
  m.chol.analyzePattern(m.H);
  m.factored = m.chol.factorize(m.H);
  if (m.factored) m.yFree = m.chol.solve(-m.h);
}

QpSession::~QpSession() = default;

QpResult solveQp(const QuadraticProblem& p, const QpOptions& opt) { return QpSession(p, opt).solve(p.inequalities); }

bool QpSession::feasibleWithEqualities(const std::vector<LinearRow>& rows) const {
  const Impl& m = *impl_;
  if (!m.sub.consistent) return false;
  if (m.Trows.rows() != m.sub.T.rows()) m.Trows = m.sub.T;
  std::vector<Index> local(m.sub.numFree(), kInvalid);
  Index k = 0;
  QuadraticProblem q;
  for (const LinearRow& row : rows) {
    LinearRow r;
    r.rhs = row.rhs;
    for (auto [v, a] : row.terms) {
      r.rhs -= a * m.sub.x0[v];
      for (decltype(m.Trows)::InnerIterator it(m.Trows, v); it; ++it) {
        Index& l = local[it.col()];
        if (l == kInvalid) l = k++;
        r.terms.emplace_back(l, a * it.value());
      }
    }
    q.inequalities.push_back(std::move(r));
  }
  if (k == 0) {
    for (const LinearRow& r : q.inequalities)
      if (r.rhs > 1e-12 * std::max(1.0, std::fabs(r.rhs))) return false;
    return true;
  }
  q.Q.resize(k, k);
  q.Q.setIdentity();
  q.c = Vector::Zero(k);
  return solveQp(q, m.opt).status == QpStatus::Optimal;
}

QpResult QpSession::solve(const std::vector<LinearRow>& inequalities) const {
  QpResult r = solve(inequalities, true);
  if (r.status == QpStatus::NumericalFailure && !inequalities.empty()) r = solve(inequalities, false);
  return r;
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
  const SparseMatrix& H = session.H;
  const Vector& h = session.h;
  Vector gRhs;
  const SparseMatrix G = rowsToMatrix(inequalities, n, gRhs);
  const SparseMatrix C = G * T;
  const Vector d = gRhs - G * sub.x0;
  auto done = [&](QpResult& res) { finish(session.problem, inequalities, res); };
  Vector y = session.yFree;
  if (T.cols() == 0) {  // nothing free: x0 is the only candidate
    r.x = sub.x0;
    const Vector slack = G * r.x - gRhs;
    r.status = slack.size() == 0 || slack.minCoeff() >= 0 ? QpStatus::Optimal : QpStatus::Infeasible;
    if (r.status == QpStatus::Infeasible) r.message = "the equalities fix every variable and violate an inequality";
    done(r);
    return r;
  }
  if (C.rows() == 0) {
    r.x = T * y + sub.x0;
    r.status = y.allFinite() ? QpStatus::Optimal : QpStatus::NumericalFailure;
    done(r);
    return r;
  }
  SparseCholesky chol;
  const QpOptions& opt = session.opt;
  // Low-rank path (Woodbury): Z = H^-1 C^T, K = C Z; then every Newton system is k x k.
  // (dense k x k systems: only worth it while the inequalities are fewer than the unknowns)
  const bool lowRank = allowLowRank && C.rows() <= T.cols() && C.rows() <= 2000 &&
                       static_cast<double>(C.rows()) * static_cast<double>(T.cols()) <= opt.maxDenseLowRank;
  Eigen::MatrixXd Z, K;
  if (lowRank) {
    size_t reuse = std::min(session.cachedRows.size(), inequalities.size());
    for (size_t i = 0; i < reuse; ++i)
      if (!sameRow(session.cachedRows[i], inequalities[i])) {
        reuse = i;
        break;
      }
    const Index k = C.rows(), old = static_cast<Index>(reuse);
    Z.resize(T.cols(), k);
    if (old) Z.leftCols(old) = session.cachedZ.leftCols(old);
    if (k > old) {
      const SparseMatrix newRows = C.bottomRows(k - old);
      Z.rightCols(k - old) = session.chol.solveMany(Eigen::MatrixXd(newRows.transpose()));
    }
    session.cachedRows = inequalities;
    session.cachedZ = Z;
    K = C * Z;
  }

  // Interior point on  min 1/2 y'Hy + h'y  s.t.  C y - s = d,  s >= 0,  dual z >= 0.
  const Index m = C.rows();
  const SparseMatrix Ct = C.transpose();
  Vector s = (C * y - d).cwiseMax(1.0);
  Vector z = Vector::Ones(m);
  const double scaleD = 1.0 + h.lpNorm<Eigen::Infinity>();
  const double scaleP = 1.0 + d.lpNorm<Eigen::Infinity>();
  Index patternNnz = -1;
  r.status = QpStatus::IterationLimit;
  for (int it = 0; it < opt.maxIterations; ++it) {
    r.iterations = it;
    const Vector rd = H * y + h - Ct * z;
    const Vector rp = C * y - s - d;
    const double mu = s.dot(z) / m;
    if (rd.lpNorm<Eigen::Infinity>() <= opt.tolerance * scaleD &&
        rp.lpNorm<Eigen::Infinity>() <= opt.tolerance * scaleP && mu <= opt.tolerance) {
      r.status = QpStatus::Optimal;
      break;
    }
    if (!(z.lpNorm<Eigen::Infinity>() < 1e14)) {  // unbounded duals: no interior point exists
      r.status = QpStatus::Infeasible;
      r.message = "the inequality constraints have no feasible point";
      break;
    }
    Eigen::LDLT<Eigen::MatrixXd> small;
    Vector g0, Cg0;  // low-rank path: -H^-1 rd (one solve with the factor of H, exact residual)
    if (lowRank) {
      g0 = session.chol.solve(Vector(-rd));
      Cg0 = C * g0;
      Eigen::MatrixXd D = K;
      D.diagonal() += s.cwiseQuotient(z);
      small.compute(D);
      if (small.info() != Eigen::Success) {
        r.status = QpStatus::NumericalFailure;
        r.message = "the interior-point system is singular";
        break;
      }
    } else {
      const Vector w = z.cwiseQuotient(s);
      SparseMatrix M = H + Ct * w.asDiagonal() * C;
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
        r.status = QpStatus::NumericalFailure;
        r.message = "factorization of the interior-point system failed";
        break;
      }
    }
    // One Newton step for a complementarity target rc (= S Z e target terms).
    auto step = [&](const Vector& rc, Vector& dy, Vector& ds, Vector& dz) {
      if (lowRank) {
        // Dual Schur form: dy = g0 + Z dz with g0 = -H^-1 rd, and
        // (K + S/Z) dz = rc/z - rp - C g0; ds from complementarity (no cancellation near s = 0).
        dz = small.solve(Vector(rc.cwiseQuotient(z) - rp - Cg0));
        dy = g0 + Z * dz;
        ds = (rc - s.cwiseProduct(dz)).cwiseQuotient(z);
        return;
      }
      const Vector v = (rc - z.cwiseProduct(rp)).cwiseQuotient(s);
      dy = chol.solve(Vector(-rd + Ct * v));
      ds = C * dy + rp;
      dz = (rc - z.cwiseProduct(ds)).cwiseQuotient(s);
    };
    Vector dyA, dsA, dzA;
    step(-s.cwiseProduct(z), dyA, dsA, dzA);  // affine scaling (predictor)
    const double aP = maxStep(s, dsA), aD = maxStep(z, dzA);
    const double muAff = (s + aP * dsA).dot(z + aD * dzA) / m;
    const double sigma = std::pow(muAff / mu, 3);
    Vector dy, ds, dz;
    step(-s.cwiseProduct(z) - dsA.cwiseProduct(dzA) + Vector::Constant(m, sigma * mu), dy, ds, dz);
    const double tau = std::max(0.9, 1.0 - mu);
    const double ap = std::min(1.0, tau * maxStep(s, ds)), ad = std::min(1.0, tau * maxStep(z, dz));
    y += ap * dy;
    s += ap * ds;
    z += ad * dz;
    if (!y.allFinite()) {
      r.status = QpStatus::NumericalFailure;
      r.message = "the interior-point iteration diverged";
      break;
    }
  }
  r.iterations = r.iterations + 1;
  r.x = T * y + sub.x0;
  done(r);
  return r;
}

}  // namespace rmiq::solver
