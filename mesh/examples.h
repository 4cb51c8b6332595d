// SPDX-License-Identifier: MIT
// Built-in meshes for tests, benchmarks and the README (`rmiq example NAME`).
// Each is a clean manifold triangle mesh with known topology.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mesh/meshes.h"

namespace rmiq::examples {

TriMesh sphere(int subdivisions = 3);                                     // icosphere, chi = 2
TriMesh torus(int nu = 48, int nv = 24, double R = 1.0, double r = 0.4);  // chi = 0
// A smoothed plate with `holes` holes (genus = holes), chi = 2 - 2*holes.
TriMesh genus(int holes = 3, int subdivisions = 4);
TriMesh cube(int subdivisions = 8);          // sharp 90 degree edges, chi = 2
TriMesh disk(int rings = 12);                // flat unit disk, chi = 1, one boundary loop
TriMesh cylinder(int nu = 32, int nv = 16);  // open tube, chi = 0, two boundary loops
// A flat rectangular plate with a row of `holes` square holes of `holeCells` x `holeCells`
// grid cells, `gapCells` apart and `marginCells` from the rim (chi = 1 - holes, holes + 1
// boundary loops): holes closer together than a coarse quad, as the windows of plane_holes.
TriMesh perforatedPlate(int holes = 5, int holeCells = 6, int gapCells = 2, int marginCells = 6);
// Paper Fig. 7: the connectivity of a 254-vertex sphere with every vertex placed uniformly at
// random in the unit cube. Deterministic for a seed on every platform.
TriMesh randomSphere(std::uint64_t seed = 1);
// The sphere randomSphere moves the vertices of: the UV sphere with 14 rings of 18 vertices and
// two poles (unit radius), the same vertex and face order for every seed. The paper maps the
// quad mesh of a random sphere back onto it to inspect the result
// (RemeshOptions::inspectionSurface).
TriMesh randomSphereBase();

// A scan-like sphere: the icosphere with every vertex moved radially by a random fraction in
// [-amplitude, amplitude] of the radius. Its "sharp" edges are noise in short broken pieces,
// like those of a scanned surface. Deterministic for a seed on every platform.
TriMesh noisySphere(int subdivisions = 4, double amplitude = 0.02, std::uint64_t seed = 1);

std::vector<std::string> names();  // "sphere", "torus", ...
// By name with default parameters; throws Error(Usage) for an unknown name.
TriMesh byName(const std::string& name, std::uint64_t seed = 1);

}  // namespace rmiq::examples
