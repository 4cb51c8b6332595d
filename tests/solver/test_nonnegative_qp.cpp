// SPDX-License-Identifier: MIT
// The dual active set of the low-rank QP path (solver/nonnegative_qp.h): the KKT conditions
// of min 1/2 z'Kz - b'z, z >= 0 on duals of random QPs with dependent and duplicate rows, warm
// starts, unbounded duals (infeasible rows); and QpSession's lazy rounds through it against
// the interior point.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "solver/nonnegative_qp.h"
#include "solver/qp.h"

using namespace rmiq;
using namespace rmiq::solver;

namespace {

// The dual of min 1/2 |y|^2 s.t. C y >= d (H = I, so K = C C' and b = d): rows C with m > n
// (dependent), some duplicated, d from a point that satisfies them all (a bounded dual).
struct DualProblem {
  Eigen::MatrixXd C, K;
  Vector b;
};
DualProblem randomDual(std::mt19937& rng, Index n, Index m, Index duplicates) {
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  DualProblem p;
  p.C.resize(m + duplicates, n);
  Vector xf(n);
  for (Index i = 0; i < n; ++i) xf[i] = 3 * gauss(rng);
  for (Index k = 0; k < m; ++k)
    for (Index i = 0; i < n; ++i) p.C(k, i) = gauss(rng);
  for (Index k = 0; k < duplicates; ++k) p.C.row(m + k) = p.C.row(k % m);
  p.b = p.C * xf - Vector::NullaryExpr(m + duplicates, [&](Index) { return unit(rng); });
  p.K = p.C * p.C.transpose();
  return p;
}

void expectKkt(const DualProblem& p, const NonnegativeQpResult& r, double tol) {
  ASSERT_TRUE(r.solved) << r.message;
  const Vector w = p.K * r.z - p.b;  // the rows' slacks C y - d at y = C' z
  EXPECT_GE(r.z.minCoeff(), 0.0);
  EXPECT_GE(w.minCoeff(), -tol);
  EXPECT_LT(r.z.cwiseProduct(w).cwiseAbs().maxCoeff(), tol * (1 + r.z.lpNorm<Eigen::Infinity>()));
}

}  // namespace

TEST(NonnegativeQp, RandomDualsMeetTheKktConditions) {
  std::mt19937 rng(2013);
  for (int trial = 0; trial < 40; ++trial) {
    const Index n = 4 + trial % 30, m = n / 2 + 3 * (trial % 7) + 1;
    const DualProblem p = randomDual(rng, n, m, trial % 3);
    const NonnegativeQpResult r = solveNonnegativeQp(p.K, p.b, Vector());
    expectKkt(p, r, 1e-8);
    // The primal point y = C' z is the projection of 0 onto {C y >= b}: no feasible point
    // nearer to 0 along any row's direction is missed (the objective cannot drop).
    if (::testing::Test::HasFailure()) FAIL() << "trial " << trial;
  }
}

// Warm starts (the lazy loop: the multipliers of the first rows' solve, then all rows) reach
// the cold solve's optimum; a start from any non-negative point does too.
TEST(NonnegativeQp, WarmStartsReachTheSameOptimum) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 2.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Index n = 40, m = 90;
    const DualProblem p = randomDual(rng, n, m, 5);
    const Index total = p.b.size(), first = total / 2;
    const NonnegativeQpResult cold = solveNonnegativeQp(p.K, p.b, Vector());
    ASSERT_TRUE(cold.solved) << cold.message;
    const NonnegativeQpResult part =
        solveNonnegativeQp(p.K.topLeftCorner(first, first), p.b.head(first), Vector());
    ASSERT_TRUE(part.solved) << part.message;
    const NonnegativeQpResult warm = solveNonnegativeQp(p.K, p.b, part.z);
    expectKkt(p, warm, 1e-8);
    const Vector any = Vector::NullaryExpr(total, [&](Index) { return unit(rng) - 0.5; });
    const NonnegativeQpResult fromAny = solveNonnegativeQp(p.K, p.b, any);
    expectKkt(p, fromAny, 1e-8);
    // One primal optimum (y = C' z is unique though z need not be: dependent rows).
    const Vector y = p.C.transpose() * cold.z;
    EXPECT_LT((p.C.transpose() * warm.z - y).norm(), 1e-7 * (1 + y.norm())) << trial;
    EXPECT_LT((p.C.transpose() * fromAny.z - y).norm(), 1e-7 * (1 + y.norm())) << trial;
  }
}

// Rows that cannot hold together (one contradicts a non-negative combination of three
// others): the dual is unbounded and the solve says so instead of returning multipliers.
TEST(NonnegativeQp, ContradictoryRowsAreNotSolved) {
  std::mt19937 rng(11);
  std::normal_distribution<double> gauss;
  for (int trial = 0; trial < 20; ++trial) {
    const Index n = 6;
    Eigen::MatrixXd C(9, n);
    Vector d(9);
    for (Index k = 0; k < 8; ++k) {
      for (Index i = 0; i < n; ++i) C(k, i) = gauss(rng);
      d[k] = -1 - std::fabs(gauss(rng));
    }
    C.row(8) = -(C.row(0) + 2 * C.row(3) + C.row(5));
    d[8] = -(d[0] + 2 * d[3] + d[5]) + 1;
    const NonnegativeQpResult r = solveNonnegativeQp(C * C.transpose(), d, Vector());
    EXPECT_FALSE(r.solved) << "trial " << trial;
    EXPECT_NE(r.message.find("cannot hold together"), std::string::npos) << r.message;
  }
}

namespace {

// A Laplacian on an n x n grid pinned at one corner, pushed up by its linear term and held
// down by x_i <= cap at a scattered subset of vertices (rows for the low-rank path).
QuadraticProblem pushedGrid(Index n, double cap, std::vector<LinearRow>& bounds) {
  QuadraticProblem p;
  std::vector<Eigen::Triplet<double>> t;
  auto id = [n](Index i, Index j) { return i * n + j; };
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j)
      for (auto [a, b] : {std::pair{i + 1, j}, std::pair{i, j + 1}}) {
        if (a >= n || b >= n) continue;
        const Index u = id(i, j), v = id(a, b);
        t.emplace_back(u, u, 1), t.emplace_back(v, v, 1);
        t.emplace_back(u, v, -1), t.emplace_back(v, u, -1);
      }
  p.Q.resize(n * n, n * n);
  p.Q.setFromTriplets(t.begin(), t.end());
  p.c = Vector::Constant(n * n, -0.01);
  p.equalities = {{{{0, 1}}, 0}};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (Index v = 1; v < n * n; ++v)
    if (unit(rng) < 0.5) bounds.push_back({{{v, -1}}, -cap * (0.5 + unit(rng))});
  return p;
}

}  // namespace

// QpSession's lazy rounds (more rows each time, the low-rank path): with the dual active set
// (QpOptions::minActiveSetInSpanRows reached) the same optimum as the interior point, round
// after round of one session, and as a fresh session with all rows.
TEST(NonnegativeQp, LazyRoundsOfASessionAgreeWithTheInteriorPoint) {
  std::vector<LinearRow> bounds;
  const QuadraticProblem p = pushedGrid(30, 2.0, bounds);
  QpOptions viaActiveSet, viaInteriorPoint;
  viaActiveSet.minActiveSetInSpanRows = 1;
  viaInteriorPoint.minActiveSetInSpanRows = 1 << 30;
  const QpSession a(p, viaActiveSet), ip(p, viaInteriorPoint);
  std::vector<LinearRow> rows;
  for (size_t round = 0; round < 4; ++round) {
    const size_t upto = bounds.size() * (round + 1) / 4;
    rows.assign(bounds.begin(), bounds.begin() + static_cast<long>(upto));
    const QpResult ra = a.solve(rows), ri = ip.solve(rows);
    ASSERT_EQ(ra.status, QpStatus::Optimal) << ra.message;
    ASSERT_EQ(ri.status, QpStatus::Optimal) << ri.message;
    EXPECT_GE(ra.minInequalitySlack, -1e-8) << round;
    EXPECT_NEAR(ra.objective, ri.objective, 1e-7 * (1 + std::fabs(ri.objective))) << round;
    EXPECT_LT((ra.x - ri.x).lpNorm<Eigen::Infinity>(), 1e-5) << round;
    EXPECT_GE(ra.duals.minCoeff(), 0.0);
  }
  const QpResult fresh = QpSession(p, viaActiveSet).solve(rows);
  const QpResult last = a.solve(rows);
  EXPECT_LT((fresh.x - last.x).lpNorm<Eigen::Infinity>(), 1e-8);
}

// The ways out of the dual active set: rows that cannot hold together (it stops on the
// unbounded dual; the sparse interior point certifies the infeasibility), and L^-1 P C^T over
// its budget (QpOptions::maxLowRankEntries: the sparse interior point solves it).
TEST(NonnegativeQp, SessionsFallBackToTheSparseInteriorPoint) {
  std::vector<LinearRow> bounds;
  const QuadraticProblem p = pushedGrid(30, 2.0, bounds);
  QpOptions o;
  o.minActiveSetInSpanRows = 1;
  o.maxLowRankRows = 0;  // no dense interior point in the span
  std::vector<LinearRow> contradictory = bounds;
  contradictory.push_back({{{77, 1}}, 1});   // x_77 >= 1
  contradictory.push_back({{{77, -1}}, 0});  // x_77 <= 0
  const QpResult infeasible = QpSession(p, o).solve(contradictory);
  EXPECT_EQ(infeasible.status, QpStatus::Infeasible) << infeasible.message;
  const QpResult viaActiveSet = QpSession(p, o).solve(bounds);
  ASSERT_EQ(viaActiveSet.status, QpStatus::Optimal) << viaActiveSet.message;
  o.maxLowRankEntries = 10;
  const QpResult overBudget = QpSession(p, o).solve(bounds);
  ASSERT_EQ(overBudget.status, QpStatus::Optimal) << overBudget.message;
  EXPECT_NEAR(overBudget.objective, viaActiveSet.objective,
              1e-7 * (1 + std::fabs(viaActiveSet.objective)));
}
