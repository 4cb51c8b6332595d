// SPDX-License-Identifier: MIT
// The Python module `rmiq` (pybind11): the remesher, the checker and mesh I/O on NumPy arrays.
//   V, F = rmiq.read_mesh("in.obj")          # validated and repaired as by the command line
//   r = rmiq.remesh(V, F, edge_rel=0.05)      # r.valid, r.vertices, r.faces, r.report (dict)
//   rmiq.check(r.vertices, r.faces, V, F)     # the `rmiq check --json` report as a dict
//   rmiq.write_mesh("out.obj", r.vertices, r.faces)
// Errors of the input or the solver raise rmiq.Error, whose `code` is the command line's exit
// code (README: exit codes). The GIL is released while the pipeline runs.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>

#include "cli/stage_log.h"
#include "field/features.h"
#include "mesh/error.h"
#include "mesh/examples.h"
#include "mesh/io.h"
#include "mesh/prepare.h"
#include "param/sizing.h"
#include "remesh/remesh.h"
#include "remesh/report_json.h"
#include "verify/quad_check.h"
#include "verify/report_json.h"

namespace py = pybind11;

namespace rmiq::python {
namespace {

using Positions = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Indices = py::array_t<long long, py::array::c_style | py::array::forcecast>;

std::vector<Vec3> toPositions(const Positions& v, const char* what) {
  if (v.ndim() != 2 || v.shape(1) != 3)
    throw Error(ErrorCode::Usage, std::string(what) + ": expected an (n, 3) array of positions");
  std::vector<Vec3> out(static_cast<size_t>(v.shape(0)));
  auto a = v.unchecked<2>();
  for (py::ssize_t i = 0; i < v.shape(0); ++i) out[i] = Vec3(a(i, 0), a(i, 1), a(i, 2));
  return out;
}

// Faces as an (m, k) integer array: polygons of k corners, indices into `vertices`.
PolyMesh toPolyMesh(const Positions& vertices, const Indices& faces, const char* what) {
  if (faces.ndim() != 2 || faces.shape(1) < 3)
    throw Error(ErrorCode::Usage,
                std::string(what) + ": expected an (m, k) array of vertex indices, k >= 3");
  PolyMesh p;
  p.positions = toPositions(vertices, what);
  const auto n = static_cast<long long>(p.positions.size());
  auto f = faces.unchecked<2>();
  for (py::ssize_t i = 0; i < faces.shape(0); ++i) {
    for (py::ssize_t k = 0; k < faces.shape(1); ++k) {
      const long long c = f(i, k);
      if (c < 0 || c >= n)
        throw Error(ErrorCode::Unreadable, std::string(what) + ": face " + std::to_string(i) +
                                               " refers to vertex " + std::to_string(c) + " of " +
                                               std::to_string(n));
      p.corners.push_back(static_cast<Index>(c));
    }
    p.faceStart.push_back(static_cast<Index>(p.corners.size()));
  }
  return p;
}

PreparedMesh prepareArrays(const Positions& vertices, const Indices& faces) {
  MeshFile file;
  file.path = "input arrays";
  file.format = "array";
  file.mesh = toPolyMesh(vertices, faces, "input arrays");
  return prepareTriMesh(file);
}

py::array_t<double> positionsArray(const std::vector<Vec3>& p) {
  py::array_t<double> out({static_cast<py::ssize_t>(p.size()), py::ssize_t{3}});
  auto a = out.mutable_unchecked<2>();
  for (size_t i = 0; i < p.size(); ++i)
    for (int k = 0; k < 3; ++k) a(static_cast<py::ssize_t>(i), k) = p[i][k];
  return out;
}

// (m, k) when every face has k corners (pure quads: (m, 4)); otherwise a list of lists.
py::object facesObject(const PolyMesh& p) {
  const Index m = p.numFaces();
  const Index k = m > 0 ? p.degree(0) : 4;
  bool uniform = true;
  for (Index f = 0; f < m; ++f) uniform = uniform && p.degree(f) == k;
  if (!uniform) {
    py::list faces;
    for (Index f = 0; f < m; ++f) {
      py::list face;
      for (Index i = 0; i < p.degree(f); ++i) face.append(p.face(f)[i]);
      faces.append(face);
    }
    return std::move(faces);
  }
  py::array_t<long long> out({static_cast<py::ssize_t>(m), static_cast<py::ssize_t>(k)});
  auto a = out.mutable_unchecked<2>();
  for (Index f = 0; f < m; ++f)
    for (Index i = 0; i < k; ++i) a(f, i) = p.face(f)[i];
  return std::move(out);
}

py::array_t<long long> trianglesArray(const TriMesh& m) {
  py::array_t<long long> out({static_cast<py::ssize_t>(m.numFaces()), py::ssize_t{3}});
  auto a = out.mutable_unchecked<2>();
  for (Index f = 0; f < m.numFaces(); ++f)
    for (int i = 0; i < 3; ++i) a(f, i) = m.faces[f][i];
  return out;
}

py::object toPython(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

struct Result {
  bool valid = false;
  std::string message;
  py::array_t<double> vertices;
  py::object faces;
  py::object report;
  // The integer-grid map M_int (what `--write-map` writes): M_-'s triangles with their
  // parameter points, one per corner.
  py::array_t<double> mapVertices;
  py::array_t<long long> mapFaces;
  py::array_t<double> mapUv;  // (m, 3, 2): corner i of face f at mapUv[f, i]
};

Result remeshArrays(const Positions& vertices, const Indices& faces, double edgeRel, double edge,
                    double quads, bool layout, std::optional<double> alpha, bool features,
                    std::optional<double> featureAngle, std::optional<Positions> field,
                    std::optional<py::array_t<double, py::array::forcecast>> sizing,
                    std::optional<Indices> featureEdges, bool localSizing, bool foldRefinement,
                    double finerTargetAbove, double dipoleTargetFraction, double timeLimit,
                    std::uint64_t seed, bool verbose) {
  const PreparedMesh prepared = prepareArrays(vertices, faces);
  remesh::RemeshOptions o = remesh::frontEndDefaults();
  if (field) o.userField = toPositions(*field, "field");  // per face; prepare keeps the faces
  if (sizing) {
    const py::buffer_info b = sizing->request();
    if (b.ndim != 1) throw Error(ErrorCode::Usage, "sizing: expected one length per vertex");
    const double* p = static_cast<const double*>(b.ptr);
    o.sizing.vertexSizing =
        param::mapVertexSizing(std::vector<double>(p, p + b.shape[0]), prepared.fileVertex,
                               prepared.summary.fileVertices, "sizing");
  }
  if (featureEdges) {
    if (featureEdges->ndim() != 2 || featureEdges->shape(1) != 2)
      throw Error(ErrorCode::Usage, "feature_edges: expected a (k, 2) array of vertex indices");
    std::vector<std::array<Index, 2>> pairs;
    auto e = featureEdges->unchecked<2>();
    for (py::ssize_t i = 0; i < featureEdges->shape(0); ++i) {
      for (int k = 0; k < 2; ++k)
        if (e(i, k) < 0 || e(i, k) >= prepared.summary.fileVertices)
          throw Error(ErrorCode::Mismatch, "feature_edges: pair " + std::to_string(i) +
                                               " refers to vertex " + std::to_string(e(i, k)));
      pairs.push_back({static_cast<Index>(e(i, 0)), static_cast<Index>(e(i, 1))});
    }
    o.userFeatureEdges = field::mapFileVertexPairs(pairs, prepared.fileVertex);
  }
  o.sizing.edgeRel = layout ? remesh::kLayoutEdgeRel : edgeRel;
  o.sizing.edgeLength = edge;
  o.targetQuads = quads;
  o.alpha = alpha ? *alpha : layout ? remesh::kLayoutAlpha : o.alpha;
  o.features.detectSharpEdges = features;
  if (featureAngle) o.features.featureAngleDeg = *featureAngle;
  o.localSizing.enabled = localSizing;
  o.refineAroundFolds = foldRefinement;
  if (!(finerTargetAbove >= 0))
    throw Error(ErrorCode::Usage, "finer_target_above: expected a number >= 0");
  o.finerTargetAboveScale = finerTargetAbove;
  if (!(dipoleTargetFraction >= 0))
    throw Error(ErrorCode::Usage, "dipole_target_fraction: expected a number >= 0");
  o.dipoleTargetFraction = dipoleTargetFraction;
  o.miqp.timeLimit = timeLimit;
  o.seed = seed;
  cli::StageLog log(!verbose);  // the command line's stage lines and "stages" list
  o.onStage = [&log](const std::string& name, double s) { log.record(name, s); };
  remesh::RemeshResult r;
  {
    py::gil_scoped_release unlocked;
    r = remesh::remesh(prepared.mesh, o);
  }
  nlohmann::json j = remesh::toJson(r, prepared.summary);
  j["stages"] = log.json();
  j["total_seconds"] = log.totalSeconds();
  Result out;
  out.valid = r.valid;
  out.message = r.message;
  out.vertices = positionsArray(r.quads.positions);
  out.faces = facesObject(r.quads);
  out.report = toPython(j);
  out.mapVertices = positionsArray(r.integerMap.mesh.positions);
  out.mapFaces = trianglesArray(r.integerMap.mesh);
  // No map (the search found none): no rows, rather than rows of uninitialised values.
  const auto m = static_cast<py::ssize_t>(r.integerMap.uv.size() / 3);
  out.mapUv = py::array_t<double>({m, py::ssize_t{3}, py::ssize_t{2}});
  auto uv = out.mapUv.mutable_unchecked<3>();
  for (py::ssize_t f = 0; f < m; ++f)
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 2; ++k) uv(f, i, k) = r.integerMap.uv[3 * f + i][k];
  return out;
}

py::object checkArrays(const Positions& vertices, const Indices& faces,
                       std::optional<Positions> refVertices, std::optional<Indices> refFaces,
                       std::uint64_t seed) {
  if (refVertices.has_value() != refFaces.has_value())
    throw Error(ErrorCode::Usage, "check: give both reference_vertices and reference_faces");
  const PolyMesh q = toPolyMesh(vertices, faces, "quad mesh");
  std::optional<PreparedMesh> ref;
  if (refVertices) ref = prepareArrays(*refVertices, *refFaces);
  verify::QuadCheckOptions qo;
  qo.seed = seed;
  verify::QuadCheckReport r;
  {
    py::gil_scoped_release unlocked;
    r = verify::checkQuadMesh(q, ref ? &ref->mesh : nullptr, qo);
  }
  nlohmann::json j = verify::toJson(r);
  j["valid"] = r.valid;  // = verdict.valid_quad_mesh, at the top for convenience
  j["reasons"] = r.reasons;
  if (ref) j["input"] = verify::toJson(ref->summary);
  return toPython(j);
}

}  // namespace
}  // namespace rmiq::python

PYBIND11_MODULE(rmiq, m) {
  using namespace rmiq::python;
  m.doc() =
      "rmiq: reliable quad meshing with integer-grid maps (Bommes et al. 2013). Every result "
      "is verified: valid is True only for a pure-quad manifold mesh on the input surface with "
      "the input's topology.";
  static py::exception<rmiq::Error> error(m, "Error", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const rmiq::Error& e) {
      py::object instance = py::handle(error.ptr())(e.what());  // an instance, not raised yet
      instance.attr("code") = rmiq::exitCode(e.code());
      instance.attr("kind") = rmiq::errorName(e.code());
      PyErr_SetObject(error.ptr(), instance.ptr());
    }
  });

  py::class_<Result>(m, "RemeshResult", "The verified result of rmiq.remesh")
      .def_readonly("valid", &Result::valid, "True: pure quads, manifold, input's topology")
      .def_readonly("message", &Result::message, "Why not, when valid is False")
      .def_readonly("vertices", &Result::vertices, "(n, 3) float64, on the input surface")
      .def_readonly("faces", &Result::faces, "(m, 4) int64 when pure quad")
      .def_readonly("report", &Result::report, "The --report JSON of `rmiq remesh`, as a dict")
      .def_readonly("map_vertices", &Result::mapVertices,
                    "The integer-grid map's mesh M_- (n, 3) (what --write-map writes)")
      .def_readonly("map_faces", &Result::mapFaces, "Its triangles (m, 3)")
      .def_readonly("map_uv", &Result::mapUv,
                    "(m, 3, 2): the parameter point of corner i of triangle f; integer iso-lines "
                    "are the quad edges")
      .def("__repr__", [](const Result& r) {
        return std::string("<rmiq.RemeshResult ") + (r.valid ? "valid" : "INVALID") + ", " +
               std::to_string(r.vertices.shape(0)) + " vertices>";
      });

  m.def("remesh", &remeshArrays, py::arg("vertices"), py::arg("faces"), py::kw_only(),
        py::arg("edge_rel") = 0.025, py::arg("edge") = 0.0, py::arg("quads") = 0.0,
        py::arg("layout") = false, py::arg("alpha") = py::none(), py::arg("features") = true,
        py::arg("feature_angle") = py::none(), py::arg("field") = py::none(),
        py::arg("sizing") = py::none(), py::arg("feature_edges") = py::none(),
        py::arg("local_sizing") = true, py::arg("fold_refinement") = true,
        py::arg("finer_target_above") = 4.0, py::arg("dipole_target_fraction") = 0.5,
        py::arg("time_limit") = 30.0, py::arg("seed") = 1, py::arg("verbose") = false,
        "Triangle mesh (vertices (n, 3), faces (m, 3)) -> verified quad mesh. The options are "
        "those of `rmiq remesh`: edge_rel (x bounding-box diagonal), edge (absolute; overrides "
        "edge_rel), quads (approximate count; overrides both), layout (edge_rel 0.2, alpha 0.1), "
        "alpha (0.5: isotropic), features (detect sharp edges), feature_angle (degrees), "
        "field ((m, 3): a cross direction per face instead of the smoothest field), sizing "
        "((n,): target edge length per vertex), feature_edges ((k, 2) vertex pairs kept as "
        "quad edges), local_sizing (False: never refine the target around holes too small or too "
        "close for it), fold_refinement (False: no run with the target refined around quads that "
        "folded at some scale), finer_target_above (a result valid only on a grid this many times "
        "finer is tried at a target sqrt of that finer; 0: never), dipole_target_fraction "
        "(opposite cones closer than this fraction of "
        "the target edge length cancel; 0: only those 2 edges apart), time_limit (seconds of the "
        "search), seed (of the sampled distances), verbose (stage lines on stderr). Bad input "
        "raises rmiq.Error.");
  m.def("check", &checkArrays, py::arg("vertices"), py::arg("faces"),
        py::arg("reference_vertices") = py::none(), py::arg("reference_faces") = py::none(),
        py::kw_only(), py::arg("seed") = 1,
        "Verify a polygon mesh (faces (m, k)), optionally against its reference triangle mesh: "
        "the report of `rmiq check --json` as a dict (key 'valid', 'reasons').");
  m.def(
      "read_mesh",
      [](const std::string& path) {
        const rmiq::PreparedMesh p = rmiq::prepareTriMesh(rmiq::readMeshFile(path));
        return py::make_tuple(positionsArray(p.mesh.positions), trianglesArray(p.mesh));
      },
      py::arg("path"),
      "Read a triangle mesh (.obj .off .ply .stl), validated and repaired as by `rmiq remesh` "
      "(duplicate vertices merged): (vertices (n, 3), faces (m, 3)).");
  m.def(
      "write_mesh",
      [](const std::string& path, const Positions& vertices, const Indices& faces) {
        rmiq::writePolyMesh(path, toPolyMesh(vertices, faces, path.c_str()));
      },
      py::arg("path"), py::arg("vertices"), py::arg("faces"),
      "Write a polygon mesh (.obj or .off; a temporary file renamed, so nothing partial).");
  m.def(
      "example",
      [](const std::string& name, std::uint64_t seed) {
        const rmiq::TriMesh t = rmiq::examples::byName(name, seed);
        return py::make_tuple(positionsArray(t.positions), trianglesArray(t));
      },
      py::arg("name"), py::arg("seed") = 1,
      "A built-in triangle mesh (see example_names()): (vertices, faces).");
  m.def("example_names", &rmiq::examples::names, "Names of the built-in meshes");
}
