// SPDX-License-Identifier: MIT
// `rmiq field IN -o field.txt [--cones cones.txt] [--view view.obj]`: pipeline stages 1-2,
// feature graph, smoothest cross field (or a user field), matchings and cones, cut graph and
// chart layout, with files to inspect each.
#include <cstdio>
#include <map>

#include "cli/command.h"
#include "cli/field_stages.h"
#include "cli/stage_log.h"
#include "field/cross_field.h"
#include "field/cut_graph.h"
#include "field/features.h"
#include "field/field_io.h"
#include "field/singularities.h"
#include "mesh/connectivity.h"
#include "mesh/error.h"
#include "mesh/io.h"
#include "mesh/prepare.h"
#include "verify/report_json.h"

namespace rmiq::cli {

Runner addFieldCommand(CLI::App& app) {
  struct Args {
    std::string input, output, cones, view, report;
    bool json = false, quiet = false;
    FieldStageArgs front;
  };
  auto args = std::make_shared<Args>();
  args->front.features.minSharpComponentEdges = 1;  // `field` shows every sharp edge by default
  CLI::App* sub = app.add_subcommand(
      "field", "Stages 1-2: features, smoothest cross field, cones, cut graph and chart layout");
  sub->add_option("input", args->input,
                  "Triangle mesh (.obj .off .ply .stl); OBJ `l` lines are feature edges")
      ->required();
  sub->add_option("-o,--output", args->output, "Write the cross field (one direction per face)");
  sub->add_option("--cones", args->cones, "Write the cones: vertex index valence");
  sub->add_option("--view", args->view,
                  "Write an OBJ with the mesh, crosses and cut graph as line elements");
  addFieldStageOptions(*sub, args->front);
  addReportFlags(*sub, args->json, args->report, args->quiet);
  return [args] {
    StageLog log(args->quiet || args->json);
    const FieldStages fs = runFieldStages(args->input, args->front, log);
    const TriMesh& mesh = fs.prepared.mesh;
    const Connectivity& conn = fs.conn;
    const PreparedMesh& prepared = fs.prepared;
    const field::FeatureGraph& features = fs.features;
    const field::CrossField& cross = fs.cross;
    const field::Singularities& sing = fs.sing;
    const field::ChartLayout& layout = fs.layout;
    if (!args->output.empty()) field::writeCrossField(args->output, mesh, cross);
    if (!args->cones.empty()) field::writeCones(args->cones, sing);
    if (!args->view.empty()) field::writeFieldViewObj(args->view, mesh, conn, cross, &layout);

    std::map<int, int> byValence;
    Index boundaryCones = 0;
    for (const auto& c : sing.cones) {
      if (c.boundary)
        ++boundaryCones;
      else
        ++byValence[c.valence];
    }
    nlohmann::json valences = nlohmann::json::object();
    for (auto [v, n] : byValence) valences[std::to_string(v)] = n;
    nlohmann::json j = {{"file", args->input},
                        {"input", verify::toJson(prepared.summary)},
                        {"stages", log.json()},
                        {"cones", sing.cones.size()},
                        {"feature_vertices", sing.featureVertices.size()},
                        {"field",
                         {{"solver", cross.solver},
                          {"inverse_iterations", cross.inverseIterations},
                          {"eigen_method", cross.eigenMethod},
                          {"feature_edges", features.edges.size()},
                          {"sharp_edges", features.sharpEdges},
                          {"boundary_edges", features.boundaryEdges},
                          {"user_edges", features.userEdges},
                          {"boundary_cones", boundaryCones},
                          {"field_corners", sing.fieldCorners.size()},
                          {"empty_feature_sectors", sing.emptyFeatureSectors.size()},
                          {"interior_cone_valences", valences},
                          {"index_sum", field::quarterFraction(static_cast<int>(sing.quarterSum))},
                          {"euler_characteristic", sing.eulerCharacteristic}}},
                        {"cut",
                         {{"cut_edges", layout.cutEdges},
                          {"arcs", layout.arcs.size()},
                          {"wedges", layout.numWedges()},
                          {"pruned_edges", layout.prunedEdges}}},
                        {"total_seconds", log.totalSeconds()}};
    if (!args->report.empty()) writeJsonReport(args->report, j);
    if (args->json) {
      std::printf("%s\n", j.dump(2).c_str());
      return 0;
    }
    std::printf("%s: %d vertices, %d triangles, euler characteristic %ld\n", args->input.c_str(),
                mesh.numVertices(), mesh.numFaces(), sing.eulerCharacteristic);
    std::printf("  features: %zu edges (%d boundary, %d sharp, %d given), %zu feature vertices\n",
                features.edges.size(), features.boundaryEdges, features.sharpEdges,
                features.userEdges, sing.featureVertices.size());
    if (!sing.emptyFeatureSectors.empty())
      std::printf(
          "  warning: %zu feature vertices with a sector too narrow for a quad (first: vertex "
          "%d)\n",
          sing.emptyFeatureSectors.size(), sing.emptyFeatureSectors.front());
    const std::string solves = cross.inverseIterations == 0
                                   ? ""
                                   : ", " + std::to_string(cross.inverseIterations) +
                                         (cross.eigenMethod == "lobpcg" ? " LOBPCG" : " inverse") +
                                         " iterations";
    std::printf("  field: %s%s\n", cross.solver.c_str(), solves.c_str());
    std::printf(
        "  cones: %zu (%d on the boundary), index sum %s = euler characteristic; interior "
        "valences:",
        sing.cones.size(), boundaryCones,
        field::quarterFraction(static_cast<int>(sing.quarterSum)).c_str());
    for (auto [v, n] : byValence) std::printf(" %d:%d", v, n);
    std::printf("\n  cut graph: %d interior edges in %zu arcs, %d wedges (cut mesh is a disk)\n",
                layout.cutEdges, layout.arcs.size(), layout.numWedges());
    return 0;
  };
}

}  // namespace rmiq::cli
