"""Keep-out zones (keep_out.py), the cone's apex offset and velocity-error passive safety in the
verifier: the ellipsoid distance against brute force, rules on their limit, inside and outside."""
import math
import unittest

import numpy as np

from tests import helpers as h
from tests.test_approach import Checks, run
from sbmpo_verifier import keep_out


def brute_distance(y, a, n=600):
    """Distance from y to the surface a * (unit sphere) by a dense angular grid, then zooms."""
    u, v = np.meshgrid(np.linspace(0, 2 * math.pi, n), np.linspace(0, math.pi, n // 2))
    best = None
    for _ in range(6):
        pts = np.stack([a[0] * np.cos(u) * np.sin(v), a[1] * np.sin(u) * np.sin(v),
                        a[2] * np.cos(v)], axis=-1)
        d = np.linalg.norm(pts - y, axis=-1)
        i = np.unravel_index(np.argmin(d), d.shape)
        best = d[i] if best is None else min(best, d[i])
        du = (u.max() - u.min()) / 20.0
        dv = (v.max() - v.min()) / 20.0
        u, v = np.meshgrid(np.linspace(u[i] - du, u[i] + du, 81), np.linspace(v[i] - dv, v[i] + dv, 81))
    return best


class TestEllipsoidDistance(unittest.TestCase):
    def test_matches_brute_force(self):
        rng = np.random.default_rng(5)
        for k in range(15):
            a = rng.uniform(0.5, 4.0, 3)
            y = rng.uniform(-2.0, 2.0, 3) * a
            if k % 5 == 0:
                y[k % 3] = 0.0
            z = keep_out.ellipsoid([0.0, 0.0, 0.0], a)
            d = float(keep_out.signed_distance(z, y[None, :])[0])
            b = brute_distance(y, a)
            self.assertAlmostEqual(abs(d), b, delta=1e-6 * (1.0 + b), msg="case %d" % k)
            self.assertEqual(d < 0.0, np.sum((y / a) ** 2) < 1.0)

    def test_rotated_frame(self):
        ang = math.radians(30.0)
        axes = np.array([[math.cos(ang), -math.sin(ang), 0.0],
                         [math.sin(ang), math.cos(ang), 0.0], [0.0, 0.0, 1.0]])
        z = keep_out.ellipsoid([1.0, 2.0, 3.0], [10.0, 5.0, 2.0], axes)
        tip = np.array([1.0, 2.0, 3.0]) + 12.0 * axes[:, 0]       # 2 m beyond the long semi-axis
        self.assertAlmostEqual(float(keep_out.signed_distance(z, tip)), 2.0, places=9)


ELLIPSOID = {"keep_out": [{"ellipsoid": {"center": [0.0, 0.0, 0.0], "semi_axes_m": [20.0, 30.0, 15.0]}},
                          {"sphere": {"center": [60.0, 0.0, 0.0], "radius_m": 5.0}}]}


class TestZones(unittest.TestCase, Checks):
    def pass_by_x(self, x):
        """A straight pass along y at x (z = 0): closest to the ellipsoid at y = 0."""
        return h.coast_rows([x, -100.0, 0.0], [0.0, 1.0, 0.0], 200.0, rows=41)

    def test_ellipsoid_on_limit_inside_outside(self):
        c = self.assert_rule(run(self.pass_by_x(20.0), ELLIPSOID), "approach.keep_out", True, 0)
        c = self.assert_rule(run(self.pass_by_x(20.01), ELLIPSOID), "approach.keep_out", True, 1)
        self.assertAlmostEqual(c["margin"], 0.01, places=7)
        c = self.assert_rule(run(self.pass_by_x(19.99), ELLIPSOID), "approach.keep_out", False, -1)
        self.assertEqual(c["zone"], 0)

    def test_sphere_of_the_list(self):
        c = self.assert_rule(run(self.pass_by_x(55.01), ELLIPSOID), "approach.keep_out", False, -1)
        self.assertEqual(c["zone"], 1)
        self.assert_rule(run(self.pass_by_x(40.0), ELLIPSOID), "approach.keep_out", True, 1)

    def test_corridor_through_the_ellipsoid_is_exempt(self):
        rows = h.coast_rows([0.0, -60.0, 0.0], [0.0, 0.2, 0.0], 200.0, rows=21)   # to y = -20
        ap = dict(ELLIPSOID, port={"position": [0.0, -15.0, 0.0], "axis": [0.0, -1.0, 0.0]},
                  cone={"half_angle_deg": 10.0, "range_m": 50.0})
        self.assert_rule(run(rows, ap), "approach.keep_out", True)
        self.assert_rule(run(rows, ELLIPSOID), "approach.keep_out", False, -1)


class TestApexOffset(unittest.TestCase, Checks):
    def test_width_at_the_port(self):
        # A lateral offset w at the port plane (y = -2): outside a tip cone, inside one whose apex
        # is 0.5 m behind the port when w < 0.5 tan 10 deg = 0.0882 m.
        for w, off, passed in ((0.08, 0.5, True), (0.09, 0.5, False), (0.08, 0.0, False)):
            rows = h.coast_rows([w, -12.0, 0.0], [0.0, 0.1, 0.0], 100.0, rows=21)   # to the port plane
            ap = {"port": {"position": [0.0, -2.0, 0.0], "axis": [0.0, -1.0, 0.0]},
                  "cone": {"half_angle_deg": 10.0, "range_m": 30.0, "apex_offset_m": off}}
            self.assert_rule(run(rows, ap), "approach.cone", passed)


class TestVelocityError(unittest.TestCase, Checks):
    def test_sampled_errors_catch_a_near_pass(self):
        # Free space, sphere of 10 m: a pass 10.3 m from the centre is safe nominally; with a
        # 1 mm/s error toward the centre the closest approach (t = 500 s) is 0.5 m closer.
        rows = h.coast_rows([10.3, -50.0, 0.0], [0.0, 0.1, 0.0], 1.0, rows=2)
        base = {"keep_out_sphere": {"center": [0.0, 0.0, 0.0], "radius_m": 10.0}}
        for sigma, passed in ((0.0, True), (0.001, False), (0.0003, True)):
            ap = dict(base, passive_safety={"horizon_s": 1000.0, "velocity_error_mps": sigma})
            self.assert_rule(run(rows, ap), "approach.passive_safety", passed)


class TestCapture(unittest.TestCase, Checks):
    PORT = {"position": [0.0, -2.0, 0.0], "axis": [0.0, -1.0, 0.0]}
    CAP = {"lateral_m": 0.1, "angle_deg": 5.0, "closing_speed_min_mps": 0.005,
           "closing_speed_max_mps": 0.03}

    def final(self, lat, ax, speed):
        """A coast ending at lateral offset lat, axial offset ax from the port, closing at speed."""
        end = np.array([lat, -2.0 - ax, 0.0])
        v = np.array([0.0, speed, 0.0])
        return h.coast_rows(end - 10.0 * v, v, 10.0, rows=11)

    def test_each_limit(self):
        ap = {"port": self.PORT, "capture": self.CAP}
        for lat, ax, s, passed, worst in ((0.0999, 0.0, 0.02, True, None),
                                          (0.1001, 0.0, 0.02, False, "lateral_m"),
                                          (0.0, 0.9999, 0.02, True, None),   # the goal tolerance: 1 m here
                                          (0.0, 1.0001, 0.02, False, "axial_m"),
                                          (0.0, 0.0, 0.0299, True, None),
                                          (0.0, 0.0, 0.0301, False, "closing_speed_off_centre_mps"),
                                          (0.0, 0.0, 0.0049, False, "closing_speed_off_centre_mps")):
            rep = run(self.final(lat, ax, s), ap, check_goal=True)
            c = self.assert_rule(rep, "goal", passed)
            self.assertTrue(c["capture"])
            if worst is not None:
                self.assertEqual(c["worst"], worst)


if __name__ == "__main__":
    unittest.main()
