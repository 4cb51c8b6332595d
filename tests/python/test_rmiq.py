# SPDX-License-Identifier: MIT
"""The Python module rmiq: remeshing arrays end to end, the checker, I/O and errors."""
import os
import tempfile
import unittest

import numpy as np

import rmiq


def euler_characteristic(vertices, faces):
    """V - E + F of a polygon mesh given as an (m, k) index array (used vertices only)."""
    faces = np.asarray(faces)
    k = faces.shape[1]
    edges = np.stack([faces, np.roll(faces, -1, axis=1)], axis=2).reshape(-1, 2)
    edges = np.unique(np.sort(edges, axis=1), axis=0)
    used = np.unique(faces)
    return len(used) - len(edges) + len(faces)


def uv_sphere(rings=16, segments=32):
    """A closed sphere built here: a latitude-longitude grid with two pole vertices."""
    verts = [(0.0, 0.0, 1.0)]
    for i in range(1, rings):
        t = np.pi * i / rings
        for j in range(segments):
            p = 2 * np.pi * j / segments
            verts.append((np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)))
    verts.append((0.0, 0.0, -1.0))
    south = len(verts) - 1
    ring = lambda i, j: 1 + (i - 1) * segments + j % segments
    faces = []
    for j in range(segments):
        faces.append((0, ring(1, j), ring(1, j + 1)))
        faces.append((south, ring(rings - 1, j + 1), ring(rings - 1, j)))
    for i in range(1, rings - 1):
        for j in range(segments):
            a, b = ring(i, j), ring(i, j + 1)
            c, d = ring(i + 1, j), ring(i + 1, j + 1)
            faces.append((a, c, d))
            faces.append((a, d, b))
    return np.array(verts), np.array(faces)


class RemeshArrays(unittest.TestCase):
    def assert_valid_quads(self, r, chi):
        self.assertTrue(r.valid, r.message)
        self.assertEqual(r.faces.shape[1], 4)
        self.assertEqual(r.vertices.shape[1], 3)
        self.assertEqual(euler_characteristic(r.vertices, r.faces), chi)
        self.assertTrue(r.report["valid"])
        self.assertEqual(r.report["quad_mesh"]["quads"], len(r.faces))
        self.assertEqual(r.report["quad_mesh"]["flipped"], 0)
        self.assertEqual(r.report["quad_mesh"]["folded"], 0)

    def test_sphere_built_here_is_remeshed_valid_with_euler_characteristic_2(self):
        V, F = uv_sphere()
        r = rmiq.remesh(V, F, edge_rel=0.1)
        self.assert_valid_quads(r, 2)
        # Every quad vertex lies on the input surface (the unit sphere's chords: radius <= 1).
        radius = np.linalg.norm(r.vertices, axis=1)
        self.assertLessEqual(radius.max(), 1 + 1e-9)
        self.assertGreater(radius.min(), 0.95)
        # The independent check agrees with the remesher's verdict.
        c = rmiq.check(r.vertices, r.faces, V, F)
        self.assertTrue(c["valid"], c.get("reasons"))

    def test_torus_fine_and_layout(self):
        V, F = rmiq.example("torus")
        fine = rmiq.remesh(V, F, edge_rel=0.05)
        self.assert_valid_quads(fine, 0)
        coarse = rmiq.remesh(V, F, layout=True)
        self.assert_valid_quads(coarse, 0)
        self.assertLess(len(coarse.faces), len(fine.faces))
        self.assertGreater(coarse.report["size"]["requested_edge_length"],
                           fine.report["size"]["requested_edge_length"])
        names = [s["name"] for s in fine.report["stages"]]
        self.assertIn("field", names)
        self.assertIn("check-quads", names)

    def test_integer_grid_map_arrays(self):
        V, F = rmiq.example("genus3")
        r = rmiq.remesh(V, F, edge_rel=0.1)
        self.assert_valid_quads(r, -4)
        m = len(r.map_faces)
        self.assertEqual(r.map_uv.shape, (m, 3, 2))
        self.assertEqual(r.map_faces.max() + 1, len(r.map_vertices))
        # No triangle of the map is flipped in parameter space.
        uv = r.map_uv
        e1, e2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
        self.assertGreater((e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]).min(), 0)
        self.assertEqual(r.report["map"]["flipped"], 0)
        self.assertTrue(r.report["map"]["valid"])

    def test_quads_option_sets_the_size(self):
        V, F = rmiq.example("torus")
        r = rmiq.remesh(V, F, quads=400)
        self.assert_valid_quads(r, 0)
        self.assertAlmostEqual(r.report["size"]["requested_quads"], 400, delta=1)

    def test_torus_with_its_principal_field_has_no_cones(self):
        V, F = rmiq.example("torus")  # around the z axis
        c = V[F].mean(axis=1)
        field = np.stack([-c[:, 1], c[:, 0], np.zeros(len(c))], axis=1)  # along the big circles
        r = rmiq.remesh(V, F, edge_rel=0.1, field=field)
        self.assert_valid_quads(r, 0)
        self.assertEqual(r.report["cones"], 0)
        # On a torus without cones every quad vertex is regular.
        self.assertEqual(r.report["quad_mesh"]["irregular_vertices"], 0)

    def test_sizing_per_vertex(self):
        V, F = rmiq.example("torus")
        h = 0.1
        coarse = rmiq.remesh(V, F, sizing=np.full(len(V), h))
        fine = rmiq.remesh(V, F, sizing=np.full(len(V), h / 2))
        self.assert_valid_quads(coarse, 0)
        self.assert_valid_quads(fine, 0)
        self.assertEqual(coarse.report["energy"], "E3")
        self.assertGreater(len(fine.faces), 2.5 * len(coarse.faces))
        with self.assertRaises(rmiq.Error) as ctx:
            rmiq.remesh(V, F, sizing=np.full(len(V) - 1, h))
        self.assertEqual(ctx.exception.code, 14)

    def test_local_sizing_around_close_holes(self):
        V, F = rmiq.example("plate")  # five square holes 0.04 apart, 6 boundary loops
        refined = rmiq.remesh(V, F, edge_rel=0.2, time_limit=5)
        uniform = rmiq.remesh(V, F, edge_rel=0.2, time_limit=5, local_sizing=False)
        self.assert_valid_quads(refined, -4)
        self.assert_valid_quads(uniform, -4)
        size = refined.report["size"]
        self.assertTrue(size["local_sizing_tried"])
        self.assertGreater(size["local_sizing_vertices"], 0)
        self.assertLess(size["local_sizing_min_edge_length"], 0.5 * size["uniform_edge_length"])
        self.assertEqual(refined.report["energy"], "E3")
        self.assertFalse(uniform.report["size"]["local_sizing_tried"])
        self.assertEqual(uniform.report["size"]["local_sizing_vertices"], 0)
        self.assertEqual(uniform.report["energy"], "E4")

    def test_close_cones_cancel_at_a_coarse_size(self):
        V, F = rmiq.example("genus3")  # 4 opposite cone pairs closer than half of edge_rel 0.4
        cancelled = rmiq.remesh(V, F, edge_rel=0.4, time_limit=5)
        kept = rmiq.remesh(V, F, edge_rel=0.4, time_limit=5, dipole_target_fraction=0)
        self.assert_valid_quads(cancelled, -4)
        self.assert_valid_quads(kept, -4)
        self.assertGreater(cancelled.report["cancelled_dipoles"], 0)
        self.assertEqual(kept.report["cancelled_dipoles"], 0)
        self.assertLess(cancelled.report["cones"], kept.report["cones"])
        with self.assertRaises(rmiq.Error):
            rmiq.remesh(V, F, edge_rel=0.4, dipole_target_fraction=-1)

    def test_feature_edges_are_kept(self):
        V, F = rmiq.example("torus", 1)
        # A meridian loop: the mesh edges between vertices of angle 0 around the z axis.
        on = np.flatnonzero((np.abs(V[:, 1]) < 1e-9) & (V[:, 0] > 0))
        pairs = [(a, b) for f in F for a, b in zip(f, np.roll(f, -1)) if a in on and b in on]
        r = rmiq.remesh(V, F, edge_rel=0.1, feature_edges=np.array(pairs))
        self.assert_valid_quads(r, 0)
        self.assertGreaterEqual(r.report["feature_edges"], len(on))

    def test_disk_with_boundary(self):
        V, F = rmiq.example("disk")
        r = rmiq.remesh(V, F, edge_rel=0.1)
        self.assert_valid_quads(r, 1)
        self.assertEqual(r.report["input"]["boundary_loops"], 1)


class Errors(unittest.TestCase):
    def assert_error(self, code, fn, *args, **kw):
        with self.assertRaises(rmiq.Error) as ctx:
            fn(*args, **kw)
        self.assertEqual(ctx.exception.code, code, str(ctx.exception))
        self.assertTrue(str(ctx.exception))
        return str(ctx.exception)

    def test_non_manifold_edge(self):
        V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]], float)
        F = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])
        message = self.assert_error(6, rmiq.remesh, V, F)
        self.assertIn("input arrays", message)

    def test_nan_coordinate(self):
        V, F = uv_sphere(6, 8)
        V[3, 1] = np.nan
        self.assert_error(5, rmiq.remesh, V, F)

    def test_index_out_of_range_and_bad_shapes(self):
        V, F = uv_sphere(6, 8)
        F = F.copy()
        F[0, 0] = len(V)
        self.assert_error(2, rmiq.remesh, V, F)
        self.assert_error(1, rmiq.remesh, V[:, :2], F)

    def test_no_faces(self):
        V, _ = uv_sphere(6, 8)
        self.assert_error(3, rmiq.remesh, V, np.zeros((0, 3), int))

    def test_check_reports_a_flipped_quad(self):
        V, F = rmiq.example("torus")
        r = rmiq.remesh(V, F, edge_rel=0.1)
        self.assertTrue(r.valid)
        bad = r.faces.copy()
        bad[0] = bad[0][::-1]
        c = rmiq.check(r.vertices, bad, V, F)
        self.assertFalse(c["valid"])
        self.assertTrue(c["reasons"])


class Files(unittest.TestCase):
    def test_write_and_read_round_trip(self):
        V, F = rmiq.example("sphere")
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "sphere.off")
            rmiq.write_mesh(path, V, F)
            V2, F2 = rmiq.read_mesh(path)
            self.assertEqual(F2.shape, F.shape)
            np.testing.assert_allclose(V2, V, atol=1e-12)
            r = rmiq.remesh(V2, F2, edge_rel=0.1)
            out = os.path.join(d, "quads.obj")
            rmiq.write_mesh(out, r.vertices, r.faces)
            self.assertEqual(sorted(os.listdir(d)), ["quads.obj", "sphere.off"])

    def test_missing_file(self):
        with self.assertRaises(rmiq.Error) as ctx:
            rmiq.read_mesh("/nonexistent/mesh.obj")
        self.assertEqual(ctx.exception.code, 2)
        self.assertIn("/nonexistent/mesh.obj", str(ctx.exception))

    def test_example_names(self):
        self.assertIn("torus", rmiq.example_names())


if __name__ == "__main__":
    unittest.main()
