// SPDX-License-Identifier: MIT
#include "cli/stage_log.h"

#include "cli/command.h"

#include <sys/resource.h>

#include <cstdio>

#include "mesh/io.h"

namespace rmiq::cli {

double peakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // Linux reports kilobytes
}

void StageLog::finish(const std::string& name, std::chrono::steady_clock::time_point t0) {
  record(name, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

void StageLog::record(const std::string& name, double s) {
  total_ += s;
  const double mb = peakRssMb();
  stages_.push_back({{"name", name}, {"seconds", s}, {"peak_rss_mb", mb}});
  if (!quiet_) std::fprintf(stderr, "[rmiq] %-12s %8.3f s %7.0f MB\n", name.c_str(), s, mb);
}

void addReportFlags(CLI::App& sub, bool& json, std::string& report, bool& quiet) {
  sub.add_flag("--json", json, "Print JSON");
  sub.add_option("--report", report, "Write the JSON report to a file");
  sub.add_flag("-q,--quiet", quiet, "No stage lines on stderr");
}

void writeJsonReport(const std::string& path, const nlohmann::json& j) {
  const std::string text = j.dump(2) + "\n";
  writeFileAtomic(path, [&](std::ostream& o) { o << text; });
}

}  // namespace rmiq::cli
