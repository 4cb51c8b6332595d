// SPDX-License-Identifier: MIT
#include "verify/report_json.h"

namespace rmiq::verify {
namespace {

template <class K>
nlohmann::json histogram(const std::map<K, Index>& h) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : h) j[std::to_string(k)] = v;
  return j;
}

nlohmann::json topologyJson(const TopologyStats& t) {
  return {{"edges", t.edges},
          {"boundary_edges", t.boundaryEdges},
          {"non_manifold_edges", t.nonManifoldEdges},
          {"non_manifold_vertices", t.nonManifoldVertices},
          {"inconsistently_oriented_edges", t.inconsistentEdges},
          {"orientable", t.orientable},
          {"boundary_loops", t.boundaryLoops},
          {"components", t.components},
          {"euler_characteristic", t.eulerCharacteristic},
          {"genus", t.genus},
          {"genus_well_defined", t.genusWellDefined}};
}

}  // namespace

nlohmann::json toJson(const QuadCheckReport& r) {
  nlohmann::json j;
  j["mesh"] = {{"vertices", r.vertices},
               {"faces", r.faces},
               {"quads", r.quads},
               {"non_quad_faces", r.nonQuadFaces},
               {"face_degree_histogram", histogram(r.faceDegreeHistogram)},
               {"degenerate_faces", r.degenerateFaces},
               {"unreferenced_vertices", r.unreferencedVertices},
               {"surface_area", r.surfaceArea},
               {"bbox_diag", r.bboxDiagonal}};
  j["topology"] = topologyJson(r.topology);
  j["valence"] = {{"interior_histogram", histogram(r.interiorValence)},
                  {"boundary_histogram", histogram(r.boundaryValence)},
                  {"irregular_interior", r.irregularInterior},
                  {"irregular_boundary", r.irregularBoundary}};
  j["quality"] = {{"sj_min", r.sjMin},
                  {"sj_mean", r.sjMean},
                  {"folded_quads", r.foldedQuads},
                  {"angle_dev_mean_deg", r.angleDevMeanDeg},
                  {"angle_dev_max_deg", r.angleDevMaxDeg},
                  {"edge_length_mean", r.edgeLengthMean},
                  {"edge_length_cv", r.edgeLengthCv}};
  if (r.hasReference)
    j["reference"] = {{"euler_characteristic", r.refEulerCharacteristic},
                      {"genus", r.refGenus},
                      {"boundary_loops", r.refBoundaryLoops},
                      {"components", r.refComponents},
                      {"flipped_quads", r.flippedQuads},
                      {"hausdorff", r.hausdorff},
                      {"hausdorff_rel", r.hausdorffRel},
                      {"mean_rel", r.meanDistanceRel},
                      {"topology_matches", r.topologyMatches},
                      {"topology_mismatch", r.topologyMismatch}};
  if (r.hasReference && !r.distancesMeasured)  // skipped (QuadCheckOptions::distances)
    for (const char* k : {"hausdorff", "hausdorff_rel", "mean_rel"}) j["reference"][k] = nullptr;
  j["verdict"] = {{"valid_quad_mesh", r.valid}, {"reasons", r.reasons}};
  return j;
}

nlohmann::json toJson(const MapCheckReport& r) {
  nlohmann::json j;
  j["mesh"] = {{"triangles", r.triangles},
               {"vertices", r.vertices},
               {"closed", r.closed},
               {"euler_characteristic", r.eulerCharacteristic}};
  j["uv_area"] = {{"flipped_triangles", r.flippedTriangles},
                  {"degenerate_triangles", r.degenerateTriangles},
                  {"flipped_samples", r.flippedSamples},
                  {"degenerate_samples", r.degenerateSamples},
                  {"total_signed_area", r.totalSignedArea}};
  nlohmann::json bad = nlohmann::json::array();
  for (const Seam& s : r.badSeams)
    bad.push_back({{"edge", {s.edgeFrom, s.edgeTo}},
                   {"rotation_quarter_turns", s.rotation},
                   {"translation", {s.translation.x(), s.translation.y()}}});
  j["seams"] = {{"seam_edges", r.seamEdges},
                {"non_90_rotation", r.non90Rotations},
                {"non_integer_translation", r.nonIntegerTranslations},
                {"rotation_histogram", histogram(r.rotationHistogram)},
                {"tolerance", r.tolerance},
                {"bad_samples", bad},
                {"boundary_edges_off_integer_isoline", r.boundaryEdgesOffIsoline}};
  nlohmann::json cones = nlohmann::json::array();
  for (const Cone& c : r.cones)
    cones.push_back({{"vertex", c.vertex}, {"valence", c.quarterTurns}, {"integer", c.integer}});
  j["cones"] = {{"count", r.cones.size()},
                {"non_integer", r.nonIntegerCones},
                {"index_sum_quarters", r.indexSum},
                {"gauss_bonnet_ok", r.gaussBonnetOk},
                {"list", cones}};
  j["map"] = {{"flipped", r.flippedTriangles},
              {"degenerate", r.degenerateTriangles},
              {"non_integer_cones", r.nonIntegerCones},
              {"non_integer_transitions", r.non90Rotations + r.nonIntegerTranslations},
              {"valid", r.valid}};
  j["verdict"] = {{"is_integer_grid_map", r.valid}, {"reasons", r.reasons}};
  return j;
}

nlohmann::json toJson(const InputSummary& s) {
  return {{"vertices", s.vertices},
          {"faces", s.faces},
          {"edges", s.edges},
          {"components", s.components},
          {"genus", s.genus},
          {"boundary_loops", s.boundaryLoops},
          {"euler_characteristic", s.eulerCharacteristic},
          {"bbox_diag", s.bboxDiagonal},
          {"repairs", s.repairs}};
}

}  // namespace rmiq::verify
