// SPDX-License-Identifier: MIT
// Warm-started relaxations (miqp/warm_starts.h) against the cold ones (fixes eliminated, a new
// factorization) on a branch-and-bound-like sequence of fixes: a dive, a sibling, a
// finalization with every integer fixed.
#include <gtest/gtest.h>

#include <cmath>

#include "decimate/decimate.h"
#include "mesh/examples.h"
#include "miqp/branch_and_bound.h"
#include "miqp/grid_problem.h"
#include "miqp/separator_constraints.h"
#include "miqp/warm_starts.h"
#include "separate/separators.h"
#include "tests/support/front.h"

using namespace rmiq;

namespace {

void expectSameRelaxation(const miqp::GridProblem& g, const solver::QpResult& warm,
                          const solver::QpResult& cold, const std::string& what) {
  ASSERT_EQ(warm.status, cold.status) << what << ": " << warm.message << " / " << cold.message;
  if (cold.status != solver::QpStatus::Optimal) return;
  const double scale = 1 + cold.x.lpNorm<Eigen::Infinity>();
  EXPECT_LE((warm.x - cold.x).lpNorm<Eigen::Infinity>(), 1e-6 * scale) << what;
  EXPECT_NEAR(g.energy(warm.x), g.energy(cold.x), 1e-6 * (1 + std::fabs(g.energy(cold.x)))) << what;
}

}  // namespace

TEST(WarmStarts, FixesAndSiblingsGiveTheColdRelaxations) {
  const dtest::Front f = dtest::front(examples::genus(2));
  const param::RelaxedMap r = dtest::relax(f, 0.05);
  const decimate::DecimatedMap d = decimate::decimate(r, f.conn, f.features, f.sing);
  const miqp::GridProblem g = miqp::buildGridProblem(d);
  const miqp::MiqpOptions o;
  const miqp::ReducedGrid red(g, o.qp);
  // Separators of the root relaxation's close cone pairs, as the search has them.
  const solver::QpResult root0 = miqp::solveRelaxation(red, {}, {}, o.qp);
  ASSERT_EQ(root0.status, solver::QpStatus::Optimal);
  const auto paths = separate::closeConePairs(miqp::seamlessMesh(d, g, root0.x));
  std::vector<solver::LinearRow> rows;
  for (const miqp::Separator& s : miqp::separatorConstraints(g, root0.x, paths))
    rows.push_back(s.row);
  const std::vector<solver::LinearRow> sep = red.toReduced(rows);
  ASSERT_FALSE(sep.empty());  // genus 2 at 0.05: 8 rows

  miqp::WarmStarts warm(red, o.qp, o.maxWarmStartUnknowns);
  ASSERT_TRUE(warm.enabled()) << red.numReduced() << " unknowns";
  Index solves = 0;
  auto warmSolve = [&](const miqp::Fixes& fixes) {
    ++solves;
    return warm.solve(sep, fixes, nullptr);
  };
  const solver::QpResult root = warmSolve({});
  expectSameRelaxation(g, root, miqp::solveRelaxation(red, sep, {}, o.qp), "root");
  ASSERT_EQ(root.status, solver::QpStatus::Optimal);

  // A dive: the branch variables rounded a few more at a time, from the last solution.
  miqp::Fixes fixes;
  solver::Vector x = root.x;
  size_t next = 0, tested = 0;
  for (size_t chunk = 1; next < red.branchVariables.size() && tested < 8; chunk *= 2, ++tested) {
    const miqp::Fixes parent = fixes;
    for (size_t i = 0; i < chunk && next < red.branchVariables.size(); ++i, ++next) {
      const Index k = red.branchVariables[next];
      fixes.emplace_back(k, std::round(x[k]));
    }
    const solver::QpResult w = warmSolve(fixes);
    expectSameRelaxation(g, w, miqp::solveRelaxation(red, sep, fixes, o.qp),
                         "dive " + std::to_string(fixes.size()));
    // The sibling: the last fix on its other side, from the same parent.
    miqp::Fixes sibling = fixes;
    const Index k = sibling.back().first;
    sibling.back().second += x[k] > sibling.back().second ? 1 : -1;
    expectSameRelaxation(g, warmSolve(sibling), miqp::solveRelaxation(red, sep, sibling, o.qp),
                         "sibling " + std::to_string(sibling.size()));
    if (w.status != solver::QpStatus::Optimal) {
      fixes = parent;  // back up, as the search does
      break;
    }
    x = w.x;
  }
  EXPECT_GE(tested, 3u);
  // Every integer fixed (the finalization): the warm state adds the dependent ones too.
  miqp::Fixes all = fixes;
  std::vector<char> fixed(g.numVariables(), 0);
  for (auto [k, v] : fixes) fixed[k] = 1;
  for (Index k : g.integerVariables)
    if (!fixed[k]) all.emplace_back(k, std::round(x[k]));
  expectSameRelaxation(g, warmSolve(all), miqp::solveRelaxation(red, sep, all, o.qp),
                       "every integer fixed");
  EXPECT_GT(warm.warmSolves(), 0);
  EXPECT_EQ(warm.solves(), solves);
}
