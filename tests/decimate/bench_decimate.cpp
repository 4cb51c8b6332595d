// SPDX-License-Identifier: MIT
// bench_decimate MESH [EDGE_REL] [--no-features]: stages 1-3, then times decimation and prints
// one table row: #V, #cones, #feature vertices, #V of M_-, area check, flips, decimation
// seconds, seed overlay seconds; then a second row for the full overlay (buildOverlayPieces) and
// E3 (e3FaceTerms): pieces, worst relative area error per M_- / relaxed triangle, seconds.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "mesh/examples.h"
#include "mesh/io.h"
#include "mesh/prepare.h"
#include "tests/support/front.h"

using namespace rmiq;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_decimate MESH|example-name [EDGE_REL] [--no-features]\n");
    return 2;
  }
  const double edgeRel = argc > 2 && argv[2][0] != '-' ? std::atof(argv[2]) : 0.025;
  bool features = true;
  for (int i = 2; i < argc; ++i) features = features && std::strcmp(argv[i], "--no-features") != 0;
  TriMesh mesh;
  const std::string arg = argv[1];
  if (arg.find('.') == std::string::npos)
    mesh = examples::byName(arg);
  else
    mesh = prepareTriMesh(readMeshFile(arg)).mesh;
  const auto f = dtest::front(std::move(mesh), features);
  const auto r = dtest::relax(f, edgeRel);
  const auto t0 = std::chrono::steady_clock::now();
  const auto d = decimate::decimate(r, f.conn, f.features, f.sing);
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto t1 = std::chrono::steady_clock::now();
  const auto ov = decimate::buildOverlay(d);
  const double secOv = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  const auto& s = d.stats;
  std::printf(
      "%s | %d | %d | %d | %d | %zu | %d | %.2e | %d | %d | %d | %.3f | %.3f | relaxed flips %d\n",
      arg.c_str(), s.relaxedVertices, s.cones, s.featureVertices, s.curveVertices,
      f.features.edges.size(), d.numVertices(),
      std::abs(s.decimatedArea - s.relaxedArea) / std::abs(s.relaxedArea), s.flippedOrDegenerate,
      s.integerCriticalSplits, s.walkFailures + ov.unlocatedVertices, sec, secOv,
      r.flips.flipped + r.flips.degenerate);
  std::printf(
      "decimate seconds: setup %.3f | collapses %.3f | flips %.3f | splits %.3f | output %.3f\n",
      s.seconds.setup, s.seconds.collapses, s.seconds.flips, s.seconds.splits, s.seconds.output);
  // the full overlay and the E3 face terms (paper Sec. 3.2, Eq. (E3))
  const auto t2 = std::chrono::steady_clock::now();
  const auto pieces = decimate::buildOverlayPieces(d);
  const double secPieces =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t2).count();
  const auto t3 = std::chrono::steady_clock::now();
  const auto sizing = decimate::buildE3Sizing(d, r.problem.energy, r.problem.faceEdgeLength);
  const auto terms = decimate::e3FaceTerms(d, pieces, sizing, 0.5);
  const double secTerms =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t3).count();
  double e3 = 0;
  for (Index k = 0; k < d.numFaces(); ++k) {
    Eigen::Matrix<double, 6, 1> x;
    for (int i = 0; i < 3; ++i) x.segment<2>(2 * i) = d.mesh.uv[3 * k + i];
    e3 += terms[k].value(x);
  }
  std::printf(
      "overlay pieces %d | extra sheets %d | start failures %d | boundary contacts %d | area error "
      "M_- %.2e relaxed %.2e | %.3f s | E3 terms %.3f s | E3(identity) %.6g E2 %.6g\n",
      pieces.numPieces(), pieces.extraSheets, pieces.startFailures, pieces.boundaryContacts,
      pieces.minusAreaError, pieces.relaxedAreaError, secPieces, secTerms, e3, r.energy);
  return 0;
}
