// SPDX-License-Identifier: MIT
// `rmiq example NAME -o FILE`: write a built-in mesh.
#include <cstdio>

#include "cli/command.h"
#include "mesh/error.h"
#include "mesh/examples.h"
#include "mesh/io.h"

namespace rmiq::cli {

Runner addExampleCommand(CLI::App& app) {
  struct Args {
    std::string name, output, sphereOut;
    std::uint64_t seed = 1;
    bool list = false, quiet = false;
  };
  auto args = std::make_shared<Args>();
  std::string names;
  for (const auto& n : examples::names()) names += (names.empty() ? "" : ", ") + n;
  CLI::App* sub = app.add_subcommand("example", "Write a built-in example mesh (" + names + ")");
  sub->add_option("name", args->name, "Example name");
  sub->add_option("-o,--output", args->output, "Output file (.obj or .off)");
  sub->add_option("--seed", args->seed, "Seed of random-sphere")->capture_default_str();
  sub->add_option("--sphere-out", args->sphereOut,
                  "random-sphere: also write the sphere it was made from (same connectivity, for "
                  "`rmiq remesh --inspect-on`)");
  sub->add_flag("--list", args->list, "List the example names");
  sub->add_flag("-q,--quiet", args->quiet, "No message on stderr");
  return [args, names] {
    if (args->list || args->name.empty()) {
      std::printf("%s\n", names.c_str());
      return args->list ? 0 : 1;
    }
    if (args->output.empty()) throw rmiq::Error(ErrorCode::Usage, "example: -o FILE is required");
    if (!args->sphereOut.empty() && args->name != "random-sphere")
      throw rmiq::Error(ErrorCode::Usage, "example: --sphere-out is only for random-sphere");
    const TriMesh m = examples::byName(args->name, args->seed);
    writeTriMesh(args->output, m);
    if (!args->quiet)
      std::fprintf(stderr, "[rmiq] wrote %s: %s, %d vertices, %d triangles\n", args->output.c_str(),
                   args->name.c_str(), m.numVertices(), m.numFaces());
    if (!args->sphereOut.empty()) {
      writeTriMesh(args->sphereOut, examples::randomSphereBase());
      if (!args->quiet)
        std::fprintf(stderr, "[rmiq] wrote %s: the sphere of random-sphere (same connectivity)\n",
                     args->sphereOut.c_str());
    }
    return 0;
  };
}

}  // namespace rmiq::cli
