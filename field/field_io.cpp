// SPDX-License-Identifier: MIT
#include "field/field_io.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "mesh/error.h"
#include "mesh/io.h"

namespace rmiq::field {
namespace {

std::string fmt(const char* f, double a, double b, double c) {
  char buf[96];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

// Lines of a text file with `#` comments stripped; calls fn(lineNo, content) for non-blank ones.
template <class Fn>
void forEachDataLine(const std::string& path, const char* what, Fn&& fn) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::Unreadable, path + ": cannot open " + what);
  std::string line;
  for (long lineNo = 1; std::getline(in, line); ++lineNo) {
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    fn(lineNo, line);
  }
}

[[noreturn]] void bad(const std::string& path, long lineNo, const std::string& msg) {
  throw Error(ErrorCode::Unreadable, path + ": line " + std::to_string(lineNo) + ": " + msg);
}

}  // namespace

void writeCrossField(const std::string& path, const TriMesh& mesh, const CrossField& field) {
  const std::vector<Vec3> d = fieldDirections(mesh, field);
  writeFileAtomic(path, [&](std::ostream& out) {
    out << "# rmiq cross field: one direction per face (x y z), " << d.size() << " faces\n";
    for (const Vec3& v : d) out << fmt("%.17g %.17g %.17g\n", v.x(), v.y(), v.z());
  });
}

std::vector<Vec3> readCrossFieldFile(const std::string& path) {
  std::vector<Vec3> dirs;
  forEachDataLine(path, "cross field file", [&](long lineNo, const std::string& line) {
    std::istringstream ss(line);
    double x, y, z;
    std::string rest;
    if (!(ss >> x >> y >> z) || (ss >> rest)) bad(path, lineNo, "expected three numbers x y z");
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
      bad(path, lineNo, "non-finite direction");
    dirs.emplace_back(x, y, z);
  });
  return dirs;
}

void writeCones(const std::string& path, const Singularities& s) {
  writeFileAtomic(path, [&](std::ostream& out) {
    out << "# rmiq cones: vertex index valence (" << s.cones.size() << " cones, index sum "
        << quarterFraction(static_cast<int>(s.quarterSum)) << " = euler characteristic "
        << s.eulerCharacteristic << ")\n";
    out << "# interior valence = 4 - 4*index; boundary valence = quads at the vertex = 2 - "
           "4*index\n";
    for (const Cone& c : s.cones)
      out << c.vertex << ' ' << quarterFraction(c.quarters) << ' ' << c.valence
          << (c.boundary ? " # boundary" : "") << '\n';
  });
}

std::vector<ConeRecord> readCones(const std::string& path) {
  std::vector<ConeRecord> cones;
  forEachDataLine(path, "cone file", [&](long lineNo, const std::string& line) {
    std::istringstream ss(line);
    long v, valence;
    std::string frac, rest;
    if (!(ss >> v >> frac >> valence) || (ss >> rest) || v < 0)
      bad(path, lineNo, "expected: vertex index valence");
    long num = 0, den = 1;
    const size_t slash = frac.find('/');
    try {
      num = std::stol(frac.substr(0, slash));
      if (slash != std::string::npos) den = std::stol(frac.substr(slash + 1));
    } catch (const std::exception&) {
      bad(path, lineNo, "index '" + frac + "' is not a fraction");
    }
    if (den <= 0 || 4 % den != 0)
      bad(path, lineNo, "index '" + frac + "' is not a multiple of 1/4");
    cones.push_back(
        {static_cast<Index>(v), static_cast<int>(num * (4 / den)), static_cast<int>(valence)});
  });
  return cones;
}

void writeFieldViewObj(const std::string& path, const TriMesh& mesh, const Connectivity& conn,
                       const CrossField& field, const ChartLayout* layout) {
  const std::vector<Vec3> d = fieldDirections(mesh, field);
  const double len = 0.3 * meanEdgeLength(mesh);
  writeFileAtomic(path, [&](std::ostream& out) {
    out << "# rmiq cross field view: mesh, crosses (l), cut graph (l)\n";
    for (const Vec3& p : mesh.positions) out << fmt("v %.9g %.9g %.9g\n", p.x(), p.y(), p.z());
    const Index nv = mesh.numVertices();
    for (Index f = 0; f < mesh.numFaces(); ++f) {
      const auto& t = mesh.faces[f];
      const Vec3 c = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3;
      const Vec3 n = (mesh.positions[t[1]] - mesh.positions[t[0]])
                         .cross(mesh.positions[t[2]] - mesh.positions[t[0]])
                         .normalized();
      const Vec3 u = len * d[f], w = len * n.cross(d[f]);
      for (const Vec3& p : {Vec3(c - u), Vec3(c + u), Vec3(c - w), Vec3(c + w)})
        out << fmt("v %.9g %.9g %.9g\n", p.x(), p.y(), p.z());
    }
    out << "g field_mesh\n";
    for (const auto& t : mesh.faces)
      out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
    out << "g field_cross\n";
    for (Index f = 0; f < mesh.numFaces(); ++f) {
      const long b = long(nv) + 4L * f + 1;
      out << "l " << b << ' ' << b + 1 << "\nl " << b + 2 << ' ' << b + 3 << '\n';
    }
    if (layout) {
      out << "g field_cut\n";
      for (Index e = 0; e < conn.numEdges(); ++e) {
        if (!layout->isCutEdge[e] || conn.isBoundaryEdge(e)) continue;
        const Index h = conn.edgeHalfedge(e);
        out << "l " << conn.from(h) + 1 << ' ' << conn.to(h) + 1 << '\n';
      }
    }
  });
}

}  // namespace rmiq::field
