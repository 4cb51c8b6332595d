// SPDX-License-Identifier: MIT
#include "remesh/report_json.h"

#include "verify/report_json.h"

namespace rmiq::remesh {

nlohmann::json toJson(const RemeshResult& r, const InputSummary& input) {
  const RemeshStats& s = r.stats;
  const miqp::MiqpStats& m = r.integer.stats;
  nlohmann::json j;
  j["input"] = verify::toJson(input);
  j["cones"] = s.cones;
  j["feature_vertices"] = s.featureVertices;
  j["feature_edges"] = s.featureEdges;
  j["sharp_edges"] = s.sharpEdges;
  j["orientation_constraints"] = s.relaxedOrientationRows;
  j["flipped_unconstrained"] = s.relaxedFlipsUnconstrained;
  j["decimated_vertices"] = s.decimatedVertices;
  j["decimated_faces"] = s.decimatedFaces;
  j["integer_critical_splits"] = s.integerCriticalSplits;
  j["separators"] = s.separators;
  j["separator_rounds"] = s.separatorRounds;
  j["separator_start_scale"] = s.separatorStartScale;
  j["miqp"] = {{"integer_vars", m.integerVariables},
               {"nodes", m.nodes},
               {"infeasible_nodes", m.infeasibleNodes},
               {"pruned_nodes", m.prunedNodes},
               {"incumbents", m.incumbents},
               {"objective", r.integer.objective},
               {"bound", r.integer.bound},
               {"gap", r.integer.gap},
               {"root_bound", m.rootBound},
               {"first_incumbent_seconds", m.firstIncumbentSeconds},
               {"stop", m.stop},
               {"own_separator_retries", m.ownSeparatorRetries},
               {"own_separators", m.ownSeparators},
               {"warm_start_relaxations", m.warmStartRelaxations},
               {"warm_started", m.warmStarted},
               {"scale", s.scale},
               {"seconds", m.seconds}};
  j["size"] = {{"requested_edge_length", s.requestedEdgeLength},
               {"achieved_edge_length", s.achievedEdgeLength},
               {"requested_quads", s.requestedQuads},
               {"uniform_edge_length", s.uniformEdgeLength},
               {"local_sizing_tried", s.localSizingTried},
               {"local_sizing_vertices", s.localSizingVertices},
               {"local_sizing_min_edge_length", s.localSizingMinEdgeLength},
               {"local_sizing_base_edge_length", s.localSizingBaseEdgeLength},
               {"finer_target_factor", s.finerTargetFactor},
               {"finer_target_taken", s.finerTargetTaken},
               {"finer_target_quads", s.finerTargetQuads},
               {"achieved_quads", r.quadCheck.quads},
               {"scale", s.scale}};
  if (!r.integerMap.uv.empty()) j["map"] = verify::toJson(r.mapCheck)["map"];
  const auto& q = r.quadCheck;
  j["quad_mesh"] = {{"quads", q.quads},
                    {"irregular_vertices", q.irregularInterior + q.irregularBoundary},
                    {"valid", q.valid},
                    {"hausdorff_rel", q.hausdorffRel},
                    {"mean_distance_rel", q.meanDistanceRel},
                    {"sj_min", q.sjMin},
                    {"sj_mean", q.sjMean},
                    {"folded", q.foldedQuads},
                    {"flipped", q.flippedQuads},
                    {"topology_matches", q.topologyMatches}};
  if (q.hasReference && !q.distancesMeasured)  // an invalid result: its distances were skipped
    j["quad_mesh"]["hausdorff_rel"] = j["quad_mesh"]["mean_distance_rel"] = nullptr;
  j["fold_refined"] = s.foldRefined;
  j["split_cones"] = s.splitCones;
  j["cancelled_dipoles"] = s.cancelledDipoles;
  j["cone_quarter_moves"] = s.coneQuarterMoves;
  j["on_inspection_surface"] = s.onInspectionSurface;
  j["sharp_features_dropped"] = s.sharpFeaturesDropped;
  j["scale_limit_reached"] = s.scaleLimitReached;
  j["energy"] = s.energy;
  j["refine_levels"] = s.refineLevels;
  j["folded_before_untangling"] = s.foldedBeforeUntangling;
  j["extract"] = {{"quads", r.extractStats.quads},
                  {"unclosed_faces", r.extractStats.unclosedFaces},
                  {"placement_walk_failures", s.placementWalkFailures},
                  {"doubled_edge_pairs", r.extractStats.doubledEdgePairs},
                  {"sheet_quads", r.extractStats.sheetQuads},
                  {"grid_loop_rows", s.gridLoopRows},
                  {"attempts", s.attempts},
                  {"searches_ahead", s.searchesAhead},
                  {"searches_ahead_taken", s.searchesAheadTaken}};
  j["valid"] = r.valid;
  if (!r.valid) j["reason"] = r.message;
  return j;
}

}  // namespace rmiq::remesh
