// SPDX-License-Identifier: MIT
// Warm starts of the relaxations of one search (stage 6). Every branch-and-bound node and every
// step of the rounding is the relaxation of a node solved before with a few more fixes, or the
// orientation rows of a few more triangles (the lazy constraints of paper Sec. 3.4). The dual
// active set keeps every solved state valid as a start (solver/active_set.h), so a solve copies
// the closest state kept (the parent, the previous rounding step) and adds the missing rows,
// instead of eliminating the fixes and factorizing the Hessian anew (botijo: 201 nodes of
// about 6.5 ms each, mostly that factorization).
#pragma once
#include <cstdint>
#include <vector>

#include "miqp/relaxation.h"
#include "solver/active_set.h"

namespace rmiq::miqp {

class WarmStarts {
 public:
  // Enabled when the reduced problem has at most maxUnknowns unknowns (each state holds the
  // dense n x n J and the working set's R) and its Hessian is positive definite. At most maxBytes
  // of states are kept (the least recently used go first; more cost page faults on every copy).
  WarmStarts(const ReducedGrid& reduced, const solver::QpOptions& qp, Index maxUnknowns,
             size_t maxBytes = size_t{48} << 20);
  bool enabled() const { return enabled_; }

  // The relaxation with the rows `separators` (in the reduced variables), the orientation rows
  // of the triangles with faces[f] (every triangle if faces is null) and the fixes, from the
  // state with the longest prefix of the fixes and a subset of the rows.
  solver::QpResult solve(const std::vector<solver::LinearRow>& separators, const Fixes& fixes,
                         const std::vector<char>* faces);

  Index solves() const { return solves_; }
  Index warmSolves() const { return warmSolves_; }  // from a state with rows or fixes

 private:
  struct State {
    solver::DualActiveSet qp{Eigen::MatrixXd(), solver::Vector()};
    std::uint64_t separatorKey = 0;  // its separator set (0: no separator rows)
    Fixes fixes;
    std::vector<Index> faces;  // whose orientation rows it has
    bool allFaces = false;
    std::uint64_t lastUse = 0;
  };
  struct SeparatorSet {
    std::uint64_t key = 0;  // hash of the rows
    std::uint64_t id = 0;
    std::vector<solver::LinearRow> rows;
  };
  std::uint64_t separatorSet(const std::vector<solver::LinearRow>& rows);  // its id, 0 if none

  const ReducedGrid& red_;
  std::vector<SeparatorSet> separatorSets_;
  std::uint64_t lastSeparatorSet_ = 0;
  solver::QpOptions qp_;
  size_t maxBytes_;
  bool enabled_ = false;
  std::vector<State> states_;  // states_[0]: no rows
  std::vector<State> spare_;   // evicted, their buffers reused
  std::uint64_t clock_ = 0;
  Index solves_ = 0, warmSolves_ = 0;
};

}  // namespace rmiq::miqp
