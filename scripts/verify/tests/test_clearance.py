"""Obstacle clearance over many poses: the pruned search equals exhaustive evaluation."""
import math
import os
import unittest

import numpy as np

from tests import helpers as h
from sbmpo_verifier import clearance, geometry as geo, meshes, sampling, scenario
from sbmpo_verifier import rotations as rot


def _poses(rng, n, center, spread):
    """A wavy path of n poses passing near center, with a slowly turning attitude."""
    s = np.linspace(-1.0, 1.0, n)
    d = h.unit(rng.normal(size=3))
    e = h.unit(np.cross(d, rng.normal(size=3)))
    r = (np.asarray(center) + np.outer(s * spread, d) + np.outer(np.sin(3 * s) * 0.8, e)
         + rng.normal(size=3) * 0.5)
    axis = h.unit(rng.normal(size=3))
    q0 = np.asarray(h.random_quaternion(rng))
    q = np.array([rot.qmul(tuple(q0), rot.axis_angle(axis, 1.5 * x)) for x in s])
    return sampling.Poses(np.arange(n, dtype=float), r, np.zeros_like(r), q,
                          np.arange(n))


def icosphere(levels):
    """Triangles (N, 3, 3) of a unit icosphere, 20 * 4**levels faces, outward oriented."""
    t = (1 + 5 ** 0.5) / 2
    v = [np.array(p, float) / np.linalg.norm(p) for p in
         [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t),
          (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
         (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
         (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(levels):
        mid, nf = {}, []

        def m(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                p = v[a] + v[b]
                v.append(p / np.linalg.norm(p))
                mid[key] = len(v) - 1
            return mid[key]
        for a, b, c in f:
            ab, bc, ca = m(a, b), m(b, c), m(c, a)
            nf += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        f = nf
    v = np.array(v)
    return v[np.array(f)]


def _spacecraft(size=(1.0, 0.8, 1.4)):
    return scenario.load_scenario(h.base_scenario(spacecraft={"size": list(size)}),
                                  load_meshes=False).spacecraft


def _exhaustive(poses, sp, piece):
    vals = [piece(geo.Box(poses.r[p], poses.R[p], sp.half)) for p in range(len(poses))]
    k = int(np.argmin(vals))
    return vals[k], k


class TestPrunedSearch(unittest.TestCase):
    def test_box_obstacle(self):
        rng = np.random.default_rng(21)
        sp = _spacecraft()
        for _ in range(6):
            ob = scenario.Obstacle(0, "box", False, center=tuple(rng.normal(size=3)),
                                   q=h.random_quaternion(rng),
                                   half=tuple(rng.uniform(0.3, 2.0, 3)))
            poses = _poses(rng, 300, ob.center, 6.0)
            got, p, _ = clearance.min_clearance(poses, sp, ob)
            other = geo.Box(ob.center, rot.to_matrix(ob.q), ob.half)
            want, k = _exhaustive(poses, sp, lambda b: geo.box_box_clearance(b, other))
            self.assertAlmostEqual(got, want, delta=1e-12)

    def test_cylinder_obstacle(self):
        rng = np.random.default_rng(22)
        sp = _spacecraft()
        for _ in range(6):
            ob = scenario.Obstacle(0, "cylinder", False, center=tuple(rng.normal(size=3)),
                                   q=h.random_quaternion(rng), radius=rng.uniform(0.3, 1.5),
                                   half_length=rng.uniform(0.5, 2.0))
            poses = _poses(rng, 300, ob.center, 6.0)
            got, p, _ = clearance.min_clearance(poses, sp, ob)
            axis = np.asarray(rot.to_matrix(ob.q))[:, 2]
            other = geo.Cylinder(ob.center, axis, ob.radius, ob.half_length)
            want, k = _exhaustive(poses, sp, lambda b: geo.box_cylinder_clearance(b, other))
            self.assertAlmostEqual(got, want, delta=1e-9)

    def test_sphere_obstacle_subset(self):
        rng = np.random.default_rng(23)
        sp = _spacecraft()
        ob = scenario.Obstacle(0, "sphere", False, center=(0.5, 0.0, 0.0), radius=1.0)
        poses = _poses(rng, 200, ob.center, 5.0)
        idx = np.arange(0, 200, 3)
        got, p, _ = clearance.min_clearance(poses, sp, ob, idx)
        vals = geo.box_sphere_clearance_np(poses.r[idx], poses.R[idx], sp.half, ob.center, 1.0)
        self.assertEqual(got, vals.min())
        self.assertIn(p, idx)
        self.assertEqual(clearance.min_clearance(poses, sp, ob, [])[0], math.inf)

    def test_mesh_obstacle(self):
        rng = np.random.default_rng(24)
        sp = _spacecraft()
        path = os.path.join(h.DATA, "meshes", "rock.obj")
        for k in range(3):
            pos = tuple(rng.normal(size=3))
            q = h.random_quaternion(rng)
            mesh = meshes.load_placed_mesh(path, (3.0, 3.0, 3.0), q, pos)
            ob = scenario.Obstacle(0, "mesh", False, file=path, mesh=mesh, center=pos, q=q,
                                   scale=(3.0,) * 3)
            poses = _poses(rng, 60, pos, 5.0)
            got, p, _ = clearance.min_clearance(poses, sp, ob)
            tris = [geo.Triangle(*t) for t in mesh.tris]
            inside = meshes.inside(mesh, poses.r)
            vals = []
            for i in range(len(poses)):
                b = geo.Box(poses.r[i], poses.R[i], sp.half)
                if inside[i]:
                    d, _ = geo.point_triangle_np(np.repeat(poses.r[i][None], len(mesh.tris), 0),
                                                 mesh.tris[:, 0], mesh.tris[:, 1],
                                                 mesh.tris[:, 2])
                    vals.append(-d.min())
                else:
                    vals.append(min(geo.box_triangle_clearance(b, t) for t in tris))
            self.assertAlmostEqual(got, min(vals), delta=1e-12)
            self.assertEqual(p, int(np.argmin(vals)))

    def test_mesh_with_many_clusters(self):
        rng = np.random.default_rng(25)
        sp = _spacecraft()
        mesh = meshes.Mesh(icosphere(2) * 4.0 + np.array([1.0, -2.0, 0.5]))
        self.assertEqual(len(mesh.tris), 320)
        self.assertGreater(len(mesh.cluster_centre), 4)
        self.assertEqual(sorted(mesh.cluster_order), list(range(320)))
        for k in range(len(mesh.cluster_centre)):
            ids = mesh.cluster_order[mesh.cluster_start[k]:mesh.cluster_start[k + 1]]
            far = np.linalg.norm(mesh.tris[ids] - mesh.cluster_centre[k], axis=2).max()
            self.assertLessEqual(far, mesh.cluster_radius[k])
        ob = scenario.Obstacle(0, "mesh", False, file="icosphere", mesh=mesh,
                               center=(1.0, -2.0, 0.5), q=(1.0, 0, 0, 0), scale=(4.0,) * 3)
        for _ in range(2):
            poses = _poses(rng, 40, (1.0, -2.0, 6.0), 6.0)
            got, p, _ = clearance.min_clearance(poses, sp, ob)
            tris = [geo.Triangle(*t) for t in mesh.tris]
            vals = [min(geo.box_triangle_clearance(geo.Box(poses.r[i], poses.R[i], sp.half), t)
                        for t in tris) for i in range(len(poses))]
            self.assertFalse(np.any(meshes.inside(mesh, poses.r)))
            self.assertAlmostEqual(got, min(vals), delta=1e-12)

    def test_components(self):
        sphere = icosphere(1)
        soup = np.concatenate([sphere, sphere + 5.0, np.array([[[9, 9, 9], [10, 9, 9],
                                                                 [9, 10, 9]]], float)])
        m = meshes.Mesh(soup)
        self.assertEqual(len(m.closed_components), 2)
        self.assertEqual(sorted(len(c) for c in m.closed_components), [80, 80])
        got = meshes.inside(m, np.array([[0, 0, 0], [5, 5, 5], [2.5, 2.5, 2.5], [9.2, 9.2, 9]]))
        self.assertEqual(list(got), [True, True, False, False])

    def test_box_entirely_inside_a_closed_mesh_is_contact(self):
        path = os.path.join(h.REPO_TEST_DATA, "cube.obj")
        mesh = meshes.load_placed_mesh(path, (10.0,) * 3, (1.0, 0, 0, 0), (0, 0, 0))
        ob = scenario.Obstacle(0, "mesh", False, file=path, mesh=mesh, center=(0, 0, 0),
                               q=(1.0, 0, 0, 0), scale=(10.0,) * 3)
        sp = _spacecraft((1.0, 1.0, 1.0))
        x = np.linspace(-20, 20, 401)
        r = np.stack([x, np.zeros_like(x), np.zeros_like(x)], 1)
        q = np.tile([1.0, 0, 0, 0], (len(x), 1))
        poses = sampling.Poses(x, r, np.zeros_like(r), q, np.arange(len(x)))
        got, p, detail = clearance.min_clearance(poses, sp, ob)
        self.assertAlmostEqual(got, -5.0, places=12)         # centre 5 m deep at x = 0
        self.assertAlmostEqual(poses.r[p][0], 0.0, places=12)
        self.assertGreater(detail["poses_inside"], 0)


if __name__ == "__main__":
    unittest.main()
