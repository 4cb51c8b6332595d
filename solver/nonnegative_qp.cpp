// SPDX-License-Identifier: MIT
#include "solver/nonnegative_qp.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace rmiq::solver {

namespace {

// L L' = K_FF for the free set F (in its order), L lower triangular in the top-left f x f
// block of a buffer that grows with F.
class FreeSetFactor {
 public:
  FreeSetFactor(const NonnegativeQpMatrix& K) : K_(K), m_(K.size()) {}
  Index size() const { return static_cast<Index>(free_.size()); }
  const std::vector<Index>& free() const { return free_; }

  // K(F, j) for the free rows F.
  Vector freePart(Index j) const { return K_.block(free_, {j}).col(0); }

  // Appends the rows `cand` (in order) that are independent of the free ones and of each other;
  // returns how many were appended.
  Index append(const std::vector<Index>& cand, double depTol) {
    const Index f = size(), k = static_cast<Index>(cand.size());
    if (k == 0) return 0;
    if (f + k > L_.rows()) {  // grown by doubling (the free set is often a small part of m)
      const Index cap = std::min<Index>(m_, std::max<Index>(2 * L_.rows(), f + k));
      Eigen::MatrixXd grown = Eigen::MatrixXd::Zero(cap, cap);
      grown.topLeftCorner(f, f) = L_.topLeftCorner(f, f);
      L_.swap(grown);
    }
    std::vector<Index> rows = free_;
    rows.insert(rows.end(), cand.begin(), cand.end());
    const Eigen::MatrixXd Kc = K_.block(rows, cand);  // K(F, V) above K(V, V)
    // X = L11^-1 K_FV (one block triangular solve), S = K_VV - X'X: the candidates' Schur
    // complement, factorized column by column skipping dependent ones.
    Eigen::MatrixXd X = Kc.topRows(f);
    if (f > 0) L_.topLeftCorner(f, f).triangularView<Eigen::Lower>().solveInPlace(X);
    Eigen::MatrixXd S(k, k);
    for (Index j = 0; j < k; ++j)
      for (Index i = j; i < k; ++i) S(i, j) = Kc(f + i, j);
    if (f > 0) S.triangularView<Eigen::Lower>() -= X.transpose() * X;
    std::vector<Index> kept;  // positions in cand of the accepted ones
    Eigen::MatrixXd N(k, k);  // new rows of L (accepted columns only, compacted)
    for (Index j = 0; j < k; ++j) {
      // Left-looking: column j against the accepted ones.
      const Index a = static_cast<Index>(kept.size());
      double pivot = S(j, j);
      for (Index t = 0; t < a; ++t) pivot -= N(j, t) * N(j, t);
      if (!(pivot > depTol * std::max(Kc(f + j, j), 1e-300))) continue;
      const double l = std::sqrt(pivot);
      N(j, a) = l;
      for (Index i = j + 1; i < k; ++i) {
        double v = S(i, j);
        for (Index t = 0; t < a; ++t) v -= N(i, t) * N(j, t);
        N(i, a) = v / l;
      }
      kept.push_back(j);
    }
    const Index a = static_cast<Index>(kept.size());
    for (Index r = 0; r < a; ++r) {
      const Index j = kept[r];
      for (Index i = 0; i < f; ++i) L_(f + r, i) = X(i, j);
      for (Index t = 0; t <= r; ++t) L_(f + r, f + t) = N(j, t);
      free_.push_back(cand[j]);
    }
    return a;
  }

  // Removes the free row at position p (a Givens rotation per later column).
  void remove(Index p) {
    const Index f = size();
    for (Index j = 0; j < f; ++j)
      for (Index i = p + 1; i < f; ++i) L_(i - 1, j) = L_(i, j);
    for (Index j = p; j + 1 < f; ++j) {
      const double x = L_(j, j), y = L_(j, j + 1), r = std::hypot(x, y);
      const double c = x / r, s = y / r;
      for (Index i = j; i + 1 < f; ++i) {
        const double u = L_(i, j), v = L_(i, j + 1);
        L_(i, j) = c * u + s * v;
        L_(i, j + 1) = -s * u + c * v;
      }
    }
    L_.row(f - 1).head(f).setZero();
    L_.col(f - 1).head(f).setZero();
    free_.erase(free_.begin() + p);
  }

  // K_FF^-1 rhs.
  Vector solve(const Vector& rhs) const {
    const Index f = size();
    Vector x = rhs;
    const auto L = L_.topLeftCorner(f, f).triangularView<Eigen::Lower>();
    L.solveInPlace(x);
    L.transpose().solveInPlace(x);
    return x;
  }

 private:
  const NonnegativeQpMatrix& K_;
  Index m_;
  Eigen::MatrixXd L_;
  std::vector<Index> free_;
};

}  // namespace

NonnegativeQpResult solveNonnegativeQp(const Eigen::MatrixXd& K, const Vector& b,
                                       const Vector& start, const NonnegativeQpOptions& opt) {
  struct Dense : NonnegativeQpMatrix {
    const Eigen::MatrixXd& K;
    explicit Dense(const Eigen::MatrixXd& k) : K(k) {}
    Index size() const override { return K.rows(); }
    Eigen::MatrixXd block(const std::vector<Index>& rows,
                          const std::vector<Index>& cols) const override {
      Eigen::MatrixXd out(rows.size(), cols.size());
      for (size_t j = 0; j < cols.size(); ++j)
        for (size_t i = 0; i < rows.size(); ++i) out(i, j) = K(rows[i], cols[j]);
      return out;
    }
    Vector times(const std::vector<Index>& cols, const Vector& x) const override {
      Vector y = Vector::Zero(K.rows());
      for (size_t j = 0; j < cols.size(); ++j) y += K.col(cols[j]) * x[j];
      return y;
    }
  };
  return solveNonnegativeQp(Dense(K), b, start, opt);
}

NonnegativeQpResult solveNonnegativeQp(const NonnegativeQpMatrix& K, const Vector& b,
                                       const Vector& start, const NonnegativeQpOptions& opt) {
  const Index m = b.size();
  NonnegativeQpResult r;
  r.z = Vector::Zero(m);
  Vector& z = r.z;
  // (an interior point's multipliers are all positive: the tiny ones of inactive rows start at
  // their bound, or each would leave the free set in a step of its own)
  const Index given = std::min(m, static_cast<Index>(start.size()));
  const double startMax = given ? start.head(given).cwiseMax(0.0).maxCoeff() : 0.0;
  for (Index i = 0; i < given; ++i)
    if (start[i] > opt.startThreshold * startMax) z[i] = start[i];
  FreeSetFactor factor(K);
  std::vector<char> isFree(m, 0);
  {
    std::vector<Index> warm;
    for (Index i = 0; i < m; ++i)
      if (z[i] > 0) warm.push_back(i);
    factor.append(warm, opt.dependenceTolerance);
    for (Index i : factor.free()) isFree[i] = 1;
    for (Index i = 0; i < m; ++i)
      if (!isFree[i]) z[i] = 0;  // a dependent warm row starts at its bound
  }
  // K_FF^-1 K_Fj: how the free multipliers must move for z_j to rise with their slacks kept 0.
  auto freeResponse = [&](Index j) { return factor.solve(factor.freePart(j)); };
  for (; r.iterations < opt.maxIterations; ++r.iterations) {
    const std::vector<Index>& F = factor.free();
    const Index f = factor.size();
    Vector bF(f);
    for (Index i = 0; i < f; ++i) bF[i] = b[F[i]];
    const Vector zs = factor.solve(bF);  // the minimizer on the face z_A = 0
    Index blocking = -1;
    double alpha = 1;
    for (Index i = 0; i < f; ++i)
      if (zs[i] <= 0) {
        const double zi = z[F[i]], step = zi / (zi - zs[i]);
        if (blocking < 0 || step < alpha) alpha = step, blocking = i;
      }
    if (blocking >= 0) {
      // Step from z (feasible) towards zs until a multiplier reaches 0; those heading below 0
      // leave F (rows just added, at 0, whose zs is positive stay).
      for (Index i = 0; i < f; ++i) z[F[i]] += alpha * (zs[i] - z[F[i]]);
      z[F[blocking]] = 0;
      for (Index i = f - 1; i >= 0; --i)
        if (z[F[i]] <= 0 && zs[i] <= 0) {
          z[F[i]] = 0;
          isFree[F[i]] = 0;
          factor.remove(i);
        }
      continue;
    }
    for (Index i = 0; i < f; ++i) z[F[i]] = zs[i];
    // Slacks of the bound rows: w = K_{:,F} z_F - b.
    Vector w = -b;
    if (f > 0) w += K.times(F, zs);
    std::vector<Index> violated;
    for (Index i = 0; i < m; ++i)
      if (!isFree[i] && w[i] < -opt.feasibilityTolerance) violated.push_back(i);
    if (violated.empty()) {
      r.solved = true;
      r.freeRows = f;
      return r;
    }
    // The most violated first, a block of them at once (Lawson and Hanson add one).
    const size_t batch = std::min(violated.size(), static_cast<size_t>(opt.maxBlock));
    std::partial_sort(violated.begin(), violated.begin() + static_cast<long>(batch), violated.end(),
                      [&](Index a, Index c) { return w[a] < w[c]; });
    violated.resize(batch);
    const Index before = factor.size();
    factor.append(violated, opt.dependenceTolerance);
    for (Index i = before; i < factor.size(); ++i) isFree[factor.free()[i]] = 1;
    if (factor.size() > before) continue;
    // The most violated row depends on the free ones: raising z_j moves their multipliers by
    // -t q and lowers the objective at the rate w_j < 0 (no curvature), so t grows until a
    // free multiplier reaches 0 and that row leaves; with none decreasing, the dual is unbounded
    // (the rows cannot hold together).
    const Index j = violated.front();
    for (;;) {
      const Vector q = freeResponse(j);
      const std::vector<Index>& Fj = factor.free();
      Index leave = -1;
      double t = 0;
      for (Index i = 0; i < factor.size(); ++i)
        if (q[i] > 0 && (leave < 0 || z[Fj[i]] / q[i] < t)) t = z[Fj[i]] / q[i], leave = i;
      if (leave < 0) {
        r.message = "the rows cannot hold together (unbounded dual)";
        r.freeRows = factor.size();
        return r;
      }
      for (Index i = 0; i < factor.size(); ++i) z[Fj[i]] = std::max(0.0, z[Fj[i]] - t * q[i]);
      z[j] += t;
      z[Fj[leave]] = 0;
      isFree[Fj[leave]] = 0;
      factor.remove(leave);
      if (factor.append({j}, opt.dependenceTolerance) == 1) {
        isFree[j] = 1;
        break;
      }
      if (++r.iterations >= opt.maxIterations) break;
    }
  }
  r.freeRows = factor.size();
  r.message = "iteration limit";
  return r;
}

}  // namespace rmiq::solver
