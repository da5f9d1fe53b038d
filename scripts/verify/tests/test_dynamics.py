"""Dynamics: RK4 order, closed forms, HCW drift against the CW solution, invariants."""
import math
import unittest

import numpy as np

from tests import helpers as h
from sbmpo_verifier import dynamics, scenario
from sbmpo_verifier import rotations as rot


def _load(d):
    return scenario.load_scenario(d, load_meshes=False)


def _integrate(sc, x0, u, tau, duration, steps):
    rhs = dynamics.make_rhs(sc.spacecraft, sc.dynamics)
    s = list(x0)
    for _ in range(steps):
        s = dynamics.rk4_step(rhs, s, u, tau, duration / steps)
    return np.asarray(s)


class TestRK4(unittest.TestCase):
    def test_fourth_order_convergence_full_model(self):
        d = h.base_scenario(spacecraft={"inertia": [[12.0, 0.5, -0.3], [0.5, 18.0, 0.2],
                                                    [-0.3, 0.2, 25.0]]})
        sc = _load(d)
        q0 = rot.from_euler_zyx_deg(30.0, -20.0, 10.0)
        x0 = (1.0, 2.0, 3.0, 0.1, -0.05, 0.02) + q0 + (0.05, -0.08, 0.12)
        u, tau = (0.8, -0.5, 0.9), (0.04, -0.05, 0.03)
        ref = _integrate(sc, x0, u, tau, 20.0, 4096)
        errs = [np.abs(_integrate(sc, x0, u, tau, 20.0, n)[:6] - ref[:6]).max()
                for n in (10, 20, 40)]
        orders = [math.log2(errs[i] / errs[i + 1]) for i in range(2)]
        for p in orders:
            self.assertGreater(p, 3.6)
            self.assertLess(p, 4.6)

    def test_substep_rule(self):
        self.assertEqual(dynamics.substeps(5.0, 4.0), 20)
        self.assertEqual(dynamics.substeps(1.0, 4.0), 16)
        self.assertEqual(dynamics.substeps(10.0, 4.0), 40)
        self.assertEqual(dynamics.substeps(10.1, 4.0), 41)


class TestClosedForms(unittest.TestCase):
    def test_constant_thrust_free_space(self):
        sc = _load(h.base_scenario())
        q0 = rot.from_euler_zyx_deg(40.0, 15.0, -30.0)
        r0, v0 = np.array([5.0, -3.0, 2.0]), np.array([0.1, 0.2, -0.1])
        u = (0.7, -0.4, 0.9)
        x0 = tuple(r0) + tuple(v0) + q0 + (0.0, 0.0, 0.0)
        t = 37.0
        s = _integrate(sc, x0, u, (0.0, 0.0, 0.0), t, 10)
        a = np.asarray(rot.rotate(q0, u)) / 100.0
        np.testing.assert_allclose(s[0:3], r0 + v0 * t + 0.5 * a * t * t, rtol=0, atol=1e-11)
        np.testing.assert_allclose(s[3:6], v0 + a * t, rtol=0, atol=1e-13)
        self.assertLess(rot.angle_between(tuple(s[6:10]), q0), 1e-14)

    def test_constant_spin_about_principal_axis_with_axial_thrust(self):
        sc = _load(h.base_scenario(spacecraft={"inertia": [10.0, 20.0, 30.0]}))
        w = 0.2
        x0 = (0.0,) * 6 + (1.0, 0.0, 0.0, 0.0) + (0.0, 0.0, w)
        t = 25.0
        s = _integrate(sc, x0, (0.0, 0.0, 0.5), (0.0, 0.0, 0.0), t, 400)
        np.testing.assert_allclose(s[0:3], [0.0, 0.0, 0.5 * 0.5 / 100.0 * t * t], atol=1e-12)
        expect = rot.axis_angle((0.0, 0.0, 1.0), w * t)
        self.assertLess(rot.angle_between(tuple(s[6:10]), expect), 1e-9)   # RK4 error
        np.testing.assert_allclose(s[10:13], [0.0, 0.0, w], atol=1e-15)

    def test_orbit_altitude_gives_mean_motion(self):
        sc = _load(h.base_scenario(dynamics={"model": "hcw", "orbit_altitude_km": 400}))
        self.assertAlmostEqual(sc.dynamics.mean_motion,
                               math.sqrt(398600.4418 / (6378.137 + 400.0) ** 3), places=15)
        self.assertAlmostEqual(sc.dynamics.mean_motion, 0.0011313, places=6)


class TestHCW(unittest.TestCase):
    N = 0.00113

    def _hcw(self, **dyn):
        d = {"model": "hcw", "mean_motion_rad_s": self.N}
        d.update(dyn)
        return h.base_scenario(dynamics=d)

    def test_free_drift_matches_cw_over_one_orbit(self):
        d = self._hcw()
        period = 2.0 * math.pi / self.N
        times = np.linspace(0.0, period, 201)
        r0, v0 = np.array([30.0, -80.0, 15.0]), np.array([0.05, -0.02, 0.03])
        x0 = tuple(r0) + tuple(v0) + (1.0, 0.0, 0.0, 0.0) + (0.0, 0.0, 0.0)
        rows = h.plan_rows(d, times, np.zeros((len(times), 6)), x0=x0, per_second=4.0)
        r, v = dynamics.free_drift(self.N, r0, v0, times)
        rel_r = np.linalg.norm(rows[:, 1:4] - r, axis=1) / np.linalg.norm(r, axis=1)
        rel_v = np.linalg.norm(rows[:, 4:7] - v, axis=1) / np.linalg.norm(v, axis=1)
        self.assertLess(rel_r.max(), 1e-9)
        self.assertLess(rel_v.max(), 1e-9)

    def test_cw_solution_satisfies_the_hcw_equations(self):
        n = self.N
        r0, v0 = np.array([3.0, -8.0, 1.5]), np.array([0.02, 0.01, -0.03])
        t = np.linspace(10.0, 4000.0, 7)
        dt = 1e-2
        r, v = dynamics.free_drift(n, r0, v0, t)
        rp, vp = dynamics.free_drift(n, r0, v0, t + dt)
        rm, vm = dynamics.free_drift(n, r0, v0, t - dt)
        np.testing.assert_allclose((rp - rm) / (2 * dt), v, atol=1e-9)
        acc = (vp - vm) / (2 * dt)
        expect = np.stack([3 * n * n * r[:, 0] + 2 * n * v[:, 1], -2 * n * v[:, 0],
                           -n * n * r[:, 2]], axis=1)
        np.testing.assert_allclose(acc, expect, atol=1e-11)
        r_0, v_0 = dynamics.free_drift(n, r0, v0, np.array(0.0))
        np.testing.assert_allclose(r_0, r0, atol=1e-15)
        np.testing.assert_allclose(v_0, v0, atol=1e-15)

    def test_body_at_rest_in_lvlh_stays_at_rest(self):
        cases = [({}, (1.0, 0.0, 0.0, 0.0), None),                       # isotropic J
                 ({"gravity_gradient": True}, rot.from_euler_zyx_deg(30, 20, 10), None),
                 ({"gravity_gradient": True}, (1.0, 0.0, 0.0, 0.0), [10.0, 20.0, 30.0])]
        for dyn, q0, inertia in cases:
            d = self._hcw(**dyn)
            if inertia:
                d["spacecraft"] = {"inertia": inertia}
            sc = _load(d)
            x0 = (0.0,) * 6 + tuple(q0) + (0.0, 0.0, 0.0)
            s = _integrate(sc, x0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 3000.0, 3000)
            np.testing.assert_allclose(s[10:13], 0.0, atol=1e-15)
            self.assertLess(rot.angle_between(tuple(s[6:10]), q0), 1e-14)
            np.testing.assert_allclose(s[0:6], 0.0, atol=1e-15)

    def test_gravity_gradient_torque_tilts_an_unaligned_body(self):
        d = self._hcw(gravity_gradient=True)
        d["spacecraft"] = {"inertia": [10.0, 20.0, 30.0]}
        sc = _load(d)
        x0 = (0.0,) * 6 + rot.from_euler_zyx_deg(30, 20, 10) + (0.0, 0.0, 0.0)
        s = _integrate(sc, x0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 100.0, 100)
        self.assertGreater(np.linalg.norm(s[10:13]), 1e-6)
        # without gravity gradient the inertial spin at n is not about a principal axis
        # either, so the body also leaves rest; the two must differ
        sc2 = _load(self._hcw(gravity_gradient=False) | {"spacecraft":
                                                          {"inertia": [10.0, 20.0, 30.0]}})
        s2 = _integrate(sc2, x0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 100.0, 100)
        self.assertGreater(np.linalg.norm(s[10:13] - s2[10:13]), 1e-7)


class TestTorqueFree(unittest.TestCase):
    def test_energy_and_angular_momentum_conserved(self):
        J = np.array([[12.0, 0.8, -0.4], [0.8, 20.0, 0.3], [-0.4, 0.3, 31.0]])
        sc = _load(h.base_scenario(spacecraft={"inertia": J.tolist()}))
        w0 = np.array([0.3, -0.2, 0.25])            # near the intermediate axis: tumbling
        x0 = (0.0,) * 6 + rot.from_euler_zyx_deg(10, 20, 30) + tuple(w0)
        rhs = dynamics.make_rhs(sc.spacecraft, sc.dynamics)
        s = list(x0)
        e0 = 0.5 * w0 @ J @ w0
        L0 = np.asarray(rot.rotate(tuple(s[6:10]), tuple(J @ w0)))
        worst_e = worst_l = 0.0
        for _ in range(8000):                        # 200 s at 0.025 s
            s = dynamics.rk4_step(rhs, s, (0.0,) * 3, (0.0,) * 3, 0.025)
            w = np.asarray(s[10:13])
            worst_e = max(worst_e, abs(0.5 * w @ J @ w - e0) / e0)
            L = np.asarray(rot.rotate(tuple(s[6:10]), tuple(J @ w)))
            worst_l = max(worst_l, np.linalg.norm(L - L0) / np.linalg.norm(L0))
        self.assertLess(worst_e, 1e-9)
        self.assertLess(worst_l, 1e-9)


class TestReplay(unittest.TestCase):
    def test_replay_bookkeeping(self):
        sc = _load(h.base_scenario())
        times = np.array([0.0, 5.0, 7.5, 17.5])
        controls = np.zeros((4, 6))
        rp = dynamics.replay(sc.spacecraft, sc.dynamics, times, sc.start.as_tuple(), controls)
        self.assertEqual(list(rp.row_index), [0, 20, 36, 76])
        np.testing.assert_array_equal(rp.times[rp.row_index], times)
        self.assertEqual(rp.row_of[0], 0)
        self.assertEqual(rp.row_of[19], 0)
        self.assertEqual(rp.row_of[20], 1)
        self.assertEqual(rp.row_of[75], 2)
        self.assertEqual(rp.row_of[76], 3)
        self.assertTrue(np.all(np.diff(rp.times) > 0))


if __name__ == "__main__":
    unittest.main()
