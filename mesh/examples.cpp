// SPDX-License-Identifier: MIT
#include "mesh/examples.h"
#include "mesh/random.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <tuple>

#include "mesh/error.h"

namespace rmiq::examples {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Triangulates a (u,v) grid; wrapU/wrapV close it into a tube or torus.
TriMesh gridSurface(int nu, int nv, bool wrapU, bool wrapV,
                    const std::function<Vec3(double, double)>& point) {
  TriMesh m;
  const int cu = wrapU ? nu : nu + 1, cv = wrapV ? nv : nv + 1;
  for (int j = 0; j < cv; ++j)
    for (int i = 0; i < cu; ++i) m.positions.push_back(point(double(i) / nu, double(j) / nv));
  auto id = [&](int i, int j) { return Index((j % cv) * cu + (i % cu)); };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const Index a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      m.faces.push_back({a, b, c});
      m.faces.push_back({a, c, d});
    }
  return m;
}

// The boundary surface of a union of unit voxels, each face split into n x n quads
// and triangulated. The voxel set must have no edge- or vertex-only contacts.
TriMesh voxelSurface(const std::vector<std::array<int, 3>>& cells, int n) {
  std::map<std::array<int, 3>, bool> occupied;
  for (const auto& c : cells) occupied[c] = true;
  TriMesh m;
  std::map<std::array<int, 3>, Index> lattice;  // lattice point (in 1/n units) -> vertex
  auto vertex = [&](std::array<int, 3> p) {
    auto [it, inserted] = lattice.emplace(p, m.numVertices());
    if (inserted) m.positions.emplace_back(double(p[0]) / n, double(p[1]) / n, double(p[2]) / n);
    return it->second;
  };
  for (const auto& c : cells)
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side) {
        std::array<int, 3> nb = c;
        nb[axis] += side ? 1 : -1;
        if (occupied.count(nb)) continue;
        // Face in the plane axis = c[axis] + side, spanned by a1 x a2 = +axis; reversed for -axis.
        const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j) {
            auto at = [&](int di, int dj) {
              std::array<int, 3> p{c[0] * n, c[1] * n, c[2] * n};
              p[axis] += side * n;
              p[a1] += i + di;
              p[a2] += j + dj;
              return vertex(p);
            };
            Index q[4] = {at(0, 0), at(1, 0), at(1, 1), at(0, 1)};
            if (!side) std::swap(q[1], q[3]);
            m.faces.push_back({q[0], q[1], q[2]});
            m.faces.push_back({q[0], q[2], q[3]});
          }
      }
  return m;
}

// Taubin smoothing (lambda/mu): rounds a voxel surface without shrinking it.
void taubinSmooth(TriMesh& m, int iterations) {
  std::vector<std::vector<Index>> nb(m.numVertices());
  for (const auto& f : m.faces)
    for (int i = 0; i < 3; ++i)
      nb[f[i]].push_back(f[(i + 1) % 3]), nb[f[(i + 1) % 3]].push_back(f[i]);
  for (auto& l : nb)
    std::sort(l.begin(), l.end()), l.erase(std::unique(l.begin(), l.end()), l.end());
  std::vector<Vec3> next(m.positions.size());
  for (int it = 0; it < 2 * iterations; ++it) {
    const double w = it % 2 ? -0.53 : 0.5;
    for (Index v = 0; v < m.numVertices(); ++v) {
      Vec3 avg = Vec3::Zero();
      for (Index u : nb[v]) avg += m.positions[u];
      avg /= double(nb[v].size());
      next[v] = m.positions[v] + w * (avg - m.positions[v]);
    }
    m.positions.swap(next);
  }
}

// A UV sphere: `rings` latitude rings of `segments` vertices plus two poles.
TriMesh uvSphere(int rings, int segments) {
  TriMesh m;
  m.positions.emplace_back(0, 0, 1);
  for (int r = 1; r <= rings; ++r) {
    const double th = kPi * r / (rings + 1);
    for (int s = 0; s < segments; ++s) {
      const double ph = 2 * kPi * s / segments;
      m.positions.emplace_back(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph),
                               std::cos(th));
    }
  }
  m.positions.emplace_back(0, 0, -1);
  const Index south = m.numVertices() - 1;
  auto id = [&](int r, int s) { return Index(1 + (r - 1) * segments + (s % segments)); };
  for (int s = 0; s < segments; ++s) m.faces.push_back({0, id(1, s), id(1, s + 1)});
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      m.faces.push_back({id(r, s), id(r + 1, s), id(r + 1, s + 1)});
      m.faces.push_back({id(r, s), id(r + 1, s + 1), id(r, s + 1)});
    }
  for (int s = 0; s < segments; ++s) m.faces.push_back({south, id(rings, s + 1), id(rings, s)});
  return m;
}

}  // namespace

TriMesh sphere(int subdivisions) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriMesh m;
  m.positions = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                 {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  m.faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<Index, Index>, Index> mid;
    auto midpoint = [&](Index a, Index b) {
      auto key = std::minmax(a, b);
      auto [it, inserted] = mid.emplace(key, m.numVertices());
      if (inserted) m.positions.push_back(0.5 * (m.positions[a] + m.positions[b]));
      return it->second;
    };
    std::vector<std::array<Index, 3>> faces;
    for (const auto& f : m.faces) {
      const Index ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      faces.push_back({f[0], ab, ca});
      faces.push_back({f[1], bc, ab});
      faces.push_back({f[2], ca, bc});
      faces.push_back({ab, bc, ca});
    }
    m.faces.swap(faces);
  }
  for (Vec3& p : m.positions) p.normalize();
  return m;
}

TriMesh noisySphere(int subdivisions, double amplitude, std::uint64_t seed) {
  TriMesh m = sphere(subdivisions);
  SplitMix64 rng{seed};
  for (Vec3& p : m.positions) p *= 1.0 + amplitude * (2.0 * rng.uniform() - 1.0);
  return m;
}

TriMesh torus(int nu, int nv, double R, double r) {
  return gridSurface(nu, nv, true, true, [&](double u, double v) {
    const double a = 2 * kPi * u, b = 2 * kPi * v;
    return Vec3((R + r * std::cos(b)) * std::cos(a), (R + r * std::cos(b)) * std::sin(a),
                r * std::sin(b));
  });
}

TriMesh genus(int holes, int subdivisions) {
  std::vector<std::array<int, 3>> cells;
  for (int i = 0; i <= 2 * holes; ++i)
    for (int j = 0; j < 3; ++j)
      if (!(i % 2 == 1 && j == 1)) cells.push_back({i, j, 0});
  TriMesh m = voxelSurface(cells, subdivisions);
  taubinSmooth(m, 10 * subdivisions);
  return m;
}

TriMesh cube(int subdivisions) {
  TriMesh m = voxelSurface({{0, 0, 0}}, subdivisions);
  for (Vec3& p : m.positions) p -= Vec3(0.5, 0.5, 0.5);
  return m;
}

TriMesh disk(int rings) {
  TriMesh m;
  m.positions.emplace_back(0, 0, 0);
  // Ring r has 6r vertices; consecutive rings are stitched into triangles.
  auto ringStart = [](int r) { return r == 0 ? 0 : 1 + 3 * r * (r - 1); };
  for (int r = 1; r <= rings; ++r)
    for (int k = 0; k < 6 * r; ++k) {
      const double a = 2 * kPi * k / (6 * r);
      m.positions.emplace_back(double(r) / rings * std::cos(a), double(r) / rings * std::sin(a), 0);
    }
  for (int r = 1; r <= rings; ++r) {
    const int nIn = r == 1 ? 1 : 6 * (r - 1), nOut = 6 * r;
    int i = r == 1 ? nIn : 0, o = 0;  // ring 1 is a fan around the centre
    while (i < nIn || o < nOut) {
      const Index vo = ringStart(r) + o % nOut, vo1 = ringStart(r) + (o + 1) % nOut;
      const Index vi = ringStart(r - 1) + i % nIn, vi1 = ringStart(r - 1) + (i + 1) % nIn;
      // Advance on the ring that lags behind in angle.
      const bool outer = i >= nIn || (o < nOut && (o + 1) * nIn <= (i + 1) * nOut);
      if (outer) {
        m.faces.push_back({vi, vo, vo1});
        ++o;
      } else {
        m.faces.push_back({vi, vo, vi1});
        ++i;
      }
    }
  }
  return m;
}

TriMesh cylinder(int nu, int nv) {
  return gridSurface(nu, nv, true, false, [&](double u, double v) {
    const double a = 2 * kPi * u;
    return Vec3(std::cos(a), std::sin(a), 2.0 * v - 1.0);
  });
}

TriMesh perforatedPlate(int holes, int holeCells, int gapCells, int marginCells) {
  const int nx = 2 * marginCells + holes * holeCells + (holes - 1) * gapCells;
  const int ny = 2 * marginCells + holeCells;
  const double cell = 1.0 / nx;
  auto inHole = [&](int i, int j) {  // cell (i, j)
    if (j < marginCells || j >= marginCells + holeCells || i < marginCells) return false;
    const int k = i - marginCells, pitch = holeCells + gapCells;
    return k / pitch < holes && k % pitch < holeCells;
  };
  TriMesh m;
  std::vector<Index> id((nx + 1) * (ny + 1), kInvalid);
  auto vertex = [&](int i, int j) {
    Index& v = id[j * (nx + 1) + i];
    if (v == kInvalid) {
      v = m.numVertices();
      m.positions.emplace_back(i * cell, j * cell, 0);
    }
    return v;
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (inHole(i, j)) continue;
      const Index a = vertex(i, j), b = vertex(i + 1, j), c = vertex(i + 1, j + 1),
                  d = vertex(i, j + 1);
      m.faces.push_back({a, b, c});
      m.faces.push_back({a, c, d});
    }
  return m;
}

// 254 vertices, as in the paper
TriMesh randomSphereBase() {
  return uvSphere(14, 18);
}

TriMesh randomSphere(std::uint64_t seed) {
  TriMesh m = randomSphereBase();
  SplitMix64 rng{seed};
  for (Vec3& p : m.positions) p = Vec3(rng.uniform(), rng.uniform(), rng.uniform());
  return m;
}

std::vector<std::string> names() {
  return {"sphere", "torus",         "genus3",
          "cube",   "disk",          "cylinder",
          "plate",  "random-sphere", "random-sphere-base"};
}

TriMesh byName(const std::string& name, std::uint64_t seed) {
  if (name == "sphere") return sphere();
  if (name == "torus") return torus();
  if (name == "genus3") return genus(3);
  if (name == "cube") return cube();
  if (name == "disk") return disk();
  if (name == "cylinder") return cylinder();
  if (name == "plate") return perforatedPlate();
  if (name == "random-sphere") return randomSphere(seed);
  if (name == "random-sphere-base") return randomSphereBase();
  std::string all;
  for (const auto& n : names()) all += (all.empty() ? "" : ", ") + n;
  throw Error(ErrorCode::Usage, "unknown example '" + name + "' (have: " + all + ")");
}

}  // namespace rmiq::examples
