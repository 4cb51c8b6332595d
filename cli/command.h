// SPDX-License-Identifier: MIT
// The command-line front end: one file per subcommand, each registering its
// options on a CLI11 subcommand and returning a process exit code.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

namespace rmiq::cli {

using Runner = std::function<int()>;

Runner addExampleCommand(CLI::App& app);
Runner addInfoCommand(CLI::App& app);
Runner addCheckCommand(CLI::App& app);
Runner addTri2QuadCommand(CLI::App& app);
Runner addFieldCommand(CLI::App& app);
Runner addExtractCommand(CLI::App& app);
Runner addParamCommand(CLI::App& app);
Runner addRemeshCommand(CLI::App& app);

// The output flags every pipeline command has: --json, --report FILE, -q/--quiet.
void addReportFlags(CLI::App& sub, bool& json, std::string& report, bool& quiet);

// Writes a JSON report atomically (for --report).
void writeJsonReport(const std::string& path, const nlohmann::json& j);

}  // namespace rmiq::cli
