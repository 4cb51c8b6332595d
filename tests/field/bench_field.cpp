// SPDX-License-Identifier: MIT
// Timing of stages 1-2 (features + cross field + cones + cut graph/layout) on one mesh:
//   bench_field MESH [RUNS=5] [--no-features] [--min-feature-edges=N]
// Prints each run, the median and the peak RSS. Not a test (not registered with ctest).
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "field/cross_field.h"
#include "field/cut_graph.h"
#include "field/features.h"
#include "field/singularities.h"
#include "mesh/io.h"
#include "mesh/prepare.h"

using namespace rmiq;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_field MESH [RUNS] [--no-features] [--min-feature-edges=N]\n");
    return 1;
  }
  const int runs = argc > 2 && argv[2][0] != '-' ? std::max(1, std::atoi(argv[2])) : 5;
  field::FeatureOptions fo;
  for (int i = 2; i < argc; ++i)
    if (std::strcmp(argv[i], "--no-features") == 0) fo.detectSharpEdges = false;
    else if (std::strncmp(argv[i], "--min-feature-edges=", 20) == 0) fo.minSharpComponentEdges = std::atoi(argv[i] + 20);
  const PreparedMesh prepared = prepareTriMesh(readMeshFile(argv[1]));
  const TriMesh& mesh = prepared.mesh;
  std::vector<double> times;
  using Clock = std::chrono::steady_clock;
  auto sec = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
  for (int r = 0; r < runs; ++r) {
    const auto t0 = Clock::now();
    const Connectivity conn(mesh);
    const field::FeatureGraph g = field::detectFeatures(mesh, conn, fo);
    const auto t1 = Clock::now();
    const field::CrossField f = field::computeCrossField(mesh, conn, g);
    const auto t2 = Clock::now();
    const field::Singularities s = field::computeMatchingsAndCones(mesh, conn, g, f);
    const auto t3 = Clock::now();
    const field::ChartLayout L = field::buildCutGraph(mesh, conn, g, s);
    const auto t4 = Clock::now();
    times.push_back(sec(t0, t4));
    std::printf("run %d: %.3f s (features %.3f, field %.3f [%s, %d solves, %s], cones %.3f, cut %.3f); "
                "%zu feature edges, %zu feature vertices, %zu cones, %zu arcs\n",
                r + 1, sec(t0, t4), sec(t0, t1), sec(t1, t2), f.solver.c_str(), f.inverseIterations,
                f.eigenMethod.empty() ? "no eigenproblem" : f.eigenMethod.c_str(), sec(t2, t3),
                sec(t3, t4), g.edges.size(), s.featureVertices.size(), s.cones.size(), L.arcs.size());
  }
  std::sort(times.begin(), times.end());
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  std::printf("%s: %d faces, median %.3f s over %d runs (%.3f s per 100k faces), peak RSS %.0f MB\n", argv[1],
              mesh.numFaces(), times[times.size() / 2], runs, times[times.size() / 2] * 1e5 / mesh.numFaces(),
              ru.ru_maxrss / 1024.0);
  return 0;
}
