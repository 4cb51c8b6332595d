// SPDX-License-Identifier: MIT
// The dual active-set method with equality rows and warm starts, against the session's solve
// (equalities eliminated exactly) on random strictly convex QPs.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "solver/active_set.h"
#include "solver/qp.h"

using namespace rmiq;
using namespace rmiq::solver;

namespace {

struct Dense {
  Eigen::MatrixXd H;
  Vector h;
  Eigen::MatrixXd J0;  // L^-T
  Vector yFree;
};

Dense randomConvex(Index n, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd A(n, n);
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j) A(i, j) = g(rng);
  Dense d;
  d.H = A * A.transpose() + Eigen::MatrixXd::Identity(n, n);
  d.h.resize(n);
  for (Index i = 0; i < n; ++i) d.h[i] = 3 * g(rng);
  const Eigen::LLT<Eigen::MatrixXd> llt(d.H);
  const Eigen::MatrixXd L = llt.matrixL();
  d.J0 = L.transpose().triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(n, n));
  d.yFree = llt.solve(-d.h);
  return d;
}

LinearRow randomRow(Index n, std::mt19937& rng, double rhsShift) {
  std::normal_distribution<double> g(0.0, 1.0);
  LinearRow row;
  for (Index k = 0; k < n; ++k)
    if (g(rng) > 0.3) row.terms.emplace_back(k, g(rng));
  if (row.terms.empty()) row.terms.emplace_back(0, 1.0);
  row.rhs = g(rng) + rhsShift;
  return row;
}

QpResult reference(const Dense& d, const std::vector<LinearRow>& equalities,
                   const std::vector<LinearRow>& inequalities) {
  QuadraticProblem p;
  p.Q = d.H.sparseView();
  p.c = d.h;
  p.equalities = equalities;
  p.inequalities = inequalities;
  return solveQp(p);
}

}  // namespace

TEST(DualActiveSet, EqualitiesAndWarmStartsGiveTheSessionsOptimum) {
  std::mt19937 rng(7);
  int solved = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Index n = 6 + trial % 7;
    const Dense d = randomConvex(n, rng);
    std::vector<LinearRow> eq, ineq;
    for (int i = 0; i < 1 + trial % 3; ++i) eq.push_back(randomRow(n, rng, 0.0));
    for (int i = 0; i < 3 * n; ++i) ineq.push_back(randomRow(n, rng, -1.5));
    const QpResult ref = reference(d, eq, ineq);
    if (ref.status != QpStatus::Optimal) continue;  // a random infeasible set: next test

    DualActiveSet cold(d.J0, d.yFree);
    for (const LinearRow& r : eq) cold.addRow(r, true);
    for (const LinearRow& r : ineq) cold.addRow(r, false);
    const ActiveSetResult a = cold.solve(1e-12, 10000);
    ASSERT_EQ(a.status, QpStatus::Optimal) << trial << ": " << a.message;
    EXPECT_LE((a.y - ref.x).lpNorm<Eigen::Infinity>(), 1e-7 * (1 + ref.x.norm())) << trial;
    for (const LinearRow& r : eq) {
      double v = -r.rhs;
      for (auto [k, c] : r.terms) v += c * a.y[k];
      EXPECT_NEAR(v, 0.0, 1e-9) << trial;
    }

    // Warm: half the inequalities, then the equalities and the rest (the branch-and-bound
    // order: a solved parent, then its fixes and new orientation rows).
    DualActiveSet warm(d.J0, d.yFree);
    const size_t half = ineq.size() / 2;
    for (size_t i = 0; i < half; ++i) warm.addRow(ineq[i], false);
    ASSERT_EQ(warm.solve(1e-12, 10000).status, QpStatus::Optimal);
    DualActiveSet child = warm;  // a copy is an independent state
    for (const LinearRow& r : eq) child.addRow(r, true);
    for (size_t i = half; i < ineq.size(); ++i) child.addRow(ineq[i], false);
    const ActiveSetResult w = child.solve(1e-12, 10000);
    ASSERT_EQ(w.status, QpStatus::Optimal) << trial;
    EXPECT_LE((w.y - ref.x).lpNorm<Eigen::Infinity>(), 1e-7 * (1 + ref.x.norm())) << trial;
    EXPECT_EQ(warm.numRows(), static_cast<Index>(half));  // the parent is unchanged
    ++solved;
  }
  EXPECT_GE(solved, 20);  // most random sets are feasible: the comparison ran
}

TEST(DualActiveSet, ContradictingEqualityAndInequalityIsInfeasibleWithACertificate) {
  std::mt19937 rng(3);
  const Index n = 5;
  const Dense d = randomConvex(n, rng);
  DualActiveSet qp(d.J0, d.yFree);
  LinearRow fix{{{0, 1.0}, {1, 1.0}}, 1.0};    // y0 + y1 = 1
  LinearRow above{{{0, 2.0}, {1, 2.0}}, 3.0};  // 2 y0 + 2 y1 >= 3
  LinearRow other{{{2, 1.0}}, -10.0};          // y2 >= -10 (irrelevant)
  qp.addRow(other, false);
  ASSERT_EQ(qp.solve(1e-12, 1000).status, QpStatus::Optimal);
  qp.addRow(fix, true);
  qp.addRow(above, false);
  const ActiveSetResult r = qp.solve(1e-12, 1000);
  ASSERT_EQ(r.status, QpStatus::Infeasible);
  // Farkas: sum w_i a_i = 0 with w >= 0 on the inequalities and sum w_i b_i > 0.
  const std::vector<LinearRow> rows{other, fix, above};
  Vector combo = Vector::Zero(n);
  double rhs = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    for (auto [k, a] : rows[i].terms) combo[k] += r.duals[static_cast<Index>(i)] * a;
    rhs += r.duals[static_cast<Index>(i)] * rows[i].rhs;
  }
  EXPECT_GE(r.duals[0], -1e-12);
  EXPECT_GE(r.duals[2], -1e-12);
  EXPECT_LE(combo.lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_GT(rhs, 1e-9);
}

TEST(DualActiveSet, ARowWithoutFreeVariablesHoldsOrIsTheCertificate) {
  // A separator on variables the equalities determine has no coefficients left in y (or only
  // round-off): it is decided by its right-hand side alone, as in the session's presolve.
  std::mt19937 rng(5);
  const Dense d = randomConvex(4, rng);
  DualActiveSet holds(d.J0, d.yFree);
  holds.addRow(LinearRow{{{1, 1e-14}}, -2.0}, false);  // 0 >= -2
  const ActiveSetResult a = holds.solve(1e-12, 100);
  ASSERT_EQ(a.status, QpStatus::Optimal);
  EXPECT_LE((a.y - d.yFree).norm(), 1e-12);  // nothing else constrains: the free minimizer
  DualActiveSet violated(d.J0, d.yFree);
  violated.addRow(LinearRow{{{2, 1.0}}, -100.0}, false);  // y2 >= -100, holds
  violated.addRow(LinearRow{{}, 1.0}, false);             // 0 >= 1
  const ActiveSetResult b = violated.solve(1e-12, 100);
  ASSERT_EQ(b.status, QpStatus::Infeasible);
  EXPECT_EQ(b.duals[1], 1.0);
  EXPECT_EQ(b.duals[0], 0.0);
}
