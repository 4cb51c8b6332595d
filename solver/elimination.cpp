// SPDX-License-Identifier: MIT
#include "solver/elimination.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "mesh/union_find.h"

namespace rmiq::solver {
namespace {

// A sparse affine expression sum coef * x_var + constant, kept sorted by variable.
struct Expr {
  std::map<Index, double> terms;
  double constant = 0;
};

}  // namespace

AffineSubstitution eliminateEqualities(Index n, const std::vector<LinearRow>& rows, double pivotTol,
                                       const std::vector<int>* priority) {
  AffineSubstitution out;
  // definition[v]: v = expression in variables that are still free at the time of use.
  std::vector<Expr> definition(n);
  std::vector<char> eliminated(n, 0);
  // usedIn[v]: eliminated variables whose definition may mention the free variable v.
  std::vector<std::vector<Index>> usedIn(n);

  // Plain identities x_i = x_j (feature iso-lines, shared coordinates) are merged first with a
  // union-find: they become one variable and cause no fill-in in the general elimination.
  UnionFind alias(n);
  std::vector<char> isIdentity(rows.size(), 0);
  for (size_t i = 0; i < rows.size(); ++i) {
    const LinearRow& row = rows[i];
    if (row.rhs != 0 || row.terms.size() != 2 || row.terms[0].second != -row.terms[1].second ||
        row.terms[0].second == 0)
      continue;
    isIdentity[i] = 1;
    if (!alias.unite(row.terms[0].first, row.terms[1].first)) ++out.redundantRows;
  }
  // The representative of a class of identical variables is its member of the highest
  // priority (an integer variable, when priorities mark them), so that it stays free.
  std::vector<Index> representative(n, kInvalid);
  for (Index v = 0; v < n; ++v) {
    Index& r = representative[alias.find(v)];
    if (r == kInvalid || (priority && (*priority)[v] > (*priority)[r])) r = v;
  }
  for (Index v = 0; v < n; ++v) {
    const Index root = representative[alias.find(v)];
    if (root == v) continue;
    definition[v].terms[root] =
        1.0;  // v = its representative (which stays free or is defined later)
    eliminated[v] = 1;
    usedIn[root].push_back(v);
  }

  // Substitute already eliminated variables (their definitions are in terms of free ones only,
  // because every new elimination is substituted back into the earlier definitions).
  auto reduce = [&](const LinearRow& row) {
    Expr e;
    e.constant = -row.rhs;  // sum a x - rhs = 0
    for (auto [v, a] : row.terms) {
      if (a == 0) continue;
      if (!eliminated[v]) {
        e.terms[v] += a;
        continue;
      }
      for (auto [w, b] : definition[v].terms) e.terms[w] += a * b;
      e.constant += a * definition[v].constant;
    }
    return e;
  };

  for (size_t rowIndex = 0; rowIndex < rows.size(); ++rowIndex) {
    if (isIdentity[rowIndex]) continue;
    const LinearRow& row = rows[rowIndex];
    Expr e = reduce(row);
    double maxAbs = 0;
    for (auto& [v, a] : e.terms) maxAbs = std::max(maxAbs, std::fabs(a));
    for (auto it = e.terms.begin(); it != e.terms.end();)
      it = std::fabs(it->second) <= pivotTol * maxAbs ? e.terms.erase(it) : std::next(it);
    if (e.terms.empty()) {
      const double scale = std::max(1.0, std::fabs(row.rhs));
      if (std::fabs(e.constant) > 1e-9 * scale)
        out.consistent = false;
      else
        ++out.redundantRows;
      continue;
    }
    // Pivot: a unit coefficient if any (exact division), among those the variable fewest
    // earlier definitions mention (no substitution cascade, little fill), else the largest.
    Index pivot = e.terms.begin()->first;
    bool bestUnit = false;
    size_t bestUses = 0;
    double bestAbs = -1;
    int bestPriority = 0;
    for (auto [v, a] : e.terms) {
      const bool unit = std::fabs(a) == 1.0;
      const size_t uses = usedIn[v].size();
      const int pr = priority ? (*priority)[v] : 0;
      const bool better = bestAbs < 0 || pr < bestPriority ||
                          (pr == bestPriority &&
                           ((unit && !bestUnit) ||
                            (unit == bestUnit &&
                             (uses < bestUses || (uses == bestUses && std::fabs(a) > bestAbs)))));
      if (better)
        pivot = v, bestUnit = unit, bestUses = uses, bestAbs = std::fabs(a), bestPriority = pr;
    }
    const double a = e.terms[pivot];
    e.terms.erase(pivot);
    Expr def;  // pivot = -(rest)/a
    for (auto [v, b] : e.terms) def.terms[v] = -b / a;
    def.constant = -e.constant / a;
    // Keep every earlier definition free of the new pivot.
    for (Index w : usedIn[pivot]) {
      Expr& d = definition[w];
      auto it = d.terms.find(pivot);
      if (it == d.terms.end()) continue;
      const double coef = it->second;
      d.terms.erase(it);
      for (auto [v, b] : def.terms) {
        d.terms[v] += coef * b;
        if (usedIn[v].empty() || usedIn[v].back() != w) usedIn[v].push_back(w);
      }
      d.constant += coef * def.constant;
    }
    usedIn[pivot].clear();
    usedIn[pivot].shrink_to_fit();
    for (auto [v, b] : def.terms) usedIn[v].push_back(pivot);
    definition[pivot] = std::move(def);
    eliminated[pivot] = 1;
  }

  out.freeOf.assign(n, kInvalid);
  Index m = 0;
  for (Index v = 0; v < n; ++v)
    if (!eliminated[v]) out.freeOf[v] = m++;
  std::vector<Eigen::Triplet<double>> t;
  out.x0 = Vector::Zero(n);
  for (Index v = 0; v < n; ++v) {
    if (!eliminated[v]) {
      t.emplace_back(v, out.freeOf[v], 1.0);
      continue;
    }
    out.x0[v] = definition[v].constant;
    for (auto [w, b] : definition[v].terms)
      if (b != 0) t.emplace_back(v, out.freeOf[w], b);
  }
  out.T.resize(n, m);
  out.T.setFromTriplets(t.begin(), t.end());
  return out;
}

}  // namespace rmiq::solver
