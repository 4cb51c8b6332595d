// SPDX-License-Identifier: MIT
#include "extract/fold_holes.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <unordered_set>

namespace rmiq::extract {
namespace {

using Quad = std::array<Index, 4>;

std::uint64_t edgeKey(Index a, Index b) { return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b); }

struct Tiling {
  std::vector<Quad> quads;
  int open = std::numeric_limits<int>::max();
  int ties = 0;  // other tilings with the same number of open edges
};

class Tiler {
 public:
  Tiler(const std::unordered_set<std::uint64_t>& edges, const std::vector<Quad>& candidates, int sheets)
      : edges_(edges), cand_(candidates), sheets_(sheets) {}

  Tiling best() {
    chosen_.clear();
    recurse(0);
    return best_;
  }

 private:
  // Half-edges of the chosen quads that neither close against an existing quad nor pair up.
  int openEdges() const {
    int open = 0;
    for (size_t i = 0; i < chosen_.size(); ++i)
      for (int k = 0; k < 4; ++k) {
        const Index a = chosen_[i][k], b = chosen_[i][(k + 1) % 4];
        if (edges_.count(edgeKey(b, a))) continue;
        bool paired = false;
        for (size_t j = 0; j < chosen_.size() && !paired; ++j)
          for (int l = 0; l < 4 && !paired; ++l) paired = chosen_[j][l] == b && chosen_[j][(l + 1) % 4] == a;
        open += !paired;
      }
    return open;
  }

  bool compatible(const Quad& q) const {
    for (const Quad& p : chosen_)
      for (int k = 0; k < 4; ++k)
        for (int l = 0; l < 4; ++l)
          if (p[k] == q[l] && p[(k + 1) % 4] == q[(l + 1) % 4]) return false;  // same directed edge
    return true;
  }

  void recurse(size_t from) {
    if (int(chosen_.size()) == sheets_) {
      const int open = openEdges();
      if (open < best_.open) best_ = {chosen_, open, 0};
      else if (open == best_.open) ++best_.ties;
      return;
    }
    for (size_t i = from; i < cand_.size(); ++i) {
      if (!compatible(cand_[i])) continue;
      chosen_.push_back(cand_[i]);
      recurse(i + 1);
      chosen_.pop_back();
    }
  }

  const std::unordered_set<std::uint64_t>& edges_;
  const std::vector<Quad>& cand_;
  int sheets_;
  std::vector<Quad> chosen_;
  Tiling best_;
};

}  // namespace

Index closeFoldHoles(const std::vector<FoldHoleGroup>& groups, const FoldHoleOptions& options,
                     std::vector<std::array<Index, 4>>& quads, std::vector<bool>& closed,
                     std::vector<Index>* filledBy) {
  closed.assign(groups.size(), false);
  if (filledBy) filledBy->clear();
  if (groups.empty()) return 0;
  std::unordered_set<std::uint64_t> edges;
  edges.reserve(quads.size() * 4);
  for (const Quad& q : quads)
    for (int k = 0; k < 4; ++k) edges.insert(edgeKey(q[k], q[(k + 1) % 4]));

  std::vector<bool> usable(groups.size(), false);
  for (size_t g = 0; g < groups.size(); ++g) {
    const FoldHoleGroup& h = groups[g];
    long product = 1;
    for (int k = 0; k < 4; ++k) product *= long(h.corners[k].size());
    usable[g] = h.sheets >= 1 && h.sheets <= options.maxSheets && product > 0 && product <= options.maxCandidateQuads;
  }
  Index added = 0;
  for (;;) {
    int bestGroup = -1;
    Tiling best;
    for (size_t g = 0; g < groups.size(); ++g) {
      if (!usable[g] || closed[g]) continue;
      const FoldHoleGroup& h = groups[g];
      std::vector<Quad> cand;
      for (Index a : h.corners[0])
        for (Index b : h.corners[1])
          for (Index c : h.corners[2])
            for (Index d : h.corners[3]) {
              const Quad q{a, b, c, d};
              bool ok = a != b && a != c && a != d && b != c && b != d && c != d;
              for (int k = 0; k < 4 && ok; ++k) ok = !edges.count(edgeKey(q[k], q[(k + 1) % 4]));
              if (ok) cand.push_back(q);
            }
      std::sort(cand.begin(), cand.end());
      cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
      const Tiling t = Tiler(edges, cand, h.sheets).best();
      if (t.quads.empty()) continue;
      if (t.open < best.open) best = t, bestGroup = int(g);
    }
    if (bestGroup < 0 || best.open > options.maxOpenEdges) break;
    closed[bestGroup] = true;
    for (const Quad& q : best.quads) {
      quads.push_back(q);
      if (filledBy) filledBy->push_back(Index(bestGroup));
      for (int k = 0; k < 4; ++k) edges.insert(edgeKey(q[k], q[(k + 1) % 4]));
      ++added;
    }
  }
  return added;
}

Index dissolveFoldDoublets(std::vector<Quad>& quads, size_t firstFold) {
  std::vector<bool> fold(quads.size(), false), removed(quads.size(), false);
  for (size_t i = firstFold; i < quads.size(); ++i) fold[i] = true;
  Index dissolved = 0;
  for (bool changed = true; changed;) {
    changed = false;
    std::unordered_map<Index, std::vector<size_t>> around;  // vertex -> quads using it
    for (size_t i = 0; i < quads.size(); ++i)
      if (!removed[i])
        for (Index v : quads[i]) around[v].push_back(i);
    for (size_t i = 0; i < quads.size() && !changed; ++i) {
      if (removed[i]) continue;
      for (int k = 0; k < 4 && !changed; ++k) {
        const Quad& q = quads[i];
        const Index v = q[k], a = q[(k + 1) % 4], x = q[(k + 2) % 4], c = q[(k + 3) % 4];
        const std::vector<size_t>& at = around[v];
        if (at.size() != 2) continue;
        const size_t j = at[0] == i ? at[1] : at[0];
        if (j == i || !(fold[i] || fold[j])) continue;
        const Quad& o = quads[j];
        const int l = int(std::find(o.begin(), o.end(), v) - o.begin());
        const Index y = o[(l + 2) % 4];
        if (o[(l + 1) % 4] != c || o[(l + 3) % 4] != a || y == x) continue;
        quads[i] = {a, x, c, y};
        fold[i] = true;
        removed[j] = true;
        ++dissolved;
        changed = true;
      }
    }
  }
  size_t w = 0;
  for (size_t i = 0; i < quads.size(); ++i)
    if (!removed[i]) quads[w++] = quads[i];
  quads.resize(w);
  return dissolved;
}

}  // namespace rmiq::extract
