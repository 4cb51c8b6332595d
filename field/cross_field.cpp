// SPDX-License-Identifier: MIT
#include "field/cross_field.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <complex>
#include <cstdint>

#include "field/field_geometry.h"
#include "field/smallest_eigenvector.h"
#include "mesh/error.h"

#ifdef RMIQ_HAVE_CHOLMOD
#include "solver/split_cholesky.h"
#endif

namespace rmiq::field {
namespace {

using Complex = std::complex<double>;
using SpMat = Eigen::SparseMatrix<Complex>;
using CVec = Eigen::VectorXcd;

// Relative diagonal shift that keeps the factorization definite on components whose
// connection has trivial holonomy (flat tori, unconstrained flat disks).
constexpr double kShiftRel = 1e-8;
// A user direction whose tangential part is below this fraction of its length (within ~0.06
// degrees of the face normal) carries no usable tangent information.
constexpr double kMinTangentFraction = 1e-3;

// Per-face target q_f = c_f e^{4 i psi_f}, psi_f the direction of maximal principal curvature.
// Shape operator per face: least-squares fit to the differences of area-weighted vertex
// normals along its three edges (Rusinkiewicz 2004), then smoothed once (faces -> vertices ->
// faces, area weighted, as 3D tensors). Confidence c_f = min(1, |k1 - k2| / rms |k1 - k2|):
// near-umbilic or flat regions, where the directions are noise, pull weakly.
std::vector<Complex> curvatureTargets(const TriMesh& mesh, const FieldGeometry& geo) {
  const Index nf = mesh.numFaces(), nv = mesh.numVertices();
  std::vector<Vec3> vn(nv, Vec3::Zero());
  for (Index f = 0; f < nf; ++f)
    for (Index v : mesh.faces[f]) vn[v] += geo.area[f] * geo.normal[f];
  for (Vec3& n : vn) n.normalize();
  std::vector<Eigen::Matrix3d> faceT(nf);
  for (Index f = 0; f < nf; ++f) {
    Eigen::Matrix3d N = Eigen::Matrix3d::Zero();  // unknowns (s11, s12, s22)
    Eigen::Vector3d r = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) {
      const Index a = mesh.faces[f][i], b = mesh.faces[f][(i + 1) % 3];
      const Vec3 e = mesh.positions[b] - mesh.positions[a], dn = vn[b] - vn[a];
      const double x = e.dot(geo.e1[f]), y = e.dot(geo.e2[f]);
      const double nx = dn.dot(geo.e1[f]), ny = dn.dot(geo.e2[f]);
      // rows: [x y 0] s = nx, [0 x y] s = ny
      const Eigen::Vector3d r1(x, y, 0), r2(0, x, y);
      N += r1 * r1.transpose() + r2 * r2.transpose();
      r += nx * r1 + ny * r2;
    }
    const Eigen::Vector3d sv = N.ldlt().solve(r);
    Eigen::Matrix<double, 3, 2> E;
    E << geo.e1[f], geo.e2[f];
    Eigen::Matrix2d S;
    S << sv(0), sv(1), sv(1), sv(2);
    faceT[f] = E * S * E.transpose();
    if (!faceT[f].allFinite()) faceT[f].setZero();
  }
  std::vector<Eigen::Matrix3d> vertT(nv, Eigen::Matrix3d::Zero());
  std::vector<double> vertA(nv, 0.0);
  for (Index f = 0; f < nf; ++f)
    for (Index v : mesh.faces[f]) {
      vertT[v] += geo.area[f] * faceT[f];
      vertA[v] += geo.area[f];
    }
  std::vector<double> aniso(nf, 0.0), psi(nf, 0.0);
  double sum2 = 0, area = 0;
  for (Index f = 0; f < nf; ++f) {
    Eigen::Matrix3d T = Eigen::Matrix3d::Zero();
    for (Index v : mesh.faces[f]) T += vertT[v] / std::max(vertA[v], 1e-300);
    Eigen::Matrix<double, 3, 2> E;
    E << geo.e1[f], geo.e2[f];
    const Eigen::Matrix2d S = E.transpose() * T * E / 3.0;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(0.5 * (S + S.transpose()));
    const double k1 = es.eigenvalues()(0), k2 = es.eigenvalues()(1);
    const Eigen::Vector2d d = es.eigenvectors().col(1);
    aniso[f] = std::isfinite(k2 - k1) ? std::abs(k2 - k1) : 0.0;
    psi[f] = std::atan2(d(1), d(0));
    sum2 += geo.area[f] * aniso[f] * aniso[f];
    area += geo.area[f];
  }
  const double rms = area > 0 ? std::sqrt(sum2 / area) : 0.0;
  std::vector<Complex> q(nf, Complex(0));
  if (!(rms > 0)) return q;
  for (Index f = 0; f < nf; ++f)
    if (std::isfinite(psi[f])) q[f] = std::polar(std::min(1.0, aniso[f] / rms), 4 * psi[f]);
  return q;
}

// Deterministic start vector for inverse iteration.
Complex startValue(Index f) {
  std::uint64_t z = static_cast<std::uint64_t>(f) * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return std::polar(1.0, double(z >> 11) * 0x1.0p-53 * 2 * kPi);
}

template <class Solver>
bool factorize(Solver& solver, const SpMat& A) {
  solver.compute(A);
  return solver.info() == Eigen::Success;
}
#ifdef RMIQ_HAVE_CHOLMOD
bool factorize(solver::SplitCholesky<Complex>& solver, const SpMat& A) {
  return solver.factorize(A);
}
#endif

struct System {
  SpMat A;                      // free-face block, shifted
  CVec b;                       // right-hand side from constraints and curvature targets
  CVec mass;                    // normalized face areas of the free faces
  std::vector<char> eigenFace;  // free face in a component that needs inverse iteration
};

}  // namespace

CrossField computeCrossField(const TriMesh& mesh, const Connectivity& conn,
                             const FeatureGraph& features, const CrossFieldOptions& options) {
  return computeCrossField(mesh, conn, computeFieldGeometry(mesh, conn), features, options);
}

CrossField computeCrossField(const TriMesh& mesh, const Connectivity& conn,
                             const FieldGeometry& geo, const FeatureGraph& features,
                             const CrossFieldOptions& options) {
  const Index nf = mesh.numFaces();
  CrossField out;
  out.angle.assign(nf, 0.0);
  out.constrained.assign(nf, 0);

  // Hard constraints: the longest feature edge of the face (ties: lowest corner).
  std::vector<Complex> z(nf, Complex(0));
  if (options.alignToFeatures) {
    for (Index f = 0; f < nf; ++f) {
      double best = -1;
      for (int i = 0; i < 3; ++i) {
        const Index h = 3 * f + i;
        if (!features.isFeatureEdge[conn.edge(h)]) continue;
        const double len =
            (mesh.positions[conn.to(h)] - mesh.positions[conn.from(h)]).squaredNorm();
        if (len > best) {
          best = len;
          out.angle[f] = geo.alpha[h];
        }
      }
      if (best >= 0) {
        out.constrained[f] = 1;
        z[f] = std::polar(1.0, 4 * out.angle[f]);
      }
    }
  }

  // Free faces and their components (dual graph over interior edges).
  std::vector<Index> freeId(nf, kInvalid);
  Index nFree = 0;
  for (Index f = 0; f < nf; ++f)
    if (!out.constrained[f]) freeId[f] = nFree++;
  if (nFree == 0) {
    out.solver = "constraints-only";
    return out;
  }
  std::vector<Index> comp(nf, kInvalid);
  std::vector<char> compConstrained;
  {
    std::vector<Index> stack;
    for (Index s = 0; s < nf; ++s) {
      if (comp[s] != kInvalid) continue;
      const Index c = static_cast<Index>(compConstrained.size());
      compConstrained.push_back(0);
      comp[s] = c;
      stack.push_back(s);
      while (!stack.empty()) {
        const Index f = stack.back();
        stack.pop_back();
        if (out.constrained[f]) compConstrained[c] = 1;
        for (int i = 0; i < 3; ++i) {
          const Index o = conn.opposite(3 * f + i);
          if (o == kInvalid) continue;
          const Index g = Connectivity::face(o);
          if (comp[g] == kInvalid) {
            comp[g] = c;
            stack.push_back(g);
          }
        }
      }
    }
  }
  double meanArea = 0;
  for (double a : geo.area) meanArea += a;
  meanArea /= nf;

  std::vector<Complex> q;
  const bool curvature = options.curvatureWeight > 0;
  if (curvature) q = curvatureTargets(mesh, geo);

  // Assemble the free block, lower triangle plus diagonal (Hermitian).
  System sys;
  sys.b = CVec::Zero(nFree);
  sys.mass.resize(nFree);
  sys.eigenFace.assign(nFree, 0);
  std::vector<double> diag(nFree, 0.0);
  std::vector<Eigen::Triplet<Complex>> trip;
  trip.reserve(static_cast<size_t>(nFree) * 3);
  for (Index h = 0; h < 3 * nf; ++h) {
    const Index o = conn.opposite(h);
    if (o == kInvalid || o < h) continue;
    const Index i = Connectivity::face(h), j = Connectivity::face(o);
    const double len2 = (mesh.positions[conn.to(h)] - mesh.positions[conn.from(h)]).squaredNorm();
    const double w = 3 * len2 / (geo.area[i] + geo.area[j]);
    const Complex omega = std::polar(1.0, 4 * geo.transport[h]);  // z_j ~ omega z_i
    const Index fi = freeId[i], fj = freeId[j];
    if (fi != kInvalid) diag[fi] += w;
    if (fj != kInvalid) diag[fj] += w;
    if (fi != kInvalid && fj != kInvalid) {
      // z^H A z contains conj(z_j) A_ji z_i with A_ji = -w omega.
      if (fj > fi)
        trip.emplace_back(fj, fi, -w * omega);
      else
        trip.emplace_back(fi, fj, -w * std::conj(omega));
    } else if (fi != kInvalid) {
      sys.b[fi] += w * std::conj(omega) * z[j];
    } else if (fj != kInvalid) {
      sys.b[fj] += w * omega * z[i];
    }
  }
  double traceA = 0, traceM = 0;
  for (Index f = 0; f < nf; ++f) {
    const Index k = freeId[f];
    if (k == kInvalid) continue;
    const double m = geo.area[f] / meanArea;
    sys.mass[k] = m;
    traceA += diag[k];
    traceM += m;
    if (curvature) {
      diag[k] += options.curvatureWeight * m;
      sys.b[k] += options.curvatureWeight * m * q[f];
    } else if (!compConstrained[comp[f]]) {
      sys.eigenFace[k] = 1;
    }
  }
  const double shift = kShiftRel * (traceM > 0 ? traceA / traceM : 1.0);
  for (Index k = 0; k < nFree; ++k) trip.emplace_back(k, k, diag[k] + shift * sys.mass[k].real());
  sys.A.resize(nFree, nFree);
  sys.A.setFromTriplets(trip.begin(), trip.end());
  trip.clear();
  trip.shrink_to_fit();

  bool anyEigen = false, allEigen = true;
  for (char e : sys.eigenFace) anyEigen = anyEigen || e, allEigen = allEigen && e;
  const bool lobpcg = allEigen && options.lobpcg;

  auto run = [&](auto& solver) {
    if (!factorize(solver, sys.A))
      throw Error(ErrorCode::SolverFailure,
                  "cross field: factorization of the smoothness matrix failed");
    // Without constraints (b = 0) the iterations below overwrite x: no solve for it (LOBPCG
    // runs only then).
    const bool overwritten = anyEigen && options.maxInverseIterations > 0 && sys.b.isZero(0);
    CVec x = lobpcg || overwritten ? CVec::Zero(nFree) : CVec(solver.solve(sys.b));
    if (anyEigen) {
      CVec y = CVec::Zero(nFree);
      for (Index k = 0; k < nFree; ++k)
        if (sys.eigenFace[k]) y[k] = startValue(k);
      auto normalize = [&](CVec& v) {
        double n2 = 0;
        for (Index k = 0; k < nFree; ++k)
          if (sys.eigenFace[k]) n2 += sys.mass[k].real() * std::norm(v[k]);
        const double s = n2 > 0 ? 1.0 / std::sqrt(n2) : 1.0;
        for (Index k = 0; k < nFree; ++k)
          if (sys.eigenFace[k]) v[k] *= s;
      };
      normalize(y);
      // Rayleigh quotient of the eigen part: the field's smoothness energy per unit area. It
      // converges much faster than the iterate itself when the eigengap is small.
      const SpMat Afull = sys.A.selfadjointView<Eigen::Lower>();
      auto rayleigh = [&](const CVec& v) {
        const CVec Av = Afull * v;
        double num = 0, den = 0;
        for (Index k = 0; k < nFree; ++k)
          if (sys.eigenFace[k]) {
            num += (std::conj(v[k]) * Av[k]).real();
            den += sys.mass[k].real() * std::norm(v[k]);
          }
        return den > 0 ? num / den : 0.0;
      };
      if (lobpcg) {
        // One unconstrained component (a closed surface without features): LOBPCG.
        EigenvectorOptions eo;
        eo.maxIterations = options.maxInverseIterations;
        eo.tolerance = options.inverseIterationTol;
        const Eigenvector ev = smallestEigenvector(
            Afull, sys.mass.real(), [&](const CVec& r) { return CVec(solver.solve(r)); }, y, eo);
        x = ev.z;
        out.inverseIterations = ev.iterations;
        out.eigenMethod = "lobpcg";
      } else {
        out.eigenMethod = "inverse-iteration";
        double lambda = rayleigh(y);
        for (int it = 0; it < options.maxInverseIterations; ++it) {
          CVec rhs = sys.b;
          for (Index k = 0; k < nFree; ++k)
            if (sys.eigenFace[k]) rhs[k] = sys.mass[k] * y[k];
          x = solver.solve(rhs);
          normalize(x);
          for (Index k = 0; k < nFree; ++k)
            if (sys.eigenFace[k]) y[k] = x[k];
          out.inverseIterations = it + 1;
          const double next = rayleigh(y);
          const bool done = std::abs(lambda - next) <= options.inverseIterationTol * std::abs(next);
          lambda = next;
          if (done) break;
        }
      }
    }
    for (Index f = 0; f < nf; ++f) {
      const Index k = freeId[f];
      if (k != kInvalid) out.angle[f] = std::arg(x[k]) / 4;
    }
  };
#ifdef RMIQ_HAVE_CHOLMOD
  if (options.useCholmod) {
    // Two parts on two threads for large meshes (solver/split_cholesky.h); AMD orderings.
    solver::SplitCholesky<Complex> solver(options.cholesky);
    if (!solver.analyzePattern(sys.A))
      throw Error(ErrorCode::SolverFailure,
                  "cross field: analysis of the smoothness matrix failed");
    out.solver = solver.separatorSize() > 0 ? "cholmod-supernodal-split" : "cholmod-supernodal";
    run(solver);
    return out;
  }
#endif
  Eigen::SimplicialLDLT<SpMat, Eigen::Lower> solver;
  out.solver = "simplicial-ldlt";
  run(solver);
  return out;
}

CrossField crossFieldFromDirections(const TriMesh& mesh, const std::vector<Vec3>& directions) {
  const Index nf = mesh.numFaces();
  if (static_cast<Index>(directions.size()) != nf)
    throw Error(ErrorCode::Mismatch, "cross field has " + std::to_string(directions.size()) +
                                         " directions, the mesh has " + std::to_string(nf) +
                                         " faces");
  CrossField out;
  out.angle.resize(nf);
  out.constrained.assign(nf, 0);
  out.solver = "user";
  for (Index f = 0; f < nf; ++f) {
    const Eigen::Matrix3d F = faceFrame(mesh, f);
    const Vec3 e1 = F.col(0), e2 = F.col(1);
    const Vec3& d = directions[f];
    const double x = d.dot(e1), y = d.dot(e2), len = d.norm();
    if (!(len > 0) || !std::isfinite(len) || std::hypot(x, y) < kMinTangentFraction * len)
      throw Error(ErrorCode::Mismatch, "cross field: the direction of face " + std::to_string(f) +
                                           " is zero, not finite or normal to the face");
    out.angle[f] = std::atan2(y, x);
  }
  return out;
}

std::vector<Vec3> fieldDirections(const TriMesh& mesh, const CrossField& field) {
  std::vector<Vec3> d(mesh.numFaces());
  for (Index f = 0; f < mesh.numFaces(); ++f) {
    const Eigen::Matrix3d F = faceFrame(mesh, f);
    d[f] = std::cos(field.angle[f]) * F.col(0) + std::sin(field.angle[f]) * F.col(1);
  }
  return d;
}

double maxFeatureMisalignment(const TriMesh& mesh, const Connectivity& conn,
                              const FeatureGraph& features, const CrossField& field,
                              bool allEdges) {
  const FieldGeometry geo = computeFieldGeometry(mesh, conn);
  double worst = 0;
  for (Index f = 0; f < mesh.numFaces(); ++f) {
    double best = -1, face = 0;
    for (int i = 0; i < 3; ++i) {
      const Index h = 3 * f + i;
      if (!features.isFeatureEdge[conn.edge(h)]) continue;
      const double x = field.angle[f] - geo.alpha[h];
      const double dev = std::abs(x - double(nearestQuarter(x)) * kHalfPi);
      best = best < 0 ? dev : std::min(best, dev);
      face = std::max(face, dev);
    }
    if (best >= 0) worst = std::max(worst, allEdges ? face : best);
  }
  return worst;
}

}  // namespace rmiq::field
