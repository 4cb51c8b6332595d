// SPDX-License-Identifier: MIT
// `rmiq extract MAP.obj -o QUADS.obj`: pipeline stage 8 alone. MAP is an OBJ
// triangle mesh with per-corner `vt` (ours, libigl's MIQ, QEx's test data...);
// seams are recognised from differing `vt` on shared edges.
#include <cstdio>

#include "cli/command.h"
#include "cli/stage_log.h"
#include "extract/extract.h"
#include "mesh/error.h"
#include "mesh/io.h"
#include "mesh/prepare.h"

namespace rmiq::cli {
namespace {

nlohmann::json toJson(const extract::ExtractStats& s) {
  nlohmann::json unclosed = nlohmann::json::array();
  for (const auto& u : s.unclosed)
    unclosed.push_back({{"triangle", u.triangle},
                        {"position", {u.position.x(), u.position.y(), u.position.z()}},
                        {"square", {u.square.u, u.square.v}},
                        {"corners_found", u.cornersFound},
                        {"rotation_conflict", u.rotationConflict}});
  return {{"triangles", s.triangles},
          {"flipped_triangles", s.flippedTriangles},
          {"degenerate_triangles", s.degenerateTriangles},
          {"seam_edges", s.seamEdges},
          {"rotation_histogram", s.rotationHistogram},
          {"cones", s.cones},
          {"non_integer_cones", s.nonIntegerCones},
          {"inconsistent_vertices", s.inconsistentVertices},
          {"grid_points", s.gridPoints},
          {"grid_points_on_vertices", s.gridPointsOnVertices},
          {"grid_points_on_edges", s.gridPointsOnEdges},
          {"grid_points_in_faces", s.gridPointsInFaces},
          {"cells", s.cells},
          {"open_faces", s.openFaces},
          {"quads", s.quads},
          {"unclosed_faces", s.unclosedFaces},
          {"duplicate_quads", s.duplicateQuads},
          {"non_manifold_quads", s.nonManifoldQuads},
          {"doubled_edge_pairs", s.doubledEdgePairs},
          {"sheet_quads", s.sheetQuads},
          {"merged_grid_points", s.mergedGridPoints},
          {"fold_flaps", s.foldFlaps},
          {"closed_fold_groups", s.closedFoldGroups},
          {"fold_quads", s.foldQuads},
          {"dissolved_doublets", s.dissolvedDoublets},
          {"blended_vertices", s.blendedVertices},
          {"unused_grid_points", s.unusedGridPoints},
          {"unclosed", unclosed},
          {"complete", s.complete()}};
}

}  // namespace

Runner addExtractCommand(CLI::App& app) {
  struct Args {
    std::string input, output, report;
    bool quiet = false, strict = false;
    extract::ExtractOptions options;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("extract", "Extract the quad mesh of an integer-grid map (OBJ with per-corner vt)");
  sub->add_option("input", args->input, "Integer-grid map: OBJ triangle mesh with vt")->required();
  sub->add_option("-o,--output", args->output, "Quad mesh to write (.obj/.off)")->required();
  sub->add_option("--report", args->report, "Write the JSON report to a file");
  sub->add_option("--boundary-snap", args->options.sanitize.boundarySnapRel,
                  "Snap boundary vertex UVs this close to an integer (relative to max(1,|uv|)); 0 = off")
      ->capture_default_str();
  sub->add_option("--cone-copy-weight", args->options.coneCopyWeight,
                  "Place a merged grid point with one copy C on a cone at (1-w) F + w C (QEx's references: 0.4)")
      ->capture_default_str();
  sub->add_flag("!--no-sheets", args->options.splitDoubleEdges,
                "Drop the 4 quads of two grid points joined by two edges instead of splitting a "
                "sheet of quads through one of the edges");
  sub->add_flag("--strict", args->strict, "Exit with code 10 (invalid) when some faces could not be closed");
  sub->add_flag("-q,--quiet", args->quiet, "No stage lines on stderr");
  return [args] {
    StageLog log(args->quiet);
    const MeshFile file = log.run("read", [&] { return readMeshFile(args->input); });
    const ParamMesh map = log.run("validate", [&] { return prepareParamMesh(file); });
    const extract::ExtractResult r = log.run("extract", [&] { return extract::extractQuadMesh(map, args->options); });
    log.run("write", [&] { writePolyMesh(args->output, r.quads); });
    const extract::ExtractStats& s = r.stats;
    std::printf("map: %d triangles (%d flipped, %d degenerate), %d seam edges, %d cones (%d off grid points)\n",
                s.triangles, s.flippedTriangles, s.degenerateTriangles, s.seamEdges, s.cones, s.nonIntegerCones);
    std::printf("grid points: %d (%d on vertices, %d on edges, %d in triangles)\n", s.gridPoints,
                s.gridPointsOnVertices, s.gridPointsOnEdges, s.gridPointsInFaces);
    std::printf("quads: %d written to %s; %d vertices\n", s.quads, args->output.c_str(), r.quads.numVertices());
    if (!s.complete()) {
      std::printf("warning: %d faces could not be closed, %d dropped as non-manifold", s.unclosedFaces,
                  s.nonManifoldQuads);
      if (!s.unclosed.empty())
        std::printf(" (first at triangle %d, position %.6g %.6g %.6g)", s.unclosed[0].triangle,
                    s.unclosed[0].position.x(), s.unclosed[0].position.y(), s.unclosed[0].position.z());
      std::printf("\n");
    }
    if (s.doubledEdgePairs > 0)
      std::printf("%d grid point pairs joined by two edges (a grid 2 units around a handle): %s\n",
                  s.doubledEdgePairs,
                  s.sheetQuads > 0 ? ("a sheet of " + std::to_string(s.sheetQuads) +
                                      " quads splits them (--no-sheets: drop their quads)")
                                         .c_str()
                                   : "their quads are dropped");
    if (s.mergedGridPoints > 0)
      std::printf("note: %d grid point copies inside fold-overs merged\n", s.mergedGridPoints);
    if (!args->report.empty()) {
      nlohmann::json j = {{"file", args->input}, {"extract", toJson(s)}};
      j["quad_mesh"] = {{"quads", s.quads}, {"vertices", r.quads.numVertices()}};
      j["stages"] = log.json();
      j["total_seconds"] = log.totalSeconds();
      writeJsonReport(args->report, j);
    }
    return args->strict && !s.complete() ? exitCode(ErrorCode::Invalid) : 0;
  };
}

}  // namespace rmiq::cli
