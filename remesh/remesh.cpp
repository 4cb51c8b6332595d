// SPDX-License-Identifier: MIT
#include "remesh/remesh.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <utility>

#include "field/singularities.h"
#include "mesh/connectivity.h"
#include "mesh/error.h"
#include "mesh/meshes.h"
#include "miqp/separator_constraints.h"
#include "param/local_sizing.h"
#include "refine/refine.h"
#include "remesh/untangle.h"

namespace rmiq::remesh {
namespace {

// Thrown by remeshOnce when skipNoisySharpEdges stops the run with sharp edges; remesh()
// catches it by type (the run without them follows).
struct NoisySharpEdges : Error {
  NoisySharpEdges()
      : Error(ErrorCode::SolverFailure,
              "the sharp edges conflict with the map too often to be kept (scan noise)") {}
};

class Timer {
 public:
  Timer(RemeshStats& stats, const RemeshOptions& opt) : stats_(stats), opt_(opt) {}
  template <class Fn>
  auto run(const std::string& name, Fn&& fn) {
    const auto t0 = std::chrono::steady_clock::now();
    auto result = fn();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats_.stageSeconds.emplace_back(name, s);
    if (opt_.onStage) opt_.onStage(name, s);
    return result;
  }

 private:
  RemeshStats& stats_;
  const RemeshOptions& opt_;
};

double surfaceArea(const TriMesh& m) {
  double a = 0;
  for (const auto& f : m.faces)
    a +=
        0.5 *
        (m.positions[f[1]] - m.positions[f[0]]).cross(m.positions[f[2]] - m.positions[f[0]]).norm();
  return a;
}

// Whether a run without the detected sharp edges may replace the run with them.
bool mayDropSharpEdges(const RemeshOptions& opt) {
  return opt.dropFeaturesOnFailure && opt.features.detectSharpEdges;
}

// Whether detected sharp edges that look like scan noise are skipped (the prediction before
// any field and the relaxed stage's conflict test).
bool skipsNoisySharpEdges(const RemeshOptions& opt) {
  return opt.skipNoisySharpEdges && mayDropSharpEdges(opt);
}

// The requested edge length before any local refinement (as stage 3 computes it).
double uniformEdgeLength(const TriMesh& mesh, const RemeshOptions& opt) {
  if (opt.targetQuads > 0) return std::sqrt(surfaceArea(mesh) / opt.targetQuads);
  return opt.sizing.edgeLength > 0 ? opt.sizing.edgeLength
                                   : opt.sizing.edgeRel * boundingBoxDiagonal(mesh.positions);
}

// The finest edge length asked for anywhere: the uniform one, or a per-vertex sizing's least.
double smallestTarget(const TriMesh& mesh, const RemeshOptions& opt) {
  const std::vector<double>& h = opt.sizing.vertexSizing;
  if (opt.targetQuads > 0 || h.empty()) return uniformEdgeLength(mesh, opt);
  return *std::min_element(h.begin(), h.end());
}

// Stage 9's options for the quads of a run: the caller's, with the run's seed.
verify::QuadCheckOptions quadCheckOptions(const RemeshOptions& opt) {
  verify::QuadCheckOptions qo = opt.check;
  qo.seed = opt.seed;
  return qo;
}

// The surface of untangling and verification (the input, or the inspection surface) as stage 9
// queries it, built on a second thread from start() on (after the relaxed stage: the memory
// that stage freed is reused, so the peak stays; started at the beginning, beside the field,
// it raised igea's peak from 515 to 627 MB) and used by every attempt of every run.
class LazyReference {
 public:
  explicit LazyReference(const TriMesh& surface) : surface_(surface) {}
  void start() {
    if (pending_.valid() || ready_) return;
    pending_ = std::async(std::launch::async,
                          [this] { return std::make_unique<verify::ReferenceSurface>(surface_); });
  }
  const verify::ReferenceSurface& get() {
    start();
    if (!ready_) ready_ = pending_.get();
    return *ready_;
  }

 private:
  const TriMesh& surface_;
  std::future<std::unique_ptr<verify::ReferenceSurface>> pending_;
  std::unique_ptr<verify::ReferenceSurface> ready_;
};

// The integer search of the attempt after this one, on a second thread while this attempt's
// quads are untangled and checked (RemeshOptions::searchAhead). An attempt asks for a scale
// and rows; `Key` names them: the scale, and the grid loop rows as a count since they were
// last cleared (they are only appended to or cleared). Its log lines wait until it is taken.
class SearchAhead {
 public:
  struct Key {
    double scale = 0;
    int loopGeneration = 0;  // how often the loop rows were cleared
    size_t loopRows = 0;
    bool operator==(const Key& o) const {
      return scale == o.scale && loopGeneration == o.loopGeneration && loopRows == o.loopRows;
    }
  };
  SearchAhead() = default;
  SearchAhead(const SearchAhead&) = delete;
  SearchAhead& operator=(const SearchAhead&) = delete;
  ~SearchAhead() { drop(); }

  // `minus` and whatever mo's callbacks use must outlive the search (or drop()).
  void start(const Key& key, const decimate::DecimatedMap& minus,
             std::vector<solver::LinearRow> rows, miqp::MiqpOptions mo) {
    drop();
    key_ = key;
    cancel_ = false;
    log_.clear();
    if (mo.log) mo.log = [this](const std::string& line) { log_.push_back(line); };
    mo.cancel = &cancel_;
    result_ = std::async(std::launch::async, [&minus, rows = std::move(rows), mo = std::move(mo)] {
      return miqp::solveIntegerGridMap(minus, rows, mo);
    });
  }
  bool has(const Key& key) const { return result_.valid() && key_ == key; }
  // The search started for has(key) (rethrowing what it threw); its log lines go to `log`.
  miqp::IntegerGridMap take(const std::function<void(const std::string&)>& log) {
    miqp::IntegerGridMap r = result_.get();  // (the log lines are complete after it)
    if (log)
      for (const std::string& line : log_) log(line);
    return r;
  }
  // Stops a search that is not needed and waits for its thread.
  void drop() {
    if (!result_.valid()) return;
    cancel_ = true;
    try {
      result_.get();
    } catch (...) {  // a search not used: what it threw does not matter
    }
  }

 private:
  Key key_;
  std::atomic<bool> cancel_{false};
  std::vector<std::string> log_;
  std::future<miqp::IntegerGridMap> result_;
};

// What the runs of one remesh() call share. They differ in their sizing and in whether sharp
// edges are detected; `opt.field` is the caller's in all of them.
struct SharedAcrossRuns {
  explicit SharedAcrossRuns(const TriMesh& surface) : reference(surface) {}
  LazyReference reference;  // the surface of stages 8-9
  // Stage 1's smoothest cross field per feature-edge set (what it depends on besides the
  // mesh and opt.field): the fold refinement, the local sizing's retries and a second run with
  // the same features do not solve it again (botijo --layout: 0.45 s).
  std::vector<std::pair<std::vector<char>, field::CrossField>> fields;
};

}  // namespace

namespace {

// sharpScaleLimit: the scale limit of a run with detected sharp edges (maxScaleWithFeatures).
// `geometryIn`: the face frames if already computed (the sharp-edge test's); taken by the run.
RemeshResult remeshOnce(const TriMesh& mesh, const Connectivity& conn, SharedAcrossRuns& shared,
                        std::unique_ptr<field::FieldGeometry>& geometryIn, const RemeshOptions& opt,
                        double sharpScaleLimit = std::numeric_limits<double>::infinity()) {
  RemeshResult out;
  RemeshStats& st = out.stats;
  Timer timer(st, opt);
  // Stages 8-9 place and check the quads on this surface (the input or the inspection surface).
  const TriMesh& surface = opt.inspectionSurface ? *opt.inspectionSurface : mesh;
  st.onInspectionSurface = opt.inspectionSurface != nullptr;
  st.inputVertices = mesh.numVertices(), st.inputFaces = mesh.numFaces();

  // ---- stages 1-2: features, cross field, cones, cut graph ----
  // The face frames of these three stages, computed once and freed before the relaxed stage
  // (igea: 40 MB).
  auto geometry = timer.run("geometry", [&] {
    return geometryIn
               ? std::move(geometryIn)
               : std::make_unique<field::FieldGeometry>(field::computeFieldGeometry(mesh, conn));
  });
  const field::FieldGeometry& geo = *geometry;
  const field::FeatureGraph features = timer.run("features", [&] {
    return field::detectFeatures(mesh, conn, geo, opt.features, opt.userFeatureEdges);
  });
  const double maxScale =
      std::min(opt.miqp.maxScale,
               features.sharpEdges > 0 ? sharpScaleLimit : std::numeric_limits<double>::infinity());
  auto aboveLimit = [&](double scale) { return scale > maxScale * (1 + 1e-9); };
  field::CrossField cross = timer.run("field", [&] {
    if (!opt.userField.empty()) return field::crossFieldFromDirections(mesh, opt.userField);
    for (const auto& [edges, cached] : shared.fields)
      if (edges == features.isFeatureEdge) return cached;
    field::CrossField f = field::computeCrossField(mesh, conn, geo, features, opt.field);
    shared.fields.emplace_back(features.isFeatureEdge, f);
    return f;
  });
  const field::Singularities sing = timer.run("cones", [&] {
    field::SingularityOptions so = opt.singularities;
    if (so.dipoleEdges > 0 && opt.dipoleTargetFraction > 0) {
      const double edges =
          opt.dipoleTargetFraction * smallestTarget(mesh, opt) / meanEdgeLength(mesh);
      // (bounded: a path has fewer edges than the mesh has vertices)
      if (edges > so.dipoleEdges)
        so.dipoleEdges =
            static_cast<int>(std::lround(std::min(edges, static_cast<double>(mesh.numVertices()))));
    }
    if (!opt.userField.empty()) so.dipoleEdges = 0;  // a given field's cones are the input
    return field::computeMatchingsAndCones(mesh, conn, geo, features, cross, so);
  });
  cross.angle = sing.angle;  // re-smoothed around split cones: the field of the matchings
  geometry.reset();
  st.splitCones = sing.splitCones, st.coneQuarterMoves = sing.quarterMoves;
  st.cancelledDipoles = sing.cancelledDipoles;
  if (opt.miqp.log && sing.splitCones)
    opt.miqp.log("cones: " + std::to_string(sing.splitCones) + " cones of valence below " +
                 std::to_string(std::max(1, opt.singularities.minValence)) + " split, " +
                 std::to_string(sing.quarterMoves) + " matchings changed, " +
                 std::to_string(sing.smoothedFaces) + " faces re-smoothed");
  const field::ChartLayout layout =
      timer.run("cut", [&] { return field::buildCutGraph(mesh, conn, features, sing, opt.cut); });
  // The layout's self-check runs beside the relaxed stage (whose first part is serial); its
  // verdict is read before the relaxed map is used, and before any error of that stage.
  std::future<std::vector<std::string>> layoutCheck = std::async(
      std::launch::async, [&] { return field::checkChartLayout(mesh, conn, sing, layout); });
  auto requireConsistentLayout = [&] {
    const std::vector<std::string> problems =
        timer.run("check-cut", [&] { return layoutCheck.get(); });
    if (!problems.empty())
      throw Error(ErrorCode::Internal, "chart layout inconsistent: " + problems.front());
  };
  st.cones = static_cast<Index>(sing.cones.size());
  st.featureVertices = static_cast<Index>(sing.featureVertices.size());
  st.featureEdges = static_cast<Index>(features.edges.size());
  st.sharpEdges = features.sharpEdges;

  // ---- stage 3: relaxed map ----
  param::RelaxedOptions ro = opt.relaxed;
  ro.sizing = opt.sizing;
  const double area = surfaceArea(mesh);
  if (opt.targetQuads > 0)
    ro.sizing.edgeLength = std::sqrt(area / opt.targetQuads), ro.sizing.vertexSizing.clear();
  ro.energy.alpha = opt.alpha;
  ro.orientationConstraints = true;
  // The sharp lines conflicted too often to be creases (scan noise): they would be released
  // from the map, but their vertices would still be integer points of the search. The run
  // without sharp edges is what remains (remesh() catches this); botijo edge-rel 0.05 spent
  // 98 s in such a search, and 4.1 s in the relaxed solve that is now skipped.
  const bool noiseStops = skipsNoisySharpEdges(opt);
  ro.stopWhenSharpLinesReleased = noiseStops;
  const param::RelaxedMap relaxed = timer.run("relaxed", [&] {
    try {
      return param::computeRelaxedMap(mesh, conn, features, cross, sing, layout, ro);
    } catch (...) {
      requireConsistentLayout();
      throw;
    }
  });
  requireConsistentLayout();
  shared.reference.start();  // beside decimation and the search
  if (relaxed.problem.sharpLinesReleased && noiseStops) throw NoisySharpEdges();
  if (relaxed.status != solver::QpStatus::Optimal || !relaxed.flips.faces.empty())
    throw Error(ErrorCode::SolverFailure, std::string("relaxed map: ") +
                                              solver::toString(relaxed.status) + ", " +
                                              std::to_string(relaxed.flips.faces.size()) +
                                              " flipped triangles: " + relaxed.message);
  st.relaxedFlipsUnconstrained = relaxed.flippedUnconstrained;
  st.relaxedOrientationRows = static_cast<Index>(relaxed.orientationRows.size());
  if (!relaxed.problem.faceEdgeLength.empty()) {
    double mean = 0;
    for (double h : relaxed.problem.faceEdgeLength) mean += h;
    st.requestedEdgeLength = mean / relaxed.problem.faceEdgeLength.size();
    st.requestedQuads = area / (st.requestedEdgeLength * st.requestedEdgeLength);
  }

  // ---- stage 4: decimation ----
  const decimate::DecimatedMap minus = timer.run(
      "decimate", [&] { return decimate::decimate(relaxed, conn, features, sing, opt.decimate); });
  st.decimatedVertices = minus.numVertices(), st.decimatedFaces = minus.numFaces();
  st.integerCriticalSplits = minus.stats.integerCriticalSplits;
  if (minus.stats.flippedOrDegenerate != 0)
    throw Error(ErrorCode::Internal, "decimation produced " +
                                         std::to_string(minus.stats.flippedOrDegenerate) +
                                         " flipped triangles");

  std::vector<decimate::E3FaceTerm> e3;
  const bool useE3 =
      opt.energy == RemeshOptions::Energy::E3 ||
      (opt.energy == RemeshOptions::Energy::Auto && !opt.sizing.vertexSizing.empty());
  if (useE3) {
    e3 = timer.run("overlay", [&] {
      const decimate::OverlayPieces pieces = decimate::buildOverlayPieces(minus);
      const decimate::E3Sizing sizing =
          decimate::buildE3Sizing(minus, relaxed.problem.energy, relaxed.problem.faceEdgeLength);
      return decimate::e3FaceTerms(minus, pieces, sizing, opt.alpha);
    });
  }
  st.energy = useE3 ? "E3" : "E4";

  // ---- stage 5: separators ----
  // When the singular vertices are far denser than the requested grid (more close pairs than
  // a separated configuration can have), the whole search starts at the scale the separator
  // stage names: no valid map exists near the requested size anyway.
  double startScale = opt.miqp.problem.scale;
  miqp::SeparatorStage sep;
  miqp::GridProblemOptions sepProblem = opt.miqp.problem;
  sepProblem.alpha = opt.alpha;
  if (useE3) sepProblem.e3 = &e3;
  miqp::SeparatorStageOptions so;
  so.search = opt.separatorSearch;
  so.maxRounds = opt.maxSeparatorRounds;
  so.maxPairsPerSingular = opt.maxSeparatorPairsPerSingular;
  so.maxPairs = opt.maxSeparatorPairs;
  so.diagonalThreshold = opt.diagonalSeparators;
  auto separatorsAtScale = [&](double scale, const miqp::SeparatorStageOptions& o) {
    miqp::GridProblemOptions po = sepProblem;
    po.scale = scale;
    return miqp::computeSeparators(minus, miqp::buildGridProblem(minus, po), o, opt.miqp.qp);
  };
  if (opt.separators) {
    sep = timer.run("separators", [&] {
      so.log = opt.miqp.log;
      for (;;) {
        miqp::SeparatorStage s = separatorsAtScale(startScale, so);
        if (s.scale <= 1) return s;
        startScale *= s.scale;
        if (aboveLimit(startScale)) return s;  // over the limit: stopped below
      }
    });
    so.log = nullptr;
  }
  st.separators = static_cast<Index>(sep.rows.size());
  st.separatorRounds = sep.rounds;
  st.separatorStartScale = startScale;
  if (aboveLimit(startScale)) {
    st.scaleLimitReached = true;
    out.message = "the singular vertices need a grid " + std::to_string(startScale) +
                  "x finer than asked, above the limit " + std::to_string(maxScale);
    return out;
  }

  // ---- stages 6-9, at a larger scale again while the quads fold on the surface ----
  // The map is valid by construction, but a coarse quad's straight edges can cut a curved
  // surface or boundary badly enough to fold it (scaled Jacobian <= 0) or turn it against
  // the surface; a finer grid follows the surface more closely, so the attempt is repeated
  // with sqrt 2 times the density until the quad mesh verifies.
  miqp::MiqpOptions mo = opt.miqp;
  mo.maxScale = maxScale;
  mo.problem.scale = startScale;
  mo.problem.alpha = opt.alpha;
  if (useE3) mo.problem.e3 = &e3;
  // Rows of the search: the separators of the starting scale, then grid loop rows.
  std::vector<solver::LinearRow> loopRows;
  auto searchRows = [&](const std::vector<solver::LinearRow>& loops) {
    std::vector<solver::LinearRow> r = sep.rows;
    r.insert(r.end(), loops.begin(), loops.end());
    return r;
  };
  // Each larger scale's own separators, for a search that finds no valid map, or a stretched
  // one, with those of the starting scale (miqp::MiqpOptions::separatorsAt): found once per
  // scale.
  // (Called by one search at a time: the attempt's, or the one ahead of it.)
  std::map<long, std::optional<std::vector<solver::LinearRow>>> sepAt;
  auto ownSeparators = [&](double scale) -> const std::vector<solver::LinearRow>* {
    const long key = std::lround(4 * std::log2(scale / startScale));
    if (key <= 0) return nullptr;
    auto it = sepAt.find(key);
    if (it == sepAt.end()) {
      miqp::SeparatorStage s = separatorsAtScale(scale, so);
      std::optional<std::vector<solver::LinearRow>> rows;
      if (s.scale <= 1) rows = std::move(s.rows);  // (else too many close pairs there too)
      it = sepAt.emplace(key, std::move(rows)).first;
    }
    return it->second ? &*it->second : nullptr;
  };
  // Only for the ladder of the first scale: every map that such rows made coarser in the
  // sweep came from it, and after folds on the surface one made botijo edge-rel 0.2 try a
  // scale more (a map at 2.83 that flipped a quad again; 6 -> 8 s, the same 444 quads).
  const bool perScale = opt.separators && opt.separatorsPerScale &&
                        minus.numVertices() <= opt.maxSeparatorsPerScaleVertices;
  std::set<std::string> loopKeys;
  int loopRounds = 0;
  int loopGeneration = 0;                   // how often loopRows was cleared (SearchAhead::Key)
  bool afterLoopRows = false;               // this attempt is the search again with new loop rows
  std::optional<RemeshResult> sheetResult;  // valid through sheets, while longer loops are tried
  // Destroyed before everything its search uses (declared after it).
  SearchAhead ahead;
  // The search's options at `scale` with these grid loop rows (a copy: the search ahead runs
  // while the attempt before it adds to them).
  auto optionsAt = [&](double scale, std::vector<solver::LinearRow> loops) {
    miqp::MiqpOptions o = mo;
    o.problem.scale = scale;
    o.separatorsAt = nullptr;
    if (perScale && scale == startScale)
      o.separatorsAt = [&ownSeparators, loops = std::move(loops)](
                           double s) -> std::optional<std::vector<solver::LinearRow>> {
        const std::vector<solver::LinearRow>* own = ownSeparators(s);
        if (!own) return std::nullopt;
        std::vector<solver::LinearRow> rows = *own;
        rows.insert(rows.end(), loops.begin(), loops.end());
        return rows;
      };
    return o;
  };
  for (int attempt = 0; attempt <= opt.maxRefinementAttempts + loopRounds; ++attempt) {
    const SearchAhead::Key key{mo.problem.scale, loopGeneration, loopRows.size()};
    if (ahead.has(key)) {
      if (opt.miqp.log) opt.miqp.log("the search of this attempt ran during the last one's checks");
      out.integer = timer.run("miqp", [&] { return ahead.take(opt.miqp.log); });
      ++st.searchesAheadTaken;
    } else {
      ahead.drop();
      out.integer = timer.run("miqp", [&] {
        return miqp::solveIntegerGridMap(minus, searchRows(loopRows),
                                         optionsAt(mo.problem.scale, loopRows));
      });
    }
    if (!out.integer.valid) {
      out.message = "no valid integer-grid map: " + out.integer.message;
      st.scaleLimitReached = out.integer.stats.scaleLimitReached;
      return out;
    }
    st.scale = out.integer.problem.scale;
    st.attempts = attempt + 1;

    // ---- stage 7: M_int, refined (paper Sec. 3.4) unless that fails ----
    out.integerMap.mesh = minus.mesh.mesh;
    out.integerMap.uv = out.integer.cornerUV;
    refine::RefinedMap refined;
    if (opt.refine) {
      refine::RefineOptions ro2 = opt.refineOptions;
      ro2.alpha = opt.alpha;
      ro2.qp = mo.qp;
      refined = timer.run("refine", [&] { return refine::refineMap(minus, out.integer, ro2); });
      st.refineLevels = refined.ok ? refined.levels : 0;
      if (refined.ok) out.integerMap = refined.map;
    }
    // a point of the map's triangulation -> a point of M_-
    auto toMinus = [&](const extract::SurfacePoint& p) {
      if (!refined.ok) return p;
      const auto& b = refined.parentBary[p.face];
      return extract::SurfacePoint{refined.parentFace[p.face],
                                   p.bary[0] * b[0] + p.bary[1] * b[1] + p.bary[2] * b[2]};
    };

    // ---- stage 8: extraction, vertices on the input surface ----
    extract::ExtractResult ex =
        timer.run("extract", [&] { return extract::extractQuadMesh(out.integerMap, opt.extract); });
    out.extractStats = ex.stats;
    out.quads = std::move(ex.quads);
    // More quads than the run may return (a retry that can only replace a result of half as
    // many, RemeshOptions::replacementQuadBudget): its finer grids would have more still. (A
    // poor map can have many more quads than its scale asks for: rolling_stage --layout's
    // finer-target retry, 31798 quads for a budget of 3624, 1.7 s of untangling.)
    if (static_cast<double>(out.quads.numFaces()) > opt.miqp.maxQuads) {
      out.valid = false;
      out.message = std::to_string(out.quads.numFaces()) + " quads, more than the budget of " +
                    std::to_string(static_cast<long>(opt.miqp.maxQuads));
      if (opt.miqp.log) opt.miqp.log("attempt " + std::to_string(attempt + 1) + ": " + out.message);
      break;
    }
    st.placementWalkFailures = 0;
    timer.run("place", [&] {
      for (Index v = 0; v < out.quads.numVertices(); ++v) {
        const extract::SurfacePoint p = toMinus(ex.vertexLocation[v]);
        decimate::RelaxedPoint q = decimate::locateOnInput(minus, p.face, p.bary);
        // A point on an edge of M_- that is also on the boundary of the domain can make the
        // floating-point walk leave the domain; the same point moved 1e-9 towards the inside
        // of its triangle is found.
        for (double eps = 1e-9; !q.ok && eps <= 1e-5; eps *= 100) {
          const Vec3 inner = (1 - eps) * p.bary + Vec3::Constant(eps / 3);
          const decimate::RelaxedPoint retry = decimate::locateOnInput(minus, p.face, inner);
          if (retry.ok) q = retry;
        }
        if (!q.ok) ++st.placementWalkFailures;
        // The point's input triangle and barycentric coordinates on `surface` (clamped into the
        // last triangle of the walk when it failed); on the input itself this is q.position.
        const auto& t = surface.faces[q.face];
        out.quads.positions[v] = q.bary[0] * surface.positions[t[0]] +
                                 q.bary[1] * surface.positions[t[1]] +
                                 q.bary[2] * surface.positions[t[2]];
      }
      return 0;
    });

    // Grid lines closing after 2 units around a handle (two edges between the same two grid
    // points): the rows not asked for yet that make each such loop at least 3 units long
    // (applied below).
    std::vector<std::pair<std::string, solver::LinearRow>> newLoops;
    if (loopRounds < opt.maxGridLoopRounds && !refined.ok) {
      std::set<std::string> keys;  // of newLoops
      for (const extract::GridLoop& loop : ex.doubledEdgeLoops) {
        std::string k;
        std::optional<solver::LinearRow> row =
            miqp::gridLoopRow(out.integer.problem, out.integer.x, 3 * loop.face, loop.crossed,
                              opt.minGridLoopUnits, &k);
        if (row && !loopKeys.count(k) && keys.insert(k).second)
          newLoops.emplace_back(std::move(k), std::move(*row));
      }
    }
    // The next attempt as it follows if this one fails (below): the same scale with the new
    // loop rows, or else the next scale. Its search runs while this attempt is checked.
    std::function<void()> startAhead;  // not started yet: during the untangling
    if (opt.searchAhead && out.integer.stats.seconds <= opt.searchAheadMaxSeconds) {
      std::vector<solver::LinearRow> rows = loopRows;
      for (const auto& kr : newLoops) rows.push_back(kr.second);
      const bool moreLoops = !newLoops.empty();
      const double next =
          moreLoops ? out.integer.problem.scale : out.integer.problem.scale * std::sqrt(2.0);
      if (!moreLoops && afterLoopRows) rows.clear();  // (as below after a failed attempt)
      const bool another =
          moreLoops ||
          (attempt + 1 <= opt.maxRefinementAttempts + loopRounds && !aboveLimit(next) &&
           static_cast<double>(out.quads.numFaces()) * 2 <= opt.miqp.maxQuads);
      if (another) {
        const SearchAhead::Key k{next, loopGeneration + (!moreLoops && afterLoopRows), rows.size()};
        startAhead = [&, k, next, all = searchRows(rows), loops = rows]() mutable {
          ahead.start(k, minus, std::move(all), optionsAt(next, std::move(loops)));
          ++st.searchesAhead;
        };
        if (moreLoops || opt.searchAheadAfterSweeps <= 0) std::exchange(startAhead, nullptr)();
      }
    }

    if (opt.inspectionSurface && opt.inspectionSmoothing > 0)
      timer.run("smooth", [&] {
        smoothOnSurface(out.quads, shared.reference.get(), opt.inspectionSmoothing);
        return 0;
      });
    if (opt.untangle) {
      UntangleOptions uo;
      if (startAhead)
        uo.afterSweep = [&](int sweeps, Index folded) {
          if (startAhead && sweeps >= opt.searchAheadAfterSweeps && folded > 0)
            std::exchange(startAhead, nullptr)();
        };
      const UntangleResult u = timer.run(
          "untangle", [&] { return untangleFoldedQuads(out.quads, shared.reference.get(), uo); });
      st.foldedBeforeUntangling = u.foldedBefore;
      if (opt.miqp.log && u.foldedBefore)
        opt.miqp.log("untangle: " + std::to_string(u.foldedBefore) +
                     " folded or flipped quads -> " + std::to_string(u.foldedAfter) + " (" +
                     std::to_string(u.moves) + " moves)");
    }

    // ---- stage 9: verification ----
    out.mapCheck = timer.run("check-map", [&] { return verify::checkMap(out.integerMap); });
    verify::QuadCheckOptions qo = quadCheckOptions(opt);
    // Only the result remesh() returns is measured (measureDistances at its end).
    qo.distances = verify::QuadCheckOptions::Distances::Skip;
    out.quadCheck = timer.run("check-quads", [&] {
      return verify::checkQuadMesh(out.quads, shared.reference.get(), qo);
    });
    UntangleOptions uo;
    uo.alsoWithoutFolds = true;
    if (opt.untangle && opt.improvePoorQuads && out.mapCheck.valid && out.quadCheck.valid &&
        ex.stats.complete() && out.quadCheck.sjMin < uo.targetQuality) {
      PolyMesh moved = out.quads;
      const UntangleResult u = timer.run(
          "improve", [&] { return untangleFoldedQuads(moved, shared.reference.get(), uo); });
      verify::QuadCheckReport again = timer.run(
          "check-quads", [&] { return verify::checkQuadMesh(moved, shared.reference.get(), qo); });
      const bool kept = again.valid && again.sjMin > out.quadCheck.sjMin;
      if (opt.miqp.log)
        opt.miqp.log("improve: " + std::to_string(u.badBefore) + " quads below " +
                     std::to_string(uo.targetQuality) + " -> " + std::to_string(u.badAfter) + " (" +
                     std::to_string(u.moves) + " moves), scaled Jacobian min " +
                     std::to_string(out.quadCheck.sjMin) + " -> " + std::to_string(again.sjMin) +
                     (kept ? "" : ", not kept"));
      if (kept) {
        out.quads = std::move(moved);
        out.quadCheck = std::move(again);
      }
    }
    st.achievedEdgeLength = meanEdgeLength(out.quads);
    out.valid = out.mapCheck.valid && out.quadCheck.valid && ex.stats.complete();
    out.message.clear();
    if (!out.mapCheck.valid) out.message += "integer-grid map invalid; ";
    if (ex.stats.unclosedFaces)
      out.message += std::to_string(ex.stats.unclosedFaces) + " unclosed faces; ";
    // Closed faces on an edge used twice in one direction or by more than two quads: at folds
    // of the map, or where a valid map's grid is only a unit or two around a handle, so that
    // an iso-line closes after two edges (fertility edge-rel 0.05 at scale 1). Extraction drops
    // them, and the topology check then fails too.
    if (ex.stats.nonManifoldQuads)
      out.message += std::to_string(ex.stats.nonManifoldQuads) +
                     " quads dropped as non-manifold (folds, or a grid too coarse around a handle)"
                     "; ";
    for (const std::string& r : out.quadCheck.reasons) out.message += r + "; ";
    if (opt.miqp.log && ex.stats.doubledEdgePairs)
      opt.miqp.log("extract: " + std::to_string(ex.stats.doubledEdgePairs) +
                   " grid point pairs joined by two edges; " +
                   (ex.stats.sheetQuads
                        ? std::to_string(ex.stats.sheetQuads) + " quads added by sheets"
                        : std::string("no sheet could split them")));
    if (opt.miqp.log)
      opt.miqp.log("attempt " + std::to_string(attempt + 1) + " at scale " +
                   std::to_string(st.scale) + ": " + std::to_string(out.quads.numFaces()) +
                   " quads, " + std::to_string(st.foldedBeforeUntangling) +
                   " folded before untangling; " + (out.valid ? "valid" : out.message));
    // The first attempt that failed only by folded or flipped quads: where they are, for a
    // run with the target refined there (remesh()).
    if (!out.valid && st.foldedAt.empty() && out.mapCheck.valid && ex.stats.complete() &&
        out.quadCheck.topologyMatches && !out.quadCheck.badQuads.empty() &&
        out.quadCheck.reasons.size() == static_cast<size_t>((out.quadCheck.foldedQuads > 0) +
                                                            (out.quadCheck.flippedQuads > 0))) {
      for (Index f : out.quadCheck.badQuads) {
        Vec3 c = Vec3::Zero();
        for (Index i = 0; i < out.quads.degree(f); ++i)
          c += out.quads.positions[out.quads.face(f)[i]] / out.quads.degree(f);
        st.foldedAt.push_back(c);
      }
      st.foldedAtScale = st.scale;
    }
    if (!out.mapCheck.valid) break;
    // Grid loops closing after 2 units: the same scale again with each such loop at least 3
    // units long. A result valid only through extraction's sheets (extract/double_edges.h) is
    // kept in case that fails.
    Index added = 0;
    if (loopRounds < opt.maxGridLoopRounds && !refined.ok && !ex.doubledEdgeLoops.empty()) {
      for (auto& [k, row] : newLoops) loopKeys.insert(k), loopRows.push_back(std::move(row));
      added = static_cast<Index>(newLoops.size());
      st.gridLoopRows += added;
      if (opt.miqp.log)
        opt.miqp.log("grid loops: " + std::to_string(ex.doubledEdgeLoops.size()) + " of " +
                     std::to_string(ex.stats.doubledEdgePairs) + " doubled pairs traced, " +
                     std::to_string(added) + " new rows of at least " +
                     std::to_string(int(opt.minGridLoopUnits)) + " units");
    }
    const bool throughSheets = out.valid && ex.stats.sheetQuads > 0;
    if (throughSheets && (!sheetResult || out.quads.numFaces() < sheetResult->quads.numFaces())) {
      sheetResult = out;
      sheetResult->integer.problem = {};
    }
    if (added > 0) {
      ++loopRounds;
      mo.problem.scale = out.integer.problem.scale;
      afterLoopRows = true;
      continue;
    }
    // Lengthened loops that left the map invalid at this scale: the finer grid starts from the
    // separators alone (its own short loops, if any, are found there again). With the rows kept,
    // botijo edge-rel 0.2 found a map at 2.83 that folded, one attempt more than without.
    if (afterLoopRows && !out.valid) {
      loopRows.clear();
      loopKeys.clear();
      ++loopGeneration;
    }
    afterLoopRows = false;
    // Sheets along long chords add many stretched quads: a finer grid may give fewer.
    if (out.valid &&
        (!throughSheets || ex.stats.sheetQuads <= opt.maxSheetQuadFraction *
                                                      (out.quads.numFaces() - ex.stats.sheetQuads)))
      break;
    if (static_cast<double>(out.quads.numFaces()) * 2 > opt.miqp.maxQuads)
      break;  // refining would exceed the quad budget
    mo.problem.scale = out.integer.problem.scale * std::sqrt(2.0);
    if (aboveLimit(mo.problem.scale)) {
      st.scaleLimitReached = true;
      break;
    }
  }
  ahead.drop();  // a search for an attempt that does not follow
  if (sheetResult && (!out.valid || sheetResult->quads.numFaces() < out.quads.numFaces())) {
    // The result with sheets, with the stage times and counts of the whole run.
    RemeshStats now = std::move(st);
    out = std::move(*sheetResult);
    st.stageSeconds = std::move(now.stageSeconds);
    st.attempts = now.attempts, st.gridLoopRows = now.gridLoopRows;
    st.searchesAhead = now.searchesAhead, st.searchesAheadTaken = now.searchesAheadTaken;
    st.foldedAt = std::move(now.foldedAt), st.foldedAtScale = now.foldedAtScale;
    st.scaleLimitReached = false;
    if (opt.miqp.log)
      opt.miqp.log("the result with sheets at scale " + std::to_string(st.scale) + " is kept (" +
                   std::to_string(out.quads.numFaces()) + " quads)");
  }
  out.integer.problem = {};  // large, not needed by callers
  return out;
}

// Whether the detected sharp edges are in pieces too short to be creases
// (RemeshOptions::noisySharpFragmentation). User feature edges are left out: their open
// polylines are meant, not noise.
// The face frames it computes are left in `geometry` for the first run's stages 1-2 (igea:
// 0.09 s).
bool brokenSharpEdges(const TriMesh& mesh, const Connectivity& conn, const RemeshOptions& opt,
                      std::unique_ptr<field::FieldGeometry>& geometry) {
  const auto t0 = std::chrono::steady_clock::now();
  geometry = std::make_unique<field::FieldGeometry>(field::computeFieldGeometry(mesh, conn));
  const field::FieldGeometry& geo = *geometry;  // for both
  const field::FeatureGraph kept = field::detectFeatures(mesh, conn, geo, opt.features);
  bool noise = false;
  if (kept.sharpEdges > 0) {  // (otherwise the runs with and without them are the same)
    // Measured on all of them: the short pieces the detection drops are the noise's signature.
    field::FeatureOptions every = opt.features;
    every.minSharpComponentEdges = 1;
    const field::FeatureGraph g = opt.features.minSharpComponentEdges <= 1
                                      ? kept
                                      : field::detectFeatures(mesh, conn, geo, every);
    const double pieces = field::sharpFragmentation(g);
    noise = pieces > opt.noisySharpFragmentation;
    char text[200];
    std::snprintf(text, sizeof text,
                  "%lld sharp edges detected (%lld kept), %.3f chain ends per sharp edge%s",
                  static_cast<long long>(g.sharpEdges), static_cast<long long>(kept.sharpEdges),
                  pieces, noise ? ": scan noise, the run without them goes first" : "");
    if (opt.miqp.log) opt.miqp.log(text);
  }
  if (opt.onStage)
    opt.onStage("sharp-noise",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return noise;
}

// The runs with and without the detected sharp edges, at the sizing of `opt`.
RemeshResult remeshRuns(const TriMesh& mesh, const Connectivity& conn, SharedAcrossRuns& shared,
                        const RemeshOptions& opt) {
  std::string first;
  RemeshResult withFeatures;
  // The sharp edges are scan noise: predicted from their pieces, or the first run stopped at
  // the relaxed stage's test (skipNoisySharpEdges).
  std::unique_ptr<field::FieldGeometry> geometry;  // for the first run, if computed here
  bool noisy = skipsNoisySharpEdges(opt) && brokenSharpEdges(mesh, conn, opt, geometry);
  const double sharpLimit = mayDropSharpEdges(opt)
                                ? opt.maxScaleWithFeatures * opt.miqp.problem.scale
                                : std::numeric_limits<double>::infinity();
  if (!noisy) {
    try {
      withFeatures = remeshOnce(mesh, conn, shared, geometry, opt, sharpLimit);
      RemeshResult& r = withFeatures;
      // Valid, but only on a grid far finer than asked, or with far more quads than asked (the
      // feature corners left no rounding at the requested size, or only a stretched one): the
      // run without sharp edges is tried too, and the coarser of the two valid results is
      // returned (fandisk edge-rel 0.1: 2012 quads with them at scale 4, 112 without).
      const double s = opt.maxScaleWithFeatures;
      const bool farTooFine =
          r.valid && (r.stats.scale > s || (r.stats.requestedQuads > 0 &&
                                            r.quads.numFaces() > s * s * r.stats.requestedQuads));
      if ((r.valid && !farTooFine) || !mayDropSharpEdges(opt) ||
          r.stats.sharpEdges == 0)  // without detection the run would be the same
        return r;
      first =
          r.valid ? "valid only on a " + std::to_string(r.stats.scale) + "x finer grid" : r.message;
    } catch (const Error& e) {
      // Unsupported: a cone of valence <= 0 enclosed by sharp edges (field/singularities.h).
      if (!mayDropSharpEdges(opt) ||
          (e.code() != ErrorCode::SolverFailure && e.code() != ErrorCode::Unsupported))
        throw;
      first = e.what();
      noisy = dynamic_cast<const NoisySharpEdges*>(&e) != nullptr;
    }
  }
  // Sharp edges the map could not keep on iso-lines leave quads folded across the crease, and
  // feature corners closer than a grid unit leave no valid rounding: without the detected
  // sharp edges (boundaries and user features stay) the same size often verifies.
  RemeshOptions o = opt;
  o.features.detectSharpEdges = false;
  // After a valid result with them, this run counts only with fewer quads (below).
  if (withFeatures.valid)
    o.miqp.maxQuads =
        std::min(o.miqp.maxQuads, opt.replacementQuadBudget * withFeatures.quads.numFaces());
  RemeshResult r;
  std::string without;
  try {
    r = remeshOnce(mesh, conn, shared, geometry, o);
    without = r.valid ? "" : r.message;
  } catch (const Error& e) {
    if (withFeatures.valid) return withFeatures;
    if (!noisy && !withFeatures.stats.scaleLimitReached) throw;
    without = e.what();
  }
  // The result of a run with sharp edges after the run without them failed.
  auto afterAll = [&](RemeshResult k) {
    if (!k.valid && !k.message.empty())
      k.message += " (also without sharp features: " + without + ")";
    return k;
  };
  // The run with sharp edges after all; if it throws, the failed run without them is the
  // result (or, if that one threw too, the error names both).
  auto withSharpAfterAll = [&](const RemeshOptions& with) {
    RemeshResult k;
    try {
      k = remeshOnce(mesh, conn, shared, geometry, with);
    } catch (const Error& e) {
      if (r.message.empty())  // the run without them threw too
        throw Error(e.code(),
                    std::string(e.what()) + " (also without sharp features: " + without + ")");
      r.message += " (with sharp features: " + std::string(e.what()) + ")";
      r.stats.sharpFeaturesDropped = true;
      return r;
    }
    return afterAll(std::move(k));
  };
  // Without the sharp edges no valid map either: with them past the limit after all.
  if (!noisy && !r.valid && withFeatures.stats.scaleLimitReached) return withSharpAfterAll(opt);
  if (noisy && !r.valid) {
    // Without the noisy sharp edges no valid map was found: with them after all (plane_holes
    // edge-rel 0.05 was valid only so in session 7). Predicted noise has not even tried their
    // field: a cone enclosed by sharp edges (Unsupported) is caught like any failure.
    RemeshOptions keep = opt;
    keep.skipNoisySharpEdges = false;
    return withSharpAfterAll(keep);
  }
  if (withFeatures.valid && (!r.valid || r.quads.numFaces() >= withFeatures.quads.numFaces()))
    return withFeatures;
  r.stats.sharpFeaturesDropped = true;
  r.message = r.valid ? "" : r.message + " (also with sharp features: " + first + ")";
  return r;
}

}  // namespace

RemeshResult remesh(const TriMesh& mesh, const RemeshOptions& opt) {
  if (const TriMesh* s = opt.inspectionSurface;
      s && (s->positions.size() != mesh.positions.size() || s->faces != mesh.faces))
    throw Error(ErrorCode::Mismatch,
                "inspection surface: " + std::to_string(s->numVertices()) + " vertices, " +
                    std::to_string(s->numFaces()) + " faces, not the input's connectivity (" +
                    std::to_string(mesh.numVertices()) + " vertices, " +
                    std::to_string(mesh.numFaces()) + " faces, the same face list)");
  const Connectivity conn(mesh);  // of the input, for every run
  SharedAcrossRuns shared(opt.inspectionSurface ? *opt.inspectionSurface : mesh);
  // Holes smaller or closer than the requested size need a grid that resolves them. With one
  // edge length the whole surface gets the grid of the narrowest gap wherever the map cannot
  // stretch to fit them (plane_holes, 27 oval windows among 182 cones: 21759-27793 quads in
  // 9-24 s at every edge-rel from 0.01 to 0.2), so the target is refined around the holes only
  // (param/local_sizing.h). If that run fails, the uniform size follows. A per-vertex sizing of
  // the caller is taken as it is.
  // The runs at another per-vertex target (a targetQuads would override it).
  auto runWithSizing = [&](std::vector<double> sizing,
                           double maxQuads = std::numeric_limits<double>::infinity()) {
    RemeshOptions sized = opt;
    sized.sizing.vertexSizing = std::move(sizing);
    sized.targetQuads = 0;
    sized.miqp.maxQuads = std::min(sized.miqp.maxQuads, maxQuads);
    return remeshRuns(mesh, conn, shared, sized);
  };
  // A further try at another target replaces the valid result `r` only when valid with fewer
  // quads (so its ladder stops short of far more); if it throws, the first valid result stands.
  auto fewerQuadsWith = [&](std::vector<double> sizing,
                            const RemeshResult& r) -> std::optional<RemeshResult> {
    try {
      RemeshResult a =
          runWithSizing(std::move(sizing), opt.replacementQuadBudget * r.quads.numFaces());
      if (a.valid && a.quads.numFaces() < r.quads.numFaces()) return a;
    } catch (const Error&) {
    }
    return std::nullopt;
  };
  param::LocalSizing local;
  const double uniform = uniformEdgeLength(mesh, opt);
  if (opt.sizing.vertexSizing.empty())
    local = param::boundaryLoopSizing(mesh, conn, uniform, opt.localSizing);
  const bool tryLocal = !local.vertexSizing.empty();
  bool keptLocal = false;
  RemeshResult r;
  if (tryLocal) {
    if (opt.miqp.log)
      opt.miqp.log(
          "holes too small or too close for the size: the target is refined around "
          "them, down to " +
          std::to_string(local.minEdgeLength) + " at " + std::to_string(local.refinedVertices) +
          " vertices");
    std::string failed;
    try {
      r = runWithSizing(local.vertexSizing);
      keptLocal = r.valid;
      failed = r.message;
    } catch (const Error& e) {
      failed = e.what();
    }
    if (!keptLocal) {
      if (opt.miqp.log)
        opt.miqp.log("with the target refined around the holes: " + failed +
                     "; the uniform size follows");
      const std::string also = " (also with the target refined around the holes: " + failed + ")";
      try {
        r = remeshRuns(mesh, conn, shared, opt);
      } catch (const Error& e) {
        throw Error(e.code(), e.what() + also);
      }
      if (!r.valid) r.message += also;
    }
  } else {
    r = remeshRuns(mesh, conn, shared, opt);
  }
  // Valid only on a grid s times finer than the refined target: the ladder made the grid
  // finer everywhere, also around the holes that the target had already resolved. Once more
  // with the uniform part of the target s times finer and the holes' part as it was; the
  // result with fewer quads is kept (plane_holes edge-rel 0.2: 4770 quads at scale 4 ->
  // 1579, `--layout` 7845 at 5.66 -> 3044; at scale 2 (0.025, 0.05) the retry had more).
  double base = uniform;
  const double s = r.stats.scale;
  if (keptLocal && s > opt.localSizingRetryAboveScale) {
    param::LocalSizing again = param::boundaryLoopSizing(mesh, conn, uniform / s, opt.localSizing);
    if (!again.vertexSizing.empty()) {
      if (opt.miqp.log)
        opt.miqp.log("valid at scale " + std::to_string(s) +
                     " of the refined target: again with its uniform part " + std::to_string(s) +
                     "x finer and the holes' part as it was");
      if (std::optional<RemeshResult> a = fewerQuadsWith(again.vertexSizing, r)) {
        r = std::move(*a);
        local = std::move(again);
        base = uniform / s;
      }
    }
  }
  // A few quads folded or flipped at some scale, and the attempts after it went to a grid at
  // least twice as fine everywhere: once more with the target refined around those quads only.
  bool foldRefined = false;
  // (Not on an inspection surface: the quads are placed on other positions than the input's.)
  if (opt.refineAroundFolds && !opt.inspectionSurface && r.valid && !r.stats.foldedAt.empty() &&
      static_cast<Index>(r.stats.foldedAt.size()) <= opt.foldRefinementMaxQuads &&
      r.stats.scale >= opt.foldRefinementMinClimb * r.stats.foldedAtScale * (1 - 1e-9)) {
    // The target of the run that gave r, per vertex (`local` is the retry's after a retry).
    const std::vector<double> target = !opt.sizing.vertexSizing.empty() ? opt.sizing.vertexSizing
                                       : keptLocal
                                           ? local.vertexSizing
                                           : std::vector<double>(mesh.numVertices(), uniform);
    if (target.size() == static_cast<size_t>(mesh.numVertices())) {
      std::vector<double> refinedTarget = target;
      for (const Vec3& p : r.stats.foldedAt) {
        Index nearest = 0;
        for (Index v = 1; v < mesh.numVertices(); ++v)
          if ((mesh.positions[v] - p).squaredNorm() < (mesh.positions[nearest] - p).squaredNorm())
            nearest = v;
        const double there = target[nearest] / (2 * r.stats.foldedAtScale);
        for (Index v = 0; v < mesh.numVertices(); ++v)
          refinedTarget[v] = std::min(
              refinedTarget[v], there + opt.foldRefinementGrowth * (mesh.positions[v] - p).norm());
      }
      if (opt.miqp.log)
        opt.miqp.log(std::to_string(r.stats.foldedAt.size()) + " quads folded at scale " +
                     std::to_string(r.stats.foldedAtScale) + ", valid at " +
                     std::to_string(r.stats.scale) +
                     ": again with the target refined around them only");
      if (std::optional<RemeshResult> a = fewerQuadsWith(std::move(refinedTarget), r)) {
        a->stats.foldedAt = std::move(r.stats.foldedAt);  // the folds it was refined for
        a->stats.foldedAtScale = r.stats.foldedAtScale;
        r = std::move(*a);
        foldRefined = true;
      }
    }
  }
  r.stats.foldRefined = foldRefined;
  // Valid only on a grid s times finer than the uniform target: once more with the target
  // sqrt(s) times finer (RemeshOptions::finerTargetAboveScale).
  const double resultScale = r.stats.scale;
  if (r.valid && opt.finerTargetAboveScale > 0 &&
      resultScale >= opt.finerTargetAboveScale * (1 - 1e-9) && !foldRefined && !keptLocal &&
      opt.sizing.vertexSizing.empty()) {
    const double factor = std::sqrt(resultScale);
    if (opt.miqp.log)
      opt.miqp.log("valid at scale " + std::to_string(resultScale) +
                   " of the target: again with the target " + std::to_string(factor) + "x finer");
    RemeshOptions finer = opt;
    // With the sharp edges as in the result only (the other run again is its cost twice:
    // Input_wheel's relaxed stage takes 10 s).
    if (r.stats.sharpFeaturesDropped)
      finer.features.detectSharpEdges = false;
    else
      finer.dropFeaturesOnFailure = false;
    finer.sizing.edgeLength = uniform / factor;
    finer.targetQuads = 0;
    const double keepBelow = opt.finerTargetMaxQuadRatio * r.quads.numFaces();
    finer.miqp.maxQuads = std::min(finer.miqp.maxQuads, opt.replacementQuadBudget * keepBelow);
    Index retryQuads = 0;  // of its valid result
    bool taken = false;
    try {
      RemeshResult a = remeshRuns(mesh, conn, shared, finer);
      if (a.valid) retryQuads = a.quads.numFaces();
      if (a.valid && retryQuads < keepBelow) {
        // Sizes as requested: the run's grid relative to the caller's target.
        a.stats.scale *= factor;
        a.stats.requestedEdgeLength = r.stats.requestedEdgeLength;
        a.stats.requestedQuads = r.stats.requestedQuads;
        a.stats.foldedAt = std::move(r.stats.foldedAt);
        a.stats.foldedAtScale = r.stats.foldedAtScale;
        r = std::move(a);
        taken = true;
      }
    } catch (const Error&) {  // the first valid result stands
    }
    r.stats.finerTargetFactor = factor;
    r.stats.finerTargetQuads = retryQuads;
    r.stats.finerTargetTaken = taken;
  }
  // Stage 9's sampled distances, of the returned result only: they do not enter any verdict,
  // and a ladder that goes on after a valid attempt (grid loops, fold refinement) measured
  // 0.2 s per attempt in vain on botijo.
  if (r.valid && r.quadCheck.hasReference && !r.quadCheck.distancesMeasured) {
    Timer(r.stats, opt).run("distances", [&] {
      verify::measureDistances(r.quads, shared.reference.get(), quadCheckOptions(opt), r.quadCheck);
      return 0;
    });
  }
  r.stats.uniformEdgeLength = opt.sizing.vertexSizing.empty() ? uniform : 0;
  r.stats.localSizingTried = tryLocal;
  r.stats.localSizingVertices = keptLocal ? local.refinedVertices : 0;
  r.stats.localSizingMinEdgeLength = keptLocal ? local.minEdgeLength : 0;
  r.stats.localSizingBaseEdgeLength = keptLocal ? base : 0;
  return r;
}

RemeshOptions frontEndDefaults() {
  RemeshOptions o;
  o.features.minSharpComponentEdges = 8;  // isolated creases are scan noise
  return o;
}

}  // namespace rmiq::remesh
