// SPDX-License-Identifier: MIT
// The `--report` JSON of a remesh run (DESIGN.md's report contract), as the command line writes
// it and the Python module returns it; the caller adds "file", "stages" and "total_seconds".
#pragma once
#include <nlohmann/json.hpp>

#include "mesh/prepare.h"
#include "remesh/remesh.h"

namespace rmiq::remesh {

nlohmann::json toJson(const RemeshResult& r, const InputSummary& input);

}  // namespace rmiq::remesh
