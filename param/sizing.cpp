// SPDX-License-Identifier: MIT
#include "param/sizing.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "mesh/error.h"

namespace rmiq::param {

std::vector<double> readVertexSizing(const std::string& path, const std::vector<Index>& fileVertex,
                                     Index fileVertices) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::Unreadable, path + ": cannot open the sizing file");
  std::vector<double> perFileVertex;
  std::string line;
  for (int lineNo = 1; std::getline(in, line); ++lineNo) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    double h;
    while (ls >> h) {
      if (!std::isfinite(h) || !(h > 0))
        throw Error(ErrorCode::Unreadable, path + ": line " + std::to_string(lineNo) +
                                               ": edge lengths must be positive and finite");
      perFileVertex.push_back(h);
    }
    if (!ls.eof())
      throw Error(ErrorCode::Unreadable,
                  path + ": line " + std::to_string(lineNo) + ": not a number");
  }
  return mapVertexSizing(perFileVertex, fileVertex, fileVertices, path);
}

std::vector<double> mapVertexSizing(const std::vector<double>& perFileVertex,
                                    const std::vector<Index>& fileVertex, Index fileVertices,
                                    const std::string& what) {
  if (static_cast<Index>(perFileVertex.size()) != fileVertices)
    throw Error(ErrorCode::Mismatch, what + ": " + std::to_string(perFileVertex.size()) +
                                         " sizes for a mesh file with " +
                                         std::to_string(fileVertices) + " vertices");
  for (size_t i = 0; i < perFileVertex.size(); ++i)
    if (!std::isfinite(perFileVertex[i]) || !(perFileVertex[i] > 0))
      throw Error(ErrorCode::Unreadable, what + ": size " + std::to_string(i) +
                                             ": edge lengths must be positive and finite");
  std::vector<double> out(fileVertex.size());
  for (size_t v = 0; v < fileVertex.size(); ++v) out[v] = perFileVertex[fileVertex[v]];
  return out;
}

}  // namespace rmiq::param
