// SPDX-License-Identifier: MIT
// Per-vertex sizing files: text, `#` comments, one target quad edge length (world units)
// per vertex of the input file, in file order.
#pragma once
#include <string>
#include <vector>

#include "mesh/types.h"

namespace rmiq::param {

// Returns one edge length per vertex of the prepared mesh (`fileVertex[v]` = its index in the
// mesh file). Throws Error(Unreadable) naming the file and line for a malformed, non-positive
// or missing value, and Error(Mismatch) when the count differs from `fileVertices`.
std::vector<double> readVertexSizing(const std::string& path, const std::vector<Index>& fileVertex,
                                     Index fileVertices);
// The same for lengths already in memory, one per input vertex (`what` names their source in
// the messages): Error(Unreadable) for a non-positive or non-finite one, Error(Mismatch) for
// another count.
std::vector<double> mapVertexSizing(const std::vector<double>& perFileVertex,
                                    const std::vector<Index>& fileVertex, Index fileVertices,
                                    const std::string& what);

}  // namespace rmiq::param
