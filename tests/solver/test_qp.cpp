// SPDX-License-Identifier: MIT
// Equality elimination and the interior-point QP against brute-force active-set enumeration.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <limits>
#include <random>

#include "solver/elimination.h"
#include "solver/qp.h"

using namespace rmiq;
using namespace rmiq::solver;

namespace {

QuadraticProblem diagonalProblem(const Vector& target) {  // min sum (x_i - target_i)^2
  QuadraticProblem p;
  const Index n = target.size();
  p.Q.resize(n, n);
  for (Index i = 0; i < n; ++i) p.Q.insert(i, i) = 2.0;
  p.c = -2.0 * target;
  return p;
}

// Solves the equality-constrained QP with the rows in `active` as equalities (dense KKT).
bool denseEqualityQp(const Eigen::MatrixXd& Q, const Vector& c, const Eigen::MatrixXd& A,
                     const Vector& b, Vector& x) {
  const Index n = Q.rows(), m = A.rows();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  K.topLeftCorner(n, n) = Q;
  K.topRightCorner(n, m) = A.transpose();
  K.bottomLeftCorner(m, n) = A;
  Vector rhs(n + m);
  rhs << -c, b;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
  if (lu.rank() < n + m) return false;
  x = lu.solve(rhs).head(n);
  return true;
}

}  // namespace

TEST(Elimination, ChainsRedundancyAndContradiction) {
  // x0 = x1 + 2, x1 = 3 x2, and a redundant copy of the first row.
  const std::vector<LinearRow> rows = {
      {{{0, 1}, {1, -1}}, 2}, {{{1, 1}, {2, -3}}, 0}, {{{0, 2}, {1, -2}}, 4}};
  const AffineSubstitution s = eliminateEqualities(3, rows);
  ASSERT_TRUE(s.consistent);
  EXPECT_EQ(s.redundantRows, 1);
  ASSERT_EQ(s.numFree(), 1);
  const Vector y = Vector::Constant(1, 5.0);
  const Vector x = s.T * y + s.x0;
  EXPECT_DOUBLE_EQ(x[1], 3 * x[2]);
  EXPECT_DOUBLE_EQ(x[0], x[1] + 2);
  const std::vector<LinearRow> bad = {{{{0, 1}}, 1}, {{{0, 1}}, 2}};
  EXPECT_FALSE(eliminateEqualities(1, bad).consistent);
}

// The two-thread reduced Hessian is the one-thread product bit for bit (the relaxed stage's
// results depend on its last bits). A mesh-like Q (a band with random weights, some entries
// cancelling to exact zeros) and a T like the elimination's: a selection with a sign or a
// second term per row.
TEST(ReducedHessian, TwoThreadsEqualOneThreadBitForBit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> w(0.1, 2.0);
  const Index n = 30000, m = 20000;
  std::vector<Eigen::Triplet<double>> q, t;
  for (Index i = 0; i < n; ++i) {
    double diag = 0;
    for (Index d : {1, 2, 7, 173}) {
      if (i + d >= n) continue;
      const double v = -w(rng);
      q.emplace_back(i, i + d, v), q.emplace_back(i + d, i, v);
      diag -= v;
    }
    q.emplace_back(i, i, diag + 1e-3);
    const Index c = static_cast<Index>(rng() % m);
    t.emplace_back(i, c, rng() % 2 ? 1.0 : -1.0);
    if (rng() % 3 == 0) t.emplace_back(i, (c + 1 + rng() % 50) % m, 0.5);
  }
  SparseMatrix Q(n, n), T(n, m);
  Q.setFromTriplets(q.begin(), q.end());
  T.setFromTriplets(t.begin(), t.end());
  const SparseMatrix Tt = T.transpose();
  ASSERT_GE(Q.nonZeros(), 200000);
  const SparseMatrix one = reducedHessian(Tt, Q, T, std::numeric_limits<Index>::max());
  const SparseMatrix two = reducedHessian(Tt, Q, T, 1);
  ASSERT_EQ(one.nonZeros(), two.nonZeros());
  ASSERT_EQ(one.outerSize(), two.outerSize());
  for (Index j = 0; j <= one.outerSize(); ++j)
    ASSERT_EQ(one.outerIndexPtr()[j], two.outerIndexPtr()[j]);
  for (Index k = 0; k < one.nonZeros(); ++k) {
    ASSERT_EQ(one.innerIndexPtr()[k], two.innerIndexPtr()[k]);
    ASSERT_EQ(one.valuePtr()[k], two.valuePtr()[k]);  // exactly
  }
  // and it is T' Q T
  const Eigen::MatrixXd probe = Eigen::MatrixXd::Random(m, 2);
  const Eigen::MatrixXd expected = Tt * (Q * (T * probe));
  EXPECT_LT((two * probe - expected).norm(), 1e-9 * expected.norm());
}

TEST(Qp, EqualityConstrained) {
  QuadraticProblem p = diagonalProblem(Vector::Map(std::vector<double>{1, 2}.data(), 2));
  p.equalities = {{{{0, 1}, {1, 1}}, 1}};  // x + y = 1
  const QpResult r = solveQp(p);
  ASSERT_EQ(r.status, QpStatus::Optimal);
  EXPECT_NEAR(r.x[0], 0.0, 1e-12);
  EXPECT_NEAR(r.x[1], 1.0, 1e-12);
  EXPECT_EQ(r.iterations, 0);
}

TEST(Qp, InequalitiesActiveAndInactive) {
  QuadraticProblem p = diagonalProblem(Vector::Map(std::vector<double>{1, 2, 3}.data(), 3));
  p.inequalities = {{{{0, 1}}, 2}, {{{1, -1}}, 0}, {{{2, 1}}, -5}};  // x >= 2, y <= 0, z >= -5
  const QpResult r = solveQp(p);
  ASSERT_EQ(r.status, QpStatus::Optimal) << r.message;
  EXPECT_NEAR(r.x[0], 2.0, 1e-8);
  EXPECT_NEAR(r.x[1], 0.0, 1e-8);
  EXPECT_NEAR(r.x[2], 3.0, 1e-8);
  EXPECT_GE(r.minInequalitySlack, -1e-9);
}

TEST(Qp, InfeasibleIsReported) {
  QuadraticProblem p = diagonalProblem(Vector::Zero(1));
  p.inequalities = {{{{0, 1}}, 1}, {{{0, -1}}, 0}};  // x >= 1 and x <= 0
  EXPECT_NE(solveQp(p).status, QpStatus::Optimal);
  QuadraticProblem q = diagonalProblem(Vector::Zero(1));
  q.equalities = {{{{0, 1}}, 1}, {{{0, 1}}, 2}};
  EXPECT_EQ(solveQp(q).status, QpStatus::Infeasible);
}

// Both inequality methods: the dense active set (small problems, the default) and the interior
// point (forced by maxDenseActiveSet = 0).
class QpMethod : public ::testing::TestWithParam<Index> {
 protected:
  QpOptions options() const {
    QpOptions o;
    o.maxDenseActiveSet = GetParam();
    return o;
  }
};
std::string methodName(const ::testing::TestParamInfo<Index>& method) {
  return method.param ? "ActiveSet" : "InteriorPoint";
}
INSTANTIATE_TEST_SUITE_P(Methods, QpMethod, ::testing::Values(Index{0}, Index{1500}), methodName);

TEST_P(QpMethod, RandomConvexQpsMatchBruteForce) {
  std::mt19937 rng(12345);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    const Index n = 5, m = 7;
    Eigen::MatrixXd B(n, n);
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j < n; ++j) B(i, j) = gauss(rng);
    const Eigen::MatrixXd Q = B * B.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    Vector c(n), xf(n);
    for (Index i = 0; i < n; ++i) c[i] = 3 * gauss(rng), xf[i] = gauss(rng);
    Eigen::MatrixXd G(m, n);
    Vector g(m);
    for (Index k = 0; k < m; ++k) {
      for (Index i = 0; i < n; ++i) G(k, i) = gauss(rng);
      g[k] = G.row(k).dot(xf) - unit(rng);  // xf is strictly feasible
    }
    QuadraticProblem p;
    p.Q = Q.sparseView();
    p.c = c;
    for (Index k = 0; k < m; ++k) {
      LinearRow row;
      for (Index i = 0; i < n; ++i) row.terms.emplace_back(i, G(k, i));
      row.rhs = g[k];
      p.inequalities.push_back(row);
    }
    const QpResult r = solveQp(p, options());
    ASSERT_EQ(r.status, QpStatus::Optimal) << "trial " << trial << ": " << r.message;
    // Brute force: the optimum solves the equality QP of its active set.
    double best = std::numeric_limits<double>::infinity();
    for (int mask = 0; mask < (1 << m); ++mask) {
      std::vector<Index> act;
      for (Index k = 0; k < m; ++k)
        if (mask >> k & 1) act.push_back(k);
      if (static_cast<Index>(act.size()) > n) continue;
      Eigen::MatrixXd A(act.size(), n);
      Vector b(act.size());
      for (size_t i = 0; i < act.size(); ++i) A.row(i) = G.row(act[i]), b[i] = g[act[i]];
      Vector x;
      if (!denseEqualityQp(Q, c, A, b, x)) continue;
      if (((G * x - g).array() < -1e-9).any()) continue;
      best = std::min(best, 0.5 * x.dot(Q * x) + c.dot(x));
    }
    EXPECT_NEAR(r.objective, best, 1e-7 * (1 + std::fabs(best))) << "trial " << trial;
  }
}

// A feasible set without interior (x0 = 1 through two opposite rows, duplicated), dependent
// rows, and a row the equalities determine: the active set finds the optimum exactly, the
// interior point to its acceptable tolerance (it used to diverge on such sets).
TEST_P(QpMethod, FeasibleSetsWithoutInterior) {
  QuadraticProblem p = diagonalProblem(Vector::Map(std::vector<double>{3, -1, 0}.data(), 3));
  p.equalities = {{{{2, 1}}, 0.5}};  // x2 = 0.5
  p.inequalities = {{{{0, 1}}, 1}, {{{0, -1}}, -1},       {{{0, 2}}, 2},   {{{0, -1}}, -1},
                    {{{1, 1}}, 0}, {{{0, 1}, {1, 1}}, 1}, {{{2, 1}}, 0.5}, {{{2, -1}}, -0.5}};
  const QpResult r = solveQp(p, options());
  ASSERT_EQ(r.status, QpStatus::Optimal) << r.message;
  EXPECT_NEAR(r.x[0], 1.0, 1e-6);
  EXPECT_NEAR(r.x[1], 0.0, 1e-6);
  EXPECT_NEAR(r.x[2], 0.5, 1e-6);
  EXPECT_GE(r.minInequalitySlack, -1e-6);
  ASSERT_EQ(r.duals.size(), static_cast<Index>(p.inequalities.size()));
  EXPECT_GE(r.duals.minCoeff(), 0.0);
}

// Infeasible problems come with a Farkas certificate w >= 0 on the rows: G'w = 0 and g'w > 0
// (so no x satisfies G x >= g). Random feasible rows plus one that contradicts a non-negative
// combination of three of them.
TEST(Qp, ActiveSetCertifiesInfeasibility) {
  std::mt19937 rng(7);
  std::normal_distribution<double> gauss;
  for (int trial = 0; trial < 20; ++trial) {
    const Index n = 6;
    QuadraticProblem p = diagonalProblem(Vector::Zero(n));
    Eigen::MatrixXd G(9, n);
    Vector g(9);
    for (Index k = 0; k < 8; ++k) {
      for (Index i = 0; i < n; ++i) G(k, i) = gauss(rng);
      g[k] = -1 - std::fabs(gauss(rng));  // x = 0 satisfies these
    }
    // row 8: -(G0 + 2 G3 + G5) x >= -(g0 + 2 g3 + g5) + 1 contradicts rows 0, 3, 5
    G.row(8) = -(G.row(0) + 2 * G.row(3) + G.row(5));
    g[8] = -(g[0] + 2 * g[3] + g[5]) + 1;
    for (Index k = 0; k < 9; ++k) {
      LinearRow row;
      for (Index i = 0; i < n; ++i) row.terms.emplace_back(i, G(k, i));
      row.rhs = g[k];
      p.inequalities.push_back(row);
    }
    const QpResult r = solveQp(p);
    ASSERT_EQ(r.status, QpStatus::Infeasible) << "trial " << trial << ": " << r.message;
    ASSERT_EQ(r.duals.size(), 9);
    EXPECT_GE(r.duals.minCoeff(), -1e-12);
    const Vector w = r.duals / r.duals.lpNorm<Eigen::Infinity>();
    EXPECT_LT((G.transpose() * w).lpNorm<Eigen::Infinity>(), 1e-9) << "trial " << trial;
    EXPECT_GT(g.dot(w), 1e-3) << "trial " << trial;
  }
}

namespace {

// A path graph Laplacian of n vertices pinned at vertex 0 by an equality, a linear term that
// pushes the values up, and upper bounds x_i <= 10 at every `stride`-th vertex from 1 on.
QuadraticProblem pinnedPathWithBounds(Index n, Index stride) {
  QuadraticProblem p;
  std::vector<Eigen::Triplet<double>> t;
  for (Index i = 0; i + 1 < n; ++i) {
    t.emplace_back(i, i, 1), t.emplace_back(i + 1, i + 1, 1);
    t.emplace_back(i, i + 1, -1), t.emplace_back(i + 1, i, -1);
  }
  p.Q.resize(n, n);
  p.Q.setFromTriplets(t.begin(), t.end());
  p.c = Vector::Constant(n, -1.0);  // pushes values up
  p.equalities = {{{{0, 1}}, 0}};
  for (Index i = 1; i < n; i += stride) p.inequalities.push_back({{{i, -1}}, -10});  // x_i <= 10
  return p;
}

}  // namespace

TEST(Qp, SparseLaplacianWithPinAndBounds) {
  const QuadraticProblem p = pinnedPathWithBounds(2000, 100);
  const QpResult r = solveQp(p);
  ASSERT_EQ(r.status, QpStatus::Optimal) << r.message;
  EXPECT_NEAR(r.x[0], 0, 1e-9);
  EXPECT_GE(r.minInequalitySlack, -1e-7);
  EXPECT_NEAR(r.x[1901], 10.0, 1e-6);  // the last bound is active
}

// QpOptions::deadline: an interior point started after it stops before its first iteration
// (not optimal, its message says why), on both paths (the low-rank one for these few rows and
// the sparse one); without it the same problem is solved.
TEST(Qp, DeadlineStopsTheInteriorPoint) {
  const QuadraticProblem p = pinnedPathWithBounds(1500, 50);
  for (double maxDenseLowRank : {1e8, 0.0}) {  // low rank, then the sparse interior point
    QpOptions o;
    o.maxDenseLowRank = maxDenseLowRank;
    const QpResult solved = solveQp(p, o);
    EXPECT_EQ(solved.status, QpStatus::Optimal) << solved.message;
    EXPECT_GT(solved.iterations, 2);
    o.deadline = std::chrono::steady_clock::now() - std::chrono::seconds(1);
    const QpResult stopped = solveQp(p, o);
    EXPECT_EQ(stopped.status, QpStatus::IterationLimit) << maxDenseLowRank;
    EXPECT_EQ(stopped.iterations, 0) << maxDenseLowRank;
    EXPECT_NE(stopped.message.find("deadline"), std::string::npos) << stopped.message;
  }
}

// Node-sized problems (a few hundred unknowns, many active rows: several blocks of the dense
// factor's inverse, long reflections in the active set): the dense active set agrees with the
// interior point, with the fixes x_k = v (a selection of the free variables, the
// branch-and-bound nodes) and with a coupling equality (the general elimination).
TEST(Qp, ActiveSetAgreesWithInteriorPointOnNodeSizedProblems) {
  std::mt19937 rng(99);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Index n = 150, m = 260;
  std::vector<Eigen::Triplet<double>> t;
  for (Index i = 0; i < n; ++i) {  // a ring Laplacian plus a diagonal, with random weights
    const double w = 0.5 + unit(rng);
    const Index j = (i + 1) % n;
    t.emplace_back(i, i, w + 0.01), t.emplace_back(j, j, w);
    t.emplace_back(i, j, -w), t.emplace_back(j, i, -w);
  }
  for (bool coupled : {false, true}) {
    QuadraticProblem p;
    p.Q.resize(n, n);
    p.Q.setFromTriplets(t.begin(), t.end());
    p.c.resize(n);
    for (Index i = 0; i < n; ++i) p.c[i] = 5 * gauss(rng);
    Vector xf(n);
    for (Index i = 0; i < n; ++i) xf[i] = gauss(rng);
    for (Index i = 0; i < n; i += 10) {  // fixes
      p.equalities.push_back({{{i, 1.0}}, xf[i]});
      if (coupled && i + 5 < n)
        p.equalities.push_back({{{i + 3, 1.0}, {i + 5, -1.0}}, xf[i + 3] - xf[i + 5]});
    }
    for (Index k = 0; k < m; ++k) {  // sparse rows, strictly feasible at xf
      LinearRow row;
      const Index a = static_cast<Index>(unit(rng) * n) % n, b = (a + 1 + k % 7) % n;
      row.terms = {{a, gauss(rng)}, {b, gauss(rng)}};
      row.rhs = row.terms[0].second * xf[a] + row.terms[1].second * xf[b] - 0.01 * unit(rng);
      p.inequalities.push_back(row);
    }
    QpOptions interior;
    interior.maxDenseActiveSet = 0;
    const QpResult as = solveQp(p), ip = solveQp(p, interior);
    ASSERT_EQ(as.status, QpStatus::Optimal) << as.message;
    ASSERT_EQ(ip.status, QpStatus::Optimal) << ip.message;
    EXPECT_GT(as.iterations, 20) << "the case should keep many rows active";
    EXPECT_NEAR(as.objective, ip.objective, 1e-7 * (1 + std::fabs(ip.objective)));
    EXPECT_LT((as.x - ip.x).lpNorm<Eigen::Infinity>(), 1e-5);
    EXPECT_GE(as.minInequalitySlack, -1e-9);
    EXPECT_LT(as.maxEqualityViolation, 1e-9);
  }
}
