// SPDX-License-Identifier: MIT
#include "solver/active_set.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace rmiq::solver {
namespace {

// Rotation (c, s) with [c s; -s c] (a, b)' = (r, 0)'.
void givens(double a, double b, double& c, double& s, double& r) {
  r = std::hypot(a, b);
  if (r == 0) {
    c = 1, s = 0;
    return;
  }
  c = a / r, s = b / r;
}

// L^-T for the lower triangular L (in the lower triangle of `L`), by blocks of columns: block
// column [s, e) of the upper triangular inverse has rows < e only, so each is a triangular
// solve with the leading e x e block (a third of the flops of a solve with the identity).
Eigen::MatrixXd inverseTransposeOfLower(const Eigen::MatrixXd& L) {
  const Index n = L.rows();
  constexpr Index kBlock = 32;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
  for (Index s = 0; s < n; s += kBlock) {
    const Index e = std::min(n, s + kBlock);
    J.block(s, s, e - s, e - s).setIdentity();
    L.topLeftCorner(e, e).triangularView<Eigen::Lower>().transpose().solveInPlace(
        J.block(0, s, e, e - s));
  }
  return J;
}

}  // namespace

bool denseStart(const SparseMatrix& H, const Vector& h, Eigen::MatrixXd& J0, Vector& yFree) {
  const Eigen::LLT<Eigen::MatrixXd> llt{Eigen::MatrixXd(H)};
  if (llt.info() != Eigen::Success) return false;
  // One step of iterative refinement: the dense solve alone moved rounding decisions (fandisk
  // edge-rel 0.01: no valid map at scale 1, 18907 quads instead of 9825; face 0.1: 618 instead
  // of 118), with it they are the sparse solve's again (9825, 123).
  yFree = llt.solve(-h);
  yFree += llt.solve(Vector(-h - H * yFree));
  J0 = inverseTransposeOfLower(llt.matrixLLT());
  return true;
}

DualActiveSet::DualActiveSet(const Eigen::MatrixXd& J0, const Vector& yFree)
    : J_(J0),
      R_(Eigen::MatrixXd::Zero(std::min<Index>(J0.rows(), 64), std::min<Index>(J0.rows(), 64))),
      work_(J0.rows()),
      y_(yFree) {}

void DualActiveSet::addRow(const LinearRow& row, bool equality) {
  Row r{LinearRow{{}, row.rhs}, 0.0, equality};
  // Coefficients left by cancellation (as the session's presolve): a row without any is
  // determined, and either holds or is the whole certificate of infeasibility.
  r.row.terms.reserve(row.terms.size());
  for (auto [k, a] : row.terms)
    if (std::fabs(a) > kEmptyCoefficient) r.row.terms.emplace_back(k, a);
  double sq = 0;
  for (auto [k, a] : r.row.terms) sq += a * a;
  r.norm = std::sqrt(sq);
  const double miss = kDeterminedSlack * (1 + std::fabs(row.rhs));
  if (r.norm == 0 && violatedRow_ < 0 && (equality ? std::fabs(row.rhs) > miss : row.rhs > miss))
    violatedRow_ = numRows();
  rows_.push_back(std::move(r));
  isActive_.push_back(0);
}

size_t DualActiveSet::bytes() const {
  return sizeof(double) * static_cast<size_t>(J_.size() + R_.size() + work_.size() + y_.size());
}

double DualActiveSet::slack(Index i) const {
  const Row& r = rows_[static_cast<size_t>(i)];
  double v = 0;
  for (auto [k, a] : r.row.terms) v += a * y_[k];
  return (v - r.row.rhs) / r.norm;
}

// d = J' n for the normal n of row i, scaled by `scale`.
Vector DualActiveSet::project(Index i, double scale) const {
  Vector d = Vector::Zero(J_.cols());
  for (auto [k, a] : rows_[static_cast<size_t>(i)].row.terms)
    d.noalias() += (scale * a) * J_.row(k).transpose();
  return d;
}

// Appends the normal with d = J' n: one Householder reflection maps d's tail onto its entry q
// (the same reflection on J's trailing columns keeps J2 an H-orthonormal basis of the
// complement), then d's head is the new column of R. One reflection is a matrix-vector product
// and a rank-1 update; the n - q Givens rotations it replaces cost 1.5 times the flops in
// column-pair sweeps (half of the branch-and-bound's time on botijo).
bool DualActiveSet::add(Vector& d) {
  const Index n = J_.cols(), k = n - q_;
  if (k > 1) {
    auto tail = d.tail(k);
    double tau = 0, beta = 0;
    tail.makeHouseholderInPlace(tau, beta);
    J_.rightCols(k).applyHouseholderOnTheRight(tail.tail(k - 1), tau, work_.data());
    tail[0] = beta;
    tail.tail(k - 1).setZero();
  }
  if (std::fabs(d[q_]) <= 1e-14 * d.head(q_ + 1).norm() || d[q_] == 0) return false;
  if (q_ + 1 > R_.cols()) {  // R grows with the working set (states are copied: keep it small)
    const Index cap = std::min<Index>(n, 2 * R_.cols() + 1);
    R_.conservativeResizeLike(Eigen::MatrixXd::Zero(cap, cap));
  }
  R_.col(q_).head(q_ + 1) = d.head(q_ + 1);
  ++q_;
  return true;
}

// Removes active position l: shift R's later columns left and restore its triangle with
// rotations of adjacent rows (and the same on J's columns).
void DualActiveSet::drop(Index l) {
  for (Index j = l; j + 1 < q_; ++j) R_.col(j).head(q_) = R_.col(j + 1).head(q_);
  for (Index j = l; j + 1 < q_; ++j) {
    double c, s, r;
    givens(R_(j, j), R_(j + 1, j), c, s, r);
    if (R_(j + 1, j) == 0) continue;
    for (Index k = j; k + 1 < q_; ++k) {
      const double a = R_(j, k), b = R_(j + 1, k);
      R_(j, k) = c * a + s * b;
      R_(j + 1, k) = -s * a + c * b;
    }
    R_(j + 1, j) = 0;
    double* a = J_.col(j).data();
    double* b = J_.col(j + 1).data();
    for (Index i = 0; i < J_.rows(); ++i) {
      const double ai = a[i], bi = b[i];
      a[i] = c * ai + s * bi;
      b[i] = -s * ai + c * bi;
    }
  }
  R_.col(q_ - 1).head(q_).setZero();
  --q_;
  const Index row = active_[static_cast<size_t>(l)];
  isActive_[static_cast<size_t>(row)] = 0;
  active_.erase(active_.begin() + l);
  sign_.erase(sign_.begin() + l);
  for (Index j = l; j < q_; ++j) u_[j] = u_[j + 1];
  u_.conservativeResize(q_);
}

ActiveSetResult DualActiveSet::solve(double tolerance, int maxIterations) {
  const Index n = J_.rows(), m = numRows();
  ActiveSetResult out;
  out.duals = Vector::Zero(m);
  auto violation = [&](Index i) {
    const Row& r = rows_[static_cast<size_t>(i)];
    return tolerance * (1 + std::fabs(r.row.rhs) / r.norm);
  };
  auto finish = [&](QpStatus status, std::string message) {
    out.status = status;
    out.message = std::move(message);
    out.y = y_;
    return out;
  };
  if (violatedRow_ >= 0) {
    out.duals[violatedRow_] = rows_[static_cast<size_t>(violatedRow_)].row.rhs > 0 ? 1 : -1;
    return finish(QpStatus::Infeasible, "a row without free variables is violated");
  }
  for (int it = 0;; ++it) {
    // The most violated row (relative to its tolerance) enters, equalities first: they never
    // leave, so the inequalities are then chosen on the affine set they define.
    Index p = -1;
    double worst = 0;
    bool worstEquality = false;
    for (Index i = 0; i < m; ++i) {
      if (isActive_[static_cast<size_t>(i)]) continue;
      const Row& r = rows_[static_cast<size_t>(i)];
      if (r.norm == 0) continue;  // an empty row: the caller decided it
      const double s = slack(i) / violation(i);
      const double v = r.equality ? -std::fabs(s) : s;
      if (v >= -1) continue;
      if ((r.equality && !worstEquality) || (r.equality == worstEquality && v < worst))
        worst = v, p = i, worstEquality = r.equality;
    }
    if (p < 0) {
      for (size_t j = 0; j < active_.size(); ++j)
        out.duals[active_[j]] =
            sign_[j] * u_[static_cast<Index>(j)] / rows_[static_cast<size_t>(active_[j])].norm;
      out.iterations = it;
      return finish(QpStatus::Optimal, "");
    }
    const Row& rp = rows_[static_cast<size_t>(p)];
    // An equality above its value enters as -a'y >= -b.
    const double sign = rp.equality && slack(p) > 0 ? -1.0 : 1.0;
    double uPlus = 0;
    for (;;) {  // until p is in the working set
      if (++out.iterations > maxIterations)
        return finish(QpStatus::IterationLimit,
                      "the active-set method reached its iteration limit");
      Vector dp = project(p, sign / rp.norm);
      const Index q = q_;
      const Vector z = J_.rightCols(n - q) * dp.tail(n - q);
      const Vector r = R_.topLeftCorner(q, q).triangularView<Eigen::Upper>().solve(dp.head(q));
      // Partial step: the first active inequality multiplier to reach zero.
      double t1 = std::numeric_limits<double>::infinity();
      Index l = -1;
      for (Index j = 0; j < q; ++j)
        if (!rows_[static_cast<size_t>(active_[static_cast<size_t>(j)])].equality && r[j] > 0 &&
            u_[j] / r[j] < t1)
          t1 = u_[j] / r[j], l = j;
      // Full step: row p becomes tight.
      const double zn = dp.tail(n - q).squaredNorm();
      const bool noPrimalStep = zn <= 1e-24;
      const double sp = sign * slack(p);
      const double t2 = noPrimalStep ? std::numeric_limits<double>::infinity() : -sp / zn;
      if (noPrimalStep && l < 0) {
        // n_p = sum r_j n_j with r_j <= 0 on every active inequality: n_p - sum r_j n_j = 0
        // with non-negative weights on the inequalities, while n_p y >= d_p is violated where
        // the active rows hold: infeasible.
        out.duals[p] = sign / rp.norm;
        for (Index j = 0; j < q; ++j)
          out.duals[active_[static_cast<size_t>(j)]] =
              -sign_[static_cast<size_t>(j)] * r[j] /
              rows_[static_cast<size_t>(active_[static_cast<size_t>(j)])].norm;
        return finish(QpStatus::Infeasible,
                      "the inequality constraints have no feasible point (Farkas certificate)");
      }
      const double t = std::min(t1, t2);
      if (!noPrimalStep) y_ += t * z;
      u_ -= t * r;
      uPlus += t;
      if (t2 <= t1) {
        if (!add(dp))
          return finish(QpStatus::NumericalFailure, "the active-set factorization became singular");
        active_.push_back(p);
        sign_.push_back(sign);
        isActive_[static_cast<size_t>(p)] = 1;
        u_.conservativeResize(q + 1);
        u_[q] = uPlus;
        break;
      }
      drop(l);
    }
  }
}

ActiveSetResult solveDenseActiveSet(const Eigen::MatrixXd& J0, const Vector& yFree,
                                    const Eigen::SparseMatrix<double, Eigen::RowMajor>& C,
                                    const Vector& d, double tolerance, int maxIterations) {
  DualActiveSet qp(J0, yFree);
  for (Index i = 0; i < C.rows(); ++i) {
    LinearRow row;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(C, i); it; ++it)
      row.terms.emplace_back(static_cast<Index>(it.col()), it.value());
    row.rhs = d[i];
    qp.addRow(row, false);
  }
  return qp.solve(tolerance, maxIterations);
}

}  // namespace rmiq::solver
