// SPDX-License-Identifier: MIT
// `rmiq remesh IN -o out.obj`: the reliable remesher, stages 1-9 (remesh/remesh.h).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cli/command.h"
#include "cli/stage_log.h"
#include "field/field_io.h"
#include "mesh/error.h"
#include "mesh/io.h"
#include "mesh/prepare.h"
#include "param/sizing.h"
#include "remesh/remesh.h"
#include "remesh/report_json.h"
#include "verify/report_json.h"

namespace rmiq::cli {
namespace {

// The mesh of --inspect-on with the vertices of the prepared input: the file must hold the
// input's faces (same vertex indices) with other positions.
TriMesh inspectionSurface(const std::string& path, const std::string& inputPath,
                          const PreparedMesh& input) {
  const PreparedMesh p = prepareTriMesh(readMeshFile(path));
  if (p.mesh.faces != input.mesh.faces || p.fileVertex != input.fileVertex)
    throw Error(ErrorCode::Usage, "remesh: --inspect-on " + path + ": not the connectivity of " +
                                      inputPath + " (" + std::to_string(p.summary.fileVertices) +
                                      " vertices, " + std::to_string(p.summary.fileFaces) +
                                      " faces against " +
                                      std::to_string(input.summary.fileVertices) + ", " +
                                      std::to_string(input.summary.fileFaces) +
                                      ", or other faces); it must be the same mesh with other "
                                      "vertex positions");
  return p.mesh;
}

}  // namespace

Runner addRemeshCommand(CLI::App& app) {
  struct Args {
    std::string input, output, report, sizing, field, featureFile, writeMap, ablation, inspectOn;
    std::string energy = "auto";
    bool json = false, quiet = false, verbose = false, layout = false, noFeatures = false,
         keepNoisy = false, features = false, keepInvalid = false, keepFeatures = false,
         refine = false;
    double edge = 0, edgeRel = 0.025, quads = 0, alpha = 0.5, timeLimit = 30;
    remesh::RemeshOptions options = remesh::frontEndDefaults();
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub =
      app.add_subcommand("remesh", "Triangle mesh -> verified pure-quad mesh (all stages)");
  sub->add_option("input", args->input, "Triangle mesh (.obj .off .ply .stl)")->required();
  sub->add_option("-o,--output", args->output, "Quad mesh (.obj or .off), written only when valid");
  sub->add_option("--edge", args->edge, "Target quad edge length (absolute; overrides --edge-rel)");
  sub->add_option("--edge-rel", args->edgeRel, "Target edge length / bounding-box diagonal")
      ->capture_default_str();
  sub->add_option("--quads", args->quads,
                  "Approximate number of quads (overrides --edge/--edge-rel)");
  sub->add_flag("--layout", args->layout, "Coarse quad layout preset: alpha 0.1, edge-rel 0.2");
  sub->add_option("--alpha", args->alpha, "Anisotropy of the energy (0.5: isotropic quads)")
      ->capture_default_str();
  sub->add_flag("--features", args->features, "Detect sharp edges (default)");
  sub->add_flag("--no-features", args->noFeatures,
                "No sharp-edge detection (boundaries stay aligned)");
  sub->add_flag("--keep-noisy-features", args->keepNoisy,
                "Run with the sharp edges first even when they look like scan noise (broken "
                "into short pieces, or conflicting with the map too often to be creases); by "
                "default the run without them goes first");
  sub->add_option("--feature-angle", args->options.features.featureAngleDeg,
                  "Dihedral angle (degrees) of sharp edges")
      ->capture_default_str();
  sub->add_option("--min-feature-edges", args->options.features.minSharpComponentEdges,
                  "Drop connected sets of sharp edges with fewer edges (scan noise)")
      ->capture_default_str();
  sub->add_option("--feature-file", args->featureFile,
                  "Extra feature edges: vertex index pairs or OBJ `l` lines");
  sub->add_option("--field", args->field, "Use this cross field (one 3D direction per face)");
  sub->add_option("--sizing", args->sizing,
                  "Per-vertex target edge lengths (one number per input vertex)");
  sub->add_flag("!--no-search-ahead", args->options.searchAhead,
                "Do not run the next attempt's search on the second core while an attempt is "
                "untangled and checked (the same result, later)");
  sub->add_flag("!--no-fold-refinement", args->options.refineAroundFolds,
                "When a few quads fold or flip at one scale and the result needs a grid twice "
                "as fine, do not try the target refined around those quads only");
  sub->add_option("--fold-refinement-climb", args->options.foldRefinementMinClimb,
                  "... only when the result needs a grid at least this many times finer than the "
                  "attempt with the folds")
      ->capture_default_str();
  sub->add_flag("!--no-local-sizing", args->options.localSizing.enabled,
                "Keep the target edge length uniform: by default it is refined around boundary "
                "loops (holes) too small or too close together for it");
  sub->add_option("--time-limit", args->timeLimit, "Seconds for the branch-and-bound search")
      ->capture_default_str();
  sub->add_option("--node-limit", args->options.miqp.nodeLimit, "QP relaxations in the search")
      ->capture_default_str();
  sub->add_option("--max-close-pairs", args->options.maxSeparatorPairsPerSingular,
                  "Start the search at a larger scale when the relaxation has more close cone "
                  "pairs than this per singular vertex")
      ->capture_default_str();
  sub->add_option("--dipole-edges", args->options.singularities.dipoleEdges,
                  "Cancel opposite cones (+1/4, -1/4) at most this many edges apart (0: keep "
                  "the field's cones; a --field is never changed)")
      ->capture_default_str();
  sub->add_option("--dipole-target-fraction", args->options.dipoleTargetFraction,
                  "... and those closer than this fraction of the target edge length (0: only "
                  "--dipole-edges)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--finer-target-above", args->options.finerTargetAboveScale,
                  "A result valid only on a grid at least this many times finer than the "
                  "target: once more with the target sqrt of that finer, the result with clearly "
                  "fewer quads kept (0: never)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--max-separators", args->options.maxSeparatorPairs,
                  "... or more than this many in all")
      ->capture_default_str();
  sub->add_option("--diagonal-separators", args->options.diagonalSeparators,
                  "Also separate a close cone pair on its smaller axis when that is at least this "
                  "(grid units; e.g. 0.5): coarser results on some meshes, off by default");
  sub->add_flag("!--no-scale-separators", args->options.separatorsPerScale,
                "A larger scale without a valid map (or with a stretched one) under the "
                "starting scale's separators is not rounded again with its own");
  sub->add_option("--gap", args->options.miqp.relativeGap, "Stop the search at this relative gap")
      ->capture_default_str();
  sub->add_option("--stall-nodes", args->options.miqp.stallNodes,
                  "Stop the search after this many relaxations without a better incumbent")
      ->capture_default_str();
  sub->add_option("--first-incumbent-nodes", args->options.miqp.firstIncumbentNodes,
                  "At a scale without any valid map yet, stop its search after this many "
                  "relaxations (the next, finer scale follows)")
      ->capture_default_str();
  sub->add_option("--seed", args->options.seed, "Seed of the sampled distances in the check")
      ->capture_default_str();
  sub->add_option("--energy", args->energy,
                  "Energy of the integer search: e4 (against the relaxed map), e3 (overlay "
                  "against each input triangle's target size), auto (e3 with --sizing)")
      ->check(CLI::IsMember({"auto", "e3", "e4"}))
      ->capture_default_str();
  sub->add_option("--critical-angle", args->options.decimate.criticalAngleDeg,
                  "Split an edge of every triangle of M_- with three singular vertices whose "
                  "opposite angle exceeds this (degrees; 0: every such triangle)")
      ->capture_default_str();
  sub->add_option("--feature-critical-angle", args->options.decimate.featureCriticalAngleDeg,
                  "The same for such triangles with a feature vertex (degrees; the paper's 110)")
      ->capture_default_str();
  sub->add_option("--ablation", args->ablation,
                  "Leave a stage out: no-decimation, no-separators, no-integer-critical-splits")
      ->check(CLI::IsMember({"no-decimation", "no-separators", "no-integer-critical-splits"}));
  sub->add_option("--inspect-on", args->inspectOn,
                  "Place and check the quads on this mesh instead: same connectivity as the "
                  "input, other positions (e.g. the sphere of `rmiq example random-sphere "
                  "--sphere-out`; paper Fig. 7)");
  sub->add_option("--write-map", args->writeMap, "Write the integer-grid map M_int (OBJ with vt)");
  sub->add_flag("--refine", args->refine,
                "Stage 7 (experimental): subdivide M_int and re-optimise with the integers fixed");
  sub->add_flag("--keep-features", args->keepFeatures,
                "Never retry without the detected sharp edges when the result does not verify");
  sub->add_flag("--keep-invalid", args->keepInvalid,
                "Write -o even when the result is invalid (for debugging)");
  sub->add_flag("-v,--verbose", args->verbose, "Log the integer search on stderr");
  addReportFlags(*sub, args->json, args->report, args->quiet);
  return [args] {
    StageLog log(args->quiet || args->json);
    remesh::RemeshOptions& o = args->options;
    const MeshFile file = log.run("read", [&] { return readMeshFile(args->input); });
    const PreparedMesh prepared = log.run("validate", [&] { return prepareTriMesh(file); });
    TriMesh inspection;
    if (!args->inspectOn.empty()) {
      inspection = log.run("read-inspection", [&] {
        return inspectionSurface(args->inspectOn, args->input, prepared);
      });
      o.inspectionSurface = &inspection;
    }
    if (args->noFeatures) o.features.detectSharpEdges = false;
    if (args->keepNoisy) o.skipNoisySharpEdges = false;
    o.sizing.edgeRel = args->layout ? remesh::kLayoutEdgeRel : args->edgeRel;
    if (args->layout && args->alpha == 0.5) args->alpha = remesh::kLayoutAlpha;
    o.sizing.edgeLength = args->edge;
    o.targetQuads = args->quads;
    o.alpha = args->alpha;
    o.miqp.timeLimit = args->timeLimit;
    o.dropFeaturesOnFailure = !args->keepFeatures;
    o.refine = args->refine;
    if (!args->sizing.empty())
      o.sizing.vertexSizing =
          param::readVertexSizing(args->sizing, prepared.fileVertex, prepared.summary.fileVertices);
    std::vector<std::array<Index, 2>> user = file.lines;
    if (!args->featureFile.empty()) {
      const auto more = field::readFeatureEdgeFile(args->featureFile);
      user.insert(user.end(), more.begin(), more.end());
    }
    o.userFeatureEdges = field::mapFileVertexPairs(user, prepared.fileVertex);
    if (!args->field.empty()) o.userField = field::readCrossFieldFile(args->field);
    if (args->ablation == "no-decimation")
      o.decimate.collapses = false, o.decimate.delaunayFlips = false;
    if (args->ablation == "no-separators") o.separators = false;
    o.energy = args->energy == "e3"   ? remesh::RemeshOptions::Energy::E3
               : args->energy == "e4" ? remesh::RemeshOptions::Energy::E4
                                      : remesh::RemeshOptions::Energy::Auto;
    if (args->ablation == "no-integer-critical-splits") o.decimate.splitIntegerCritical = false;
    if (args->verbose)
      o.miqp.log = [](const std::string& line) {
        std::fprintf(stderr, "[rmiq]   %s\n", line.c_str());
      };
    o.onStage = [&log](const std::string& name, double s) { log.record(name, s); };
    remesh::RemeshResult r;
    try {
      r = remesh::remesh(prepared.mesh, o);
    } catch (const Error& e) {
      if (e.code() == ErrorCode::Mismatch && !args->field.empty())
        throw Error(e.code(), args->field + ": " + e.what());
      throw Error(e.code(), args->input + ": " + e.what());
    }
    nlohmann::json j = remesh::toJson(r, prepared.summary);
    j["file"] = args->input;
    if (!args->inspectOn.empty()) j["inspection_surface"] = args->inspectOn;
    if (r.valid || args->keepInvalid) {
      if (!args->output.empty()) log.run("write", [&] { writePolyMesh(args->output, r.quads); });
      if (!args->writeMap.empty() && !r.integerMap.uv.empty())
        writeParamMeshObj(args->writeMap, r.integerMap);
    }
    j["stages"] = log.json();
    j["total_seconds"] = log.totalSeconds();
    if (!args->report.empty()) writeJsonReport(args->report, j);
    if (args->json) {
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      const auto& q = r.quadCheck;
      std::printf("%s: %s\n", args->input.c_str(), r.valid ? "VALID" : "INVALID");
      char hausdorff[64] = "not measured";  // (an invalid result's distances are skipped)
      if (q.distancesMeasured)
        std::snprintf(hausdorff, sizeof hausdorff, "%.3g%% of the diagonal", 100 * q.hausdorffRel);
      std::printf("  %d quads, %d irregular vertices, Hausdorff %s, scaled Jacobian min %.3f\n",
                  q.quads, q.irregularInterior + q.irregularBoundary, hausdorff, q.sjMin);
      std::printf("  %d cones, M_- %d vertices, %d separators, B&B %d nodes, gap %.3g (%s)\n",
                  r.stats.cones, r.stats.decimatedVertices, r.stats.separators,
                  r.integer.stats.nodes, r.integer.gap, r.integer.stats.stop.c_str());
      if (r.stats.onInspectionSurface)
        std::printf("  quads placed and checked on %s (the map is of %s)\n",
                    args->inspectOn.c_str(), args->input.c_str());
      if (r.stats.splitCones)
        std::printf("  %d cones of valence below %d split (%d matchings changed)\n",
                    r.stats.splitCones, std::max(1, o.singularities.minValence),
                    r.stats.coneQuarterMoves);
      if (r.stats.sharpFeaturesDropped)
        std::printf(
            "  sharp features dropped: they conflicted with the map too often (scan noise), or "
            "with them the result did not verify or needed a grid over 4x finer than asked\n");
      if (r.stats.localSizingVertices > 0)
        std::printf(
            "  target edge length refined around boundary loops too small or too close for %g: "
            "down to %g at %d of %d vertices, %g elsewhere (about %.0f quads with it)\n",
            r.stats.uniformEdgeLength, r.stats.localSizingMinEdgeLength,
            static_cast<int>(r.stats.localSizingVertices), static_cast<int>(r.stats.inputVertices),
            r.stats.localSizingBaseEdgeLength, r.stats.requestedQuads);
      if (r.stats.foldRefined)
        std::printf("  quads folded or flipped at scale %g: the target refined around them only\n",
                    r.stats.foldedAtScale);
      if (r.stats.finerTargetTaken)
        std::printf(
            "  the requested target was valid only on a much finer grid: this is the run with "
            "the target %gx finer (fewer quads)\n",
            r.stats.finerTargetFactor);
      if (r.stats.localSizingTried && r.stats.localSizingVertices == 0)
        std::printf(
            "  the target refined around boundary loops too small or too close for %g gave no "
            "valid result: this one has the uniform size\n",
            r.stats.uniformEdgeLength);
      if (r.stats.scale > 1 && r.stats.localSizingVertices > 0)
        std::printf(
            "  that target not reachable with a valid map: grid %gx finer (about %.0f quads with "
            "it)\n",
            r.stats.scale, r.stats.requestedQuads);
      else if (r.stats.scale > 1)
        std::printf(
            "  requested size not reachable with a valid map: grid %gx finer (about %.0f quads "
            "requested)\n",
            r.stats.scale, r.stats.requestedQuads);
      if (r.stats.gridLoopRows > 0)
        std::printf(
            "  %d grid loops around handles closed after 2 units: searched again at the same "
            "scale with them at least 3 units long\n",
            static_cast<int>(r.stats.gridLoopRows));
      if (r.extractStats.sheetQuads > 0)
        std::printf(
            "  %d grid point pairs joined by two edges: a sheet of %d quads through one of "
            "each pair\n",
            static_cast<int>(r.extractStats.doubledEdgePairs),
            static_cast<int>(r.extractStats.sheetQuads));
      if (r.stats.separatorStartScale > 1)
        std::printf(
            "  the singular vertices are too close for that size: the search started at "
            "a %gx finer grid\n",
            r.stats.separatorStartScale);
      if (!r.valid) std::printf("  reason: %s\n", r.message.c_str());
      if (r.valid && !args->output.empty()) std::printf("  wrote %s\n", args->output.c_str());
    }
    if (!r.valid)
      return exitCode(r.integerMap.uv.empty() ? ErrorCode::SolverFailure : ErrorCode::Invalid);
    return 0;
  };
}

}  // namespace rmiq::cli
