// SPDX-License-Identifier: MIT
// rmiq: reliable quad meshing with integer-grid maps. Exit codes: mesh/error.h.
#include <dlfcn.h>
#include <malloc.h>

#include <cstdio>
#include <map>

#include "cli/command.h"
#include "mesh/error.h"

namespace {

// Sparse factorizations here are many small supernodes: OpenBLAS's threads only spin.
void singleThreadedBlas() {
  using SetThreads = void (*)(int);
  if (auto f = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) f(1);
}

// CHOLMOD's supernodal factorization opens OpenMP regions of 4 threads on large supernodes. On
// two cores, next to the split factorizations' own two threads (solver/split_cholesky.h) and
// the interior point's many factorizations, its workers only spin and wake (Input_wheel
// edge-rel 0.05: 16.6 s of 114 s in the kernel). With no active parallel level every region
// runs on its caller's thread: 114.2 -> 102.5 s, the same result. (The CLI's own choice: the
// library does not change a process-wide setting of its callers.)
void noOpenMpTeams() {
  using SetLevels = void (*)(int);
  if (auto f = reinterpret_cast<SetLevels>(dlsym(RTLD_DEFAULT, "omp_set_max_active_levels"))) f(0);
}

// Freed memory stays in the heap for the next stage instead of going back to the kernel: on
// this VM every first touch of a fresh page is a costly fault (20% of `rmiq param` botijo in
// the kernel). Measured with `rmiq remesh M --edge-rel 0.05`: botijo relaxed 1.10-1.33 ->
// 0.90-0.96 s, igea decimate 1.01-1.27 -> 0.61-0.66 s and check-quads 0.52-0.62 -> 0.31-0.33 s;
// peak memory +2-5%. (32 MB is glibc's largest mmap threshold; larger values are ignored.)
void keepFreedMemory() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 256 << 20);
}

}  // namespace

int main(int argc, char** argv) {
  singleThreadedBlas();
  noOpenMpTeams();
  keepFreedMemory();
  CLI::App app{"rmiq: reliable quad meshing with integer-grid maps (Bommes et al. 2013)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "rmiq 0.1.0");
  std::map<const CLI::App*, rmiq::cli::Runner> runners;
  auto add = [&](rmiq::cli::Runner (*adder)(CLI::App&)) {
    const size_t before = app.get_subcommands({}).size();
    rmiq::cli::Runner r = adder(app);
    runners[app.get_subcommands({})[before]] = std::move(r);
  };
  add(rmiq::cli::addExampleCommand);
  add(rmiq::cli::addInfoCommand);
  add(rmiq::cli::addCheckCommand);
  add(rmiq::cli::addTri2QuadCommand);
  add(rmiq::cli::addFieldCommand);
  add(rmiq::cli::addExtractCommand);
  add(rmiq::cli::addParamCommand);
  add(rmiq::cli::addRemeshCommand);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : rmiq::exitCode(rmiq::ErrorCode::Usage);
  }
  try {
    for (auto& [sub, run] : runners)
      if (sub->parsed()) return run();
  } catch (const rmiq::Error& e) {
    std::fprintf(stderr, "rmiq: %s\n", e.what());
    return rmiq::exitCode(e.code());
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "rmiq: out of memory\n");
    return rmiq::exitCode(rmiq::ErrorCode::Internal);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rmiq: internal error: %s\n", e.what());
    return rmiq::exitCode(rmiq::ErrorCode::Internal);
  }
  return rmiq::exitCode(rmiq::ErrorCode::Usage);
}
