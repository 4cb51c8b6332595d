// SPDX-License-Identifier: MIT
#include "miqp/warm_starts.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "param/orientation.h"

namespace rmiq::miqp {
namespace {

// A hash of the rows' terms and right-hand sides, a word at a time (a first test; equal sets
// are compared). Every relaxation of the search asks for its separators' set: byte-wise
// FNV-1a over botijo edge-rel 0.2's 322 separators took 4% of the run.
std::uint64_t rowsKey(const std::vector<solver::LinearRow>& rows) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](std::uint64_t v) {
    h = (h ^ v) * 0x9E3779B97F4A7C15ull;
    h ^= h >> 29;
  };
  auto bits = [](double d) {
    std::uint64_t v;
    std::memcpy(&v, &d, sizeof v);
    return v;
  };
  mix(rows.size());
  for (const solver::LinearRow& r : rows) {
    mix(r.terms.size());
    for (auto [k, a] : r.terms) mix(static_cast<std::uint64_t>(k)), mix(bits(a));
    mix(bits(r.rhs));
  }
  return h;
}

bool sameRows(const std::vector<solver::LinearRow>& a, const std::vector<solver::LinearRow>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].rhs != b[i].rhs || a[i].terms != b[i].terms) return false;
  return true;
}

}  // namespace

std::uint64_t WarmStarts::separatorSet(const std::vector<solver::LinearRow>& rows) {
  if (rows.empty()) return 0;
  const std::uint64_t key = rowsKey(rows);
  for (const SeparatorSet& s : separatorSets_)
    if (s.key == key && sameRows(s.rows, rows)) return s.id;
  // The rounding's margins make a new set per class: the oldest sets are forgotten (their
  // states no longer match anything and age out).
  if (separatorSets_.size() >= 32) separatorSets_.erase(separatorSets_.begin());
  separatorSets_.push_back({key, ++lastSeparatorSet_, rows});
  return lastSeparatorSet_;
}

WarmStarts::WarmStarts(const ReducedGrid& reduced, const solver::QpOptions& qp, Index maxUnknowns,
                       size_t maxBytes)
    : red_(reduced), qp_(qp), maxBytes_(maxBytes) {
  const Index n = red_.numReduced();
  if (!red_.sub.consistent || n == 0 || n > maxUnknowns) return;
  Eigen::MatrixXd J0;
  solver::Vector yFree;
  if (!solver::denseStart(red_.Q, red_.c, J0, yFree)) return;
  states_.push_back(State{solver::DualActiveSet(J0, yFree), 0, {}, {}, false, 0});
  enabled_ = true;
}

solver::QpResult WarmStarts::solve(const std::vector<solver::LinearRow>& separators,
                                   const Fixes& fixes, const std::vector<char>* faces) {
  ++solves_;
  const GridProblem& g = red_.problem;
  const Index F = static_cast<Index>(g.orientationFaceStart.size()) - 1;
  const std::uint64_t key = separatorSet(separators);
  auto wants = [&](Index f) { return !faces || (*faces)[static_cast<size_t>(f)]; };
  // The start: a prefix of the fixes, the same separators or none, a subset of the triangles.
  size_t best = 0;
  auto score = [&](const State& s) {
    return 4 * s.fixes.size() + 2 * s.faces.size() + (s.allFaces ? 2 * F : 0) +
           (s.separatorKey != 0 ? 1 : 0);
  };
  for (size_t i = 1; i < states_.size(); ++i) {
    const State& s = states_[i];
    if (s.fixes.size() > fixes.size() || (s.separatorKey != 0 && s.separatorKey != key)) continue;
    if (s.allFaces && faces) continue;
    if (!std::equal(s.fixes.begin(), s.fixes.end(), fixes.begin())) continue;
    bool subset = true;
    for (Index f : s.faces) subset = subset && wants(f);
    if (subset && score(s) > score(states_[best])) best = i;
  }
  states_[best].lastUse = ++clock_;
  if (best != 0) ++warmSolves_;
  // Into an evicted state's buffers when there is one: a fresh allocation of the dense
  // factors costs more in page faults than the copy itself.
  // (Copy assignment keeps the buffers of equal size.)
  State next;
  if (!spare_.empty()) {
    next = std::move(spare_.back());
    spare_.pop_back();
  }
  next = states_[best];

  solver::QpResult out;
  // The fixes beyond the prefix, as rows in the reduced variables.
  for (size_t i = next.fixes.size(); i < fixes.size(); ++i) {
    bool contradicts = false;
    if (const auto row = red_.fixRow(fixes[i].first, fixes[i].second, contradicts)) {
      next.qp.addRow(*row, true);
    } else if (contradicts) {
      out.status = solver::QpStatus::Infeasible;
      out.message = "a fix contradicts the equalities";
      return out;
    }
  }
  next.fixes = fixes;
  if (next.separatorKey == 0 && key != 0) {
    for (const solver::LinearRow& row : separators) next.qp.addRow(row, false);
    next.separatorKey = key;
  }
  if (!next.allFaces) {
    std::vector<char> has(static_cast<size_t>(F), 0);
    for (Index f : next.faces) has[static_cast<size_t>(f)] = 1;
    for (Index f = 0; f < F; ++f) {
      if (has[static_cast<size_t>(f)] || !wants(f)) continue;
      for (Index i = g.orientationFaceStart[f]; i < g.orientationFaceStart[f + 1]; ++i)
        next.qp.addRow(red_.orientationRows[static_cast<size_t>(i)], false);
      next.faces.push_back(f);
    }
    if (!faces) next.allFaces = true, next.faces.clear();
  }
  const solver::ActiveSetResult r = next.qp.solve(qp_.tolerance, qp_.maxActiveSetIterations);

  out.status = r.status;
  out.message = r.message;
  out.iterations = r.iterations;
  out.x = red_.toFull(r.y);
  out.objective = 0.5 * r.y.dot(red_.Q * r.y) + red_.c.dot(r.y) + red_.constant;
  out.maxEqualityViolation = 0;
  for (auto [k, v] : fixes)
    out.maxEqualityViolation = std::max(out.maxEqualityViolation, std::fabs(out.x[k] - v));
  out.minInequalitySlack = std::numeric_limits<double>::infinity();
  auto slackOf = [&](const solver::LinearRow& row) {
    out.minInequalitySlack = std::min(out.minInequalitySlack, param::rowValue(row, r.y));
  };
  for (const solver::LinearRow& row : separators) slackOf(row);
  for (Index f = 0; f < F; ++f)
    if (wants(f))
      for (Index i = g.orientationFaceStart[f]; i < g.orientationFaceStart[f + 1]; ++i)
        slackOf(red_.orientationRows[static_cast<size_t>(i)]);
  if (r.status != solver::QpStatus::Optimal) return out;
  next.lastUse = ++clock_;
  states_.push_back(std::move(next));
  size_t bytes = 0;
  for (const State& s : states_) bytes += s.qp.bytes();
  while (bytes > maxBytes_ && states_.size() > 2) {
    size_t lru = 1;
    for (size_t i = 2; i + 1 < states_.size(); ++i)
      if (states_[i].lastUse < states_[lru].lastUse) lru = i;
    bytes -= states_[lru].qp.bytes();
    if (spare_.size() < 2) spare_.push_back(std::move(states_[lru]));
    states_.erase(states_.begin() + static_cast<std::ptrdiff_t>(lru));
  }
  return out;
}

}  // namespace rmiq::miqp
