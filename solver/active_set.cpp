// SPDX-License-Identifier: MIT
#include "solver/active_set.h"

#include <cmath>
#include <limits>
#include <vector>

namespace rmiq::solver {
namespace {

using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

// Rotation (c, s) with [c s; -s c] (a, b)' = (r, 0)'.
void givens(double a, double b, double& c, double& s, double& r) {
  r = std::hypot(a, b);
  if (r == 0) {
    c = 1, s = 0;
    return;
  }
  c = a / r, s = b / r;
}

// The factorization of the working set (Goldfarb-Idnani's J = L^-T Q, R): the first q columns
// of J span the active normals through R (J1 R = L^-T N), the others their H-orthogonal
// complement, so z = J2 J2' n is the primal step direction for a new normal n and R^-1 J1' n
// its dual one.
struct WorkingSet {
  Eigen::MatrixXd J, R;
  Index q = 0;
  Vector work;  // workspace of the reflections (J's rows)

  // d = J' n for the normal n = row i of C, scaled by `scale`.
  Vector project(const RowMatrix& C, Index i, double scale) const {
    Vector d = Vector::Zero(J.cols());
    for (RowMatrix::InnerIterator it(C, i); it; ++it)
      d.noalias() += (scale * it.value()) * J.row(it.col()).transpose();
    return d;
  }

  // Appends the normal with d = J' n: one Householder reflection maps d's tail onto its entry
  // q (the same reflection on J's trailing columns keeps J2 an H-orthonormal basis of the
  // complement), then d's head is the new column of R. One reflection is a matrix-vector
  // product and a rank-1 update; the n - q Givens rotations it replaces cost 1.5 times the
  // flops in column-pair sweeps (half of the branch-and-bound's time on botijo).
  bool add(Vector& d) {
    const Index n = J.cols(), k = n - q;
    if (k > 1) {
      auto tail = d.tail(k);
      double tau = 0, beta = 0;
      tail.makeHouseholderInPlace(tau, beta);
      J.rightCols(k).applyHouseholderOnTheRight(tail.tail(k - 1), tau, work.data());
      tail[0] = beta;
      tail.tail(k - 1).setZero();
    }
    if (std::fabs(d[q]) <= 1e-14 * d.head(q + 1).norm() || d[q] == 0) return false;
    R.col(q).head(q + 1) = d.head(q + 1);
    ++q;
    return true;
  }

  // Removes active position l: shift R's later columns left and restore its triangle with
  // rotations of adjacent rows (and the same on J's columns).
  void drop(Index l) {
    for (Index j = l; j + 1 < q; ++j) R.col(j).head(q) = R.col(j + 1).head(q);
    for (Index j = l; j + 1 < q; ++j) {
      double c, s, r;
      givens(R(j, j), R(j + 1, j), c, s, r);
      if (R(j + 1, j) == 0) continue;
      for (Index k = j; k + 1 < q; ++k) {
        const double a = R(j, k), b = R(j + 1, k);
        R(j, k) = c * a + s * b;
        R(j + 1, k) = -s * a + c * b;
      }
      R(j + 1, j) = 0;
      double* a = J.col(j).data();
      double* b = J.col(j + 1).data();
      for (Index i = 0; i < J.rows(); ++i) {
        const double ai = a[i], bi = b[i];
        a[i] = c * ai + s * bi;
        b[i] = -s * ai + c * bi;
      }
    }
    R.col(q - 1).head(q).setZero();
    --q;
  }
};

}  // namespace

ActiveSetResult solveDenseActiveSet(const Eigen::MatrixXd& J0, const Vector& yFree,
                                    const RowMatrix& C, const Vector& d, double tolerance,
                                    int maxIterations) {
  const Index n = J0.rows(), m = C.rows();
  ActiveSetResult out;
  out.duals = Vector::Zero(m);
  Vector norm(m);
  for (Index i = 0; i < m; ++i) norm[i] = C.row(i).norm();
  WorkingSet ws;
  ws.J = J0;
  ws.work.resize(n);
  ws.R = Eigen::MatrixXd::Zero(n, n);
  std::vector<Index> active;  // rows of the working set, in the order of R's columns
  Vector u;                   // their multipliers (for the normalized rows)
  Vector& y = out.y;
  y = yFree;
  auto slack = [&](Index i) { return (C.row(i).dot(y) - d[i]) / norm[i]; };
  auto violation = [&](Index i) { return tolerance * (1 + std::fabs(d[i]) / norm[i]); };
  std::vector<char> isActive(m, 0);
  for (int it = 0;; ++it) {
    // The most violated row (relative to its tolerance) enters.
    Index p = -1;
    double worst = 0;
    const Vector s = C * y - d;
    for (Index i = 0; i < m; ++i) {
      if (isActive[i]) continue;
      const double v = s[i] / norm[i] / violation(i);
      if (v < -1 && v < worst) worst = v, p = i;
    }
    if (p < 0) {
      out.status = QpStatus::Optimal;
      for (size_t j = 0; j < active.size(); ++j)
        out.duals[active[j]] = u[static_cast<Index>(j)] / norm[active[j]];
      out.iterations = it;
      return out;
    }
    double uPlus = 0;
    for (;;) {  // until p is in the working set
      if (++out.iterations > maxIterations) {
        out.status = QpStatus::IterationLimit;
        out.message = "the active-set method reached its iteration limit";
        return out;
      }
      Vector dp = ws.project(C, p, 1 / norm[p]);
      const Index q = ws.q;
      const Vector z = ws.J.rightCols(n - q) * dp.tail(n - q);
      const Vector r = ws.R.topLeftCorner(q, q).triangularView<Eigen::Upper>().solve(dp.head(q));
      // Partial step: the first active multiplier to reach zero.
      double t1 = std::numeric_limits<double>::infinity();
      Index l = -1;
      for (Index j = 0; j < q; ++j)
        if (r[j] > 0 && u[j] / r[j] < t1) t1 = u[j] / r[j], l = j;
      // Full step: row p becomes tight.
      const double zn = dp.tail(n - q).squaredNorm();
      const bool noPrimalStep = zn <= 1e-24;
      const double sp = slack(p);
      const double t2 = noPrimalStep ? std::numeric_limits<double>::infinity() : -sp / zn;
      if (noPrimalStep && l < 0) {
        // n_p = sum r_j n_j with every r_j <= 0: n_p - sum r_j n_j = 0 with non-negative
        // weights, while n_p y >= d_p is violated where the active rows hold: infeasible.
        out.status = QpStatus::Infeasible;
        out.message = "the inequality constraints have no feasible point (Farkas certificate)";
        out.duals[p] = 1 / norm[p];
        for (Index j = 0; j < q; ++j) out.duals[active[j]] = -r[j] / norm[active[j]];
        return out;
      }
      const double t = std::min(t1, t2);
      if (!noPrimalStep) y += t * z;
      u -= t * r;
      uPlus += t;
      if (t2 <= t1) {
        if (!ws.add(dp)) {
          out.status = QpStatus::NumericalFailure;
          out.message = "the active-set factorization became singular";
          return out;
        }
        active.push_back(p);
        isActive[p] = 1;
        u.conservativeResize(q + 1);
        u[q] = uPlus;
        break;
      }
      ws.drop(l);
      isActive[active[l]] = 0;
      active.erase(active.begin() + l);
      for (Index j = l; j + 1 < q; ++j) u[j] = u[j + 1];
      u.conservativeResize(q - 1);
    }
  }
}

}  // namespace rmiq::solver
