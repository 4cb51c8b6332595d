// SPDX-License-Identifier: MIT
// Stage lines on stderr ("[rmiq] read        0.21 s   85 MB") and the
// stage list of the --report JSON: what a long run shows while it works.
#pragma once
#include <chrono>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rmiq::cli {

double peakRssMb();

class StageLog {
 public:
  explicit StageLog(bool quiet) : quiet_(quiet) {}
  // Times fn() as stage `name` and prints its line when it ends.
  template <class Fn>
  auto run(const std::string& name, Fn&& fn) {
    const auto t0 = std::chrono::steady_clock::now();
    if constexpr (std::is_void_v<decltype(fn())>) {
      fn();
      finish(name, t0);
    } else {
      auto result = fn();
      finish(name, t0);
      return result;
    }
  }
  // A stage timed elsewhere (the library's progress callback).
  void record(const std::string& name, double seconds);
  nlohmann::json json() const { return stages_; }
  double totalSeconds() const { return total_; }

 private:
  void finish(const std::string& name, std::chrono::steady_clock::time_point t0);
  bool quiet_;
  double total_ = 0;
  nlohmann::json stages_ = nlohmann::json::array();
};

}  // namespace rmiq::cli
