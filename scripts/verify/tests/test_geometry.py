"""Geometry: clearances against brute force, touching cases, penetration, mesh inside test."""
import math
import os
import unittest

import numpy as np

from tests import helpers as h
from sbmpo_verifier import geometry as geo
from sbmpo_verifier import meshes
from sbmpo_verifier import rotations as rot


# ---------------------------------------------------------------- brute-force samplers


def box_surface(center, R, half, n):
    """Grid points on the six faces of a box (n x n per face)."""
    g = np.linspace(-1.0, 1.0, n)
    u, v = [a.ravel() for a in np.meshgrid(g, g)]
    pts = []
    for k in range(3):
        i, j = [x for x in range(3) if x != k]
        for s in (-1.0, 1.0):
            loc = np.zeros((len(u), 3))
            loc[:, k], loc[:, i], loc[:, j] = s, u, v
            pts.append(center + (loc * half) @ np.asarray(R).T)
    return np.concatenate(pts)


def cylinder_surface(center, axis_R, radius, half_length, n):
    """Points on the side and the two caps of a cylinder (local z axis)."""
    th = np.linspace(0.0, 2 * math.pi, 4 * n, endpoint=False)
    zs = np.linspace(-half_length, half_length, n)
    T, Z = np.meshgrid(th, zs)
    side = np.stack([radius * np.cos(T).ravel(), radius * np.sin(T).ravel(), Z.ravel()], 1)
    rr = np.linspace(0.0, radius, n)
    Rr, Tc = np.meshgrid(rr, th)
    caps = []
    for zc in (-half_length, half_length):
        caps.append(np.stack([(Rr * np.cos(Tc)).ravel(), (Rr * np.sin(Tc)).ravel(),
                              np.full(Rr.size, zc)], 1))
    loc = np.concatenate([side] + caps)
    return center + loc @ np.asarray(axis_R).T


def triangle_points(a, b, c, n):
    """Barycentric grid of (n + 1)(n + 2)/2 points on triangle abc."""
    i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij")
    keep = i + j <= n
    u, v = i[keep] / n, j[keep] / n
    return a + np.outer(u, b - a) + np.outer(v, c - a)


def brute_point_box(p, center, R, half):
    """Unsigned distance from points to a solid box, by clamping in the box frame."""
    local = (p - center) @ np.asarray(R)
    return np.linalg.norm(local - np.clip(local, -half, half), axis=1)


def brute_point_cylinder(p, center, R, radius, half_length):
    local = (p - center) @ np.asarray(R)
    rho = np.hypot(local[:, 0], local[:, 1])
    return np.hypot(np.maximum(rho - radius, 0.0),
                    np.maximum(np.abs(local[:, 2]) - half_length, 0.0))


def pairwise_min(a, b):
    """Smallest distance between two point sets (expanded squares, then refined exactly)."""
    d2 = (a * a).sum(1)[:, None] + (b * b).sum(1)[None, :] - 2.0 * a @ b.T
    i, j = np.unravel_index(int(np.argmin(d2)), d2.shape)
    near = d2 <= d2[i, j] + 1e-6
    ii, jj = np.nonzero(near)
    return np.linalg.norm(a[ii] - b[jj], axis=1).min()


def random_box(rng, spread=3.0):
    return (rng.normal(size=3) * spread, np.asarray(rot.to_matrix(h.random_quaternion(rng))),
            rng.uniform(0.2, 1.5, 3))


class TestBoxSphere(unittest.TestCase):
    def test_random_against_brute_force(self):
        rng = np.random.default_rng(11)
        for _ in range(60):
            c, R, half = random_box(rng)
            sc, r = rng.normal(size=3) * 3.0, rng.uniform(0.1, 2.0)
            got = geo.box_sphere_clearance_np(c[None], R[None], half, sc, r)[0]
            pts = box_surface(c, R, half, 60)
            surface = np.linalg.norm(pts - sc, axis=1).min()
            inside = np.all(np.abs((sc - c) @ R) <= half)
            signed = got + r                 # signed distance from the centre to the box
            self.assertEqual(signed < 0, bool(inside))
            self.assertLessEqual(abs(signed), surface + 1e-12)
            self.assertLess(surface - abs(signed), 0.06 * half.max())

    def test_touching_and_inside(self):
        I = np.eye(3)[None]
        half = np.array([0.5, 0.5, 0.5])
        f = lambda s, r: geo.box_sphere_clearance_np(np.zeros((1, 3)), I, half, s, r)[0]
        self.assertAlmostEqual(f([2.0, 0.0, 0.0], 1.5), 0.0, places=15)
        self.assertAlmostEqual(f([2.0, 0.0, 0.0], 1.5 - 1e-9), 1e-9, places=15)
        self.assertAlmostEqual(f([1.5, 1.5, 0.0], 1.0), math.sqrt(2) - 1.0, places=14)
        self.assertAlmostEqual(f([0.4, 0.0, 0.0], 0.3), -0.1 - 0.3, places=14)


class TestBoxBox(unittest.TestCase):
    def test_random_separated_against_brute_force(self):
        rng = np.random.default_rng(12)
        checked = 0
        for _ in range(80):
            c1, R1, h1 = random_box(rng)
            c2, R2, h2 = random_box(rng)
            got = geo.box_box_clearance(geo.Box(c1, R1, h1), geo.Box(c2, R2, h2))
            p1, p2 = box_surface(c1, R1, h1, 25), box_surface(c2, R2, h2, 25)
            tight = min(brute_point_box(p1, c2, R2, h2).min(),
                        brute_point_box(p2, c1, R1, h1).min())
            if got > 0:
                checked += 1
                loose = pairwise_min(box_surface(c1, R1, h1, 10), box_surface(c2, R2, h2, 10))
                self.assertLessEqual(got, tight + 1e-9)
                self.assertLessEqual(got, loose + 1e-9)
                self.assertLess(tight - got, 0.13)
            else:
                self.assertLess(tight, 0.13)          # brute force sees (near) contact too
        self.assertGreater(checked, 30)

    def test_edge_face_and_edge_edge_exact(self):
        I = np.eye(3)
        a = geo.Box([0, 0, 0], I, [0.5, 0.5, 0.5])
        rx = np.asarray(rot.to_matrix(rot.axis_angle((1, 0, 0), math.pi / 4)))
        ry = np.asarray(rot.to_matrix(rot.axis_angle((0, 1, 0), math.pi / 4)))
        for g in (0.3, 1e-6):
            b = geo.Box([0, 0, 0.5 + 0.5 * math.sqrt(2) + g], rx, [0.5, 0.5, 0.5])
            self.assertAlmostEqual(geo.box_box_clearance(a, b), g, delta=1e-9)
            a2 = geo.Box([0, 0, 0], ry, [0.5, 0.5, 0.5])
            b2 = geo.Box([0.1, -0.2, math.sqrt(2) + g], rx, [0.5, 0.5, 0.5])
            self.assertAlmostEqual(geo.box_box_clearance(a2, b2), g, delta=1e-9)

    def test_touching_separated_and_penetrating_faces(self):
        I = np.eye(3)
        a = geo.Box([0, 0, 0], I, [0.5, 0.5, 0.5])
        for gap in (1e-3, 1e-7, 0.0, -1e-4, -0.2):
            b = geo.Box([1.0 + gap, 0.3, -0.2], I, [0.5, 0.5, 0.5])
            got = geo.box_box_clearance(a, b)
            self.assertAlmostEqual(got, gap, delta=1e-9, msg="gap %g" % gap)
            if gap <= 0:
                self.assertLessEqual(got, 0.0)


class TestBoxCylinder(unittest.TestCase):
    def test_random_against_brute_force(self):
        rng = np.random.default_rng(13)
        checked = 0
        for _ in range(60):
            c1, R1, h1 = random_box(rng)
            c2 = rng.normal(size=3) * 3.0
            R2 = np.asarray(rot.to_matrix(h.random_quaternion(rng)))
            r, hl = rng.uniform(0.2, 1.2), rng.uniform(0.2, 1.5)
            got = geo.box_cylinder_clearance(geo.Box(c1, R1, h1),
                                             geo.Cylinder(c2, R2[:, 2], r, hl))
            p1, p2 = box_surface(c1, R1, h1, 25), cylinder_surface(c2, R2, r, hl, 25)
            tight = min(brute_point_cylinder(p1, c2, R2, r, hl).min(),
                        brute_point_box(p2, c1, R1, h1).min())
            if got > 0:
                checked += 1
                self.assertLessEqual(got, tight + 1e-9)
                self.assertLess(tight - got, 0.12)
            else:
                self.assertLess(tight, 0.12)
        self.assertGreater(checked, 25)

    def test_touching_side_and_cap(self):
        I = np.eye(3)
        box = geo.Box([0, 0, 0], I, [0.5, 0.5, 0.5])
        for gap in (0.01, 1e-6, 0.0, -0.05):
            side = geo.Cylinder([0.0, 0.5 + 0.7 + gap, 0.0], (0, 0, 1), 0.7, 2.0)
            cap = geo.Cylinder([0.2, 0.1, 0.5 + 1.0 + gap], (0, 0, 1), 0.3, 1.0)
            for cyl in (side, cap):
                got = geo.box_cylinder_clearance(box, cyl)
                if gap > 0:
                    self.assertAlmostEqual(got, gap, delta=2e-9)
                else:
                    self.assertLessEqual(got, 0.0)
                    # the depth bound is never shallower than the true depth
                    self.assertLessEqual(got, gap + 1e-9)


class TestBoxTriangle(unittest.TestCase):
    def test_random_against_brute_force(self):
        rng = np.random.default_rng(14)
        checked = 0
        for _ in range(80):
            c1, R1, h1 = random_box(rng, spread=1.5)
            a, b, c = (rng.normal(size=3) * 2.0 for _ in range(3))
            got = geo.box_triangle_clearance(geo.Box(c1, R1, h1), geo.Triangle(a, b, c))
            pb = box_surface(c1, R1, h1, 25)
            pt = triangle_points(a, b, c, 60)
            d_tri, _ = geo.point_triangle_np(pb, np.tile(a, (len(pb), 1)),
                                             np.tile(b, (len(pb), 1)), np.tile(c, (len(pb), 1)))
            tight = min(d_tri.min(), brute_point_box(pt, c1, R1, h1).min())
            if got > 0:
                checked += 1
                loose = pairwise_min(box_surface(c1, R1, h1, 10), triangle_points(a, b, c, 25))
                self.assertLessEqual(got, tight + 1e-9)
                self.assertLessEqual(got, loose + 1e-9)
                self.assertLess(tight - got, 0.12)
            else:
                self.assertLess(tight, 0.12)
        self.assertGreater(checked, 30)

    def test_point_triangle_against_sampling(self):
        rng = np.random.default_rng(15)
        for _ in range(40):
            a, b, c, p = (rng.normal(size=3) for _ in range(4))
            d, q = geo.point_triangle_np(p[None], a[None], b[None], c[None])
            brute = np.linalg.norm(triangle_points(a, b, c, 200) - p, axis=1).min()
            self.assertLessEqual(d[0], brute + 1e-12)
            self.assertLess(brute - d[0], 0.02)
            self.assertAlmostEqual(np.linalg.norm(q[0] - p), d[0], places=12)

    def test_touching_and_penetrating(self):
        box = geo.Box([0, 0, 0], np.eye(3), [0.5, 0.5, 0.5])
        for gap in (0.02, 1e-6, 0.0, -0.1):
            z = 0.5 + gap
            tri = geo.Triangle([-2, -2, z], [3, -2, z], [0, 3, z])
            self.assertAlmostEqual(geo.box_triangle_clearance(box, tri), gap, delta=1e-9)
        # a vertex of the triangle poking at a face, an edge across an edge
        tri = geo.Triangle([0.1, 0.2, 0.5 + 0.03], [0.3, 0.2, 2.0], [-0.2, 0.4, 2.0])
        self.assertAlmostEqual(geo.box_triangle_clearance(box, tri), 0.03, delta=1e-9)
        tri = geo.Triangle([-1, 0.5 + 0.04, 0.5 + 0.04], [1, 0.5 + 0.04, 0.5 + 0.04],
                           [0, 2, 2])
        self.assertAlmostEqual(geo.box_triangle_clearance(box, tri), 0.04 * math.sqrt(2),
                               delta=1e-9)


class TestMeshes(unittest.TestCase):
    def _mesh(self, name, scale=1.0):
        path = os.path.join(h.REPO_TEST_DATA, name)
        return meshes.load_placed_mesh(path, (scale,) * 3, (1.0, 0, 0, 0), (0, 0, 0))

    def test_files_load(self):
        self.assertEqual(len(self._mesh("cube.obj").tris), 12)
        self.assertEqual(len(self._mesh("cube_binary.stl").tris), 12)
        self.assertEqual(len(self._mesh("cube_binary_solid_header.stl").tris), 12)
        self.assertEqual(len(self._mesh("tetra_ascii.stl").tris), 4)
        rock = meshes.read_mesh_file(os.path.join(h.DATA, "meshes", "rock.obj"))
        self.assertEqual(len(rock), 80)

    def test_closed_cube_inside_outside(self):
        for name in ("cube.obj", "cube_binary.stl", "cube_binary_solid_header.stl"):
            m = self._mesh(name)
            lo, hi = m.lo, m.hi
            self.assertTrue(m.closed, name)
            centre = (lo + hi) / 2
            span = hi - lo
            inside_pts = [centre, centre + 0.49 * span * np.array([1, 1, 1]),
                          centre + 0.49 * span * np.array([-1, 0, 0]),
                          centre + np.array([0.0, 0.0, 0.0]) + 0.3 * span]
            outside_pts = [centre + 0.51 * span * np.array([1, 0, 0]),
                           centre + np.array([5.0, 5.0, 5.0]),
                           centre - 0.6 * span, centre + span * np.array([0.2, 0.2, 0.7])]
            got = meshes.inside(m, np.array(inside_pts + outside_pts))
            self.assertEqual(list(got), [True] * 4 + [False] * 4, name)

    def test_rays_through_vertices_and_edges(self):
        # points on the cube's diagonals and face centres' lines: rays may graze edges
        m = self._mesh("cube.obj", scale=2.0)
        c = (m.lo + m.hi) / 2
        rng = np.random.default_rng(3)
        pts = c + rng.uniform(-1.5, 1.5, size=(400, 3))
        pts[:50] = c + np.outer(np.linspace(-1.5, 1.5, 50), [1, 1, 1])
        pts[50:100] = c + np.outer(np.linspace(-1.5, 1.5, 50), [1, 0, 0])
        expect = np.all(np.abs(pts - c) < 1.0, axis=1)
        edge = np.any(np.abs(np.abs(pts - c) - 1.0) < 1e-9, axis=1)
        got = meshes.inside(m, pts)
        np.testing.assert_array_equal(got[~edge], expect[~edge])

    def test_open_mesh_has_no_inside(self):
        tris = np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0]]], dtype=float)
        m = meshes.Mesh(tris)
        self.assertFalse(m.closed)
        self.assertFalse(meshes.inside(m, np.array([[0.1, 0.1, 0.0]]))[0])

    def test_panel_components(self):
        tris = meshes.read_mesh_file(os.path.join(h.DATA, "meshes", "panel.stl"))
        m = meshes.Mesh(tris)
        self.assertEqual(len(m.closed_components), 2)     # two overlapping closed plates
        # a point inside both plates (where they overlap) is inside
        self.assertTrue(meshes.inside(m, np.array([[0.0, 0.0, 0.0]]))[0])
        self.assertFalse(meshes.inside(m, np.array([[0.0, 0.0, 0.5]]))[0])

    def test_tetra_is_closed(self):
        m = self._mesh("tetra_ascii.stl")
        self.assertTrue(m.closed)
        got = meshes.inside(m, np.array([[0.1, 0.1, 0.1], [0.5, 0.5, 0.5], [-0.1, 0.1, 0.1]]))
        self.assertEqual(list(got), [True, False, False])


if __name__ == "__main__":
    unittest.main()
