"""The verifier's own two-body (+J2) replay (sbmpo_verifier/two_body.py) against closed forms:
energy and angular momentum, the J2 secular node rate, the Clohessy-Wiltshire drift at short
range (the verifier's dynamics.free_drift), the LVLH frame rate, the state conversions, and the
verifier's HCW replay for the attitude at the target."""
import json
import math
import os
import shutil
import tempfile
import unittest

import numpy as np
from scipy.integrate import solve_ivp

from tests import helpers as h
from sbmpo_verifier import dynamics, scenario, two_body as tb
from sbmpo_verifier.errors import InputError

N400 = math.sqrt(tb.MU / (tb.R_EARTH + 400e3) ** 3)
J100 = np.diag([16.67, 16.67, 16.67])


def coast_rows(x0, times):
    rows = np.zeros((len(times), 20))
    rows[:, 0] = times
    rows[0, 1:14] = x0
    return rows


def rest(r=(0.0, 0.0, 0.0), v=(0.0, 0.0, 0.0)):
    return np.array(list(r) + list(v) + [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])


class Conversions(unittest.TestCase):
    def test_quaternion_and_state_round_trips(self):
        rng = np.random.default_rng(3)
        for _ in range(20):
            q = np.array(h.random_quaternion(rng))
            q = q if q[0] >= 0 else -q
            self.assertLess(np.abs(tb.quaternion_of(tb._qmat(q)) - q).max(), 1e-14)
        truth = tb.Truth(N400, j2=True, elements={"eccentricity": 0.03, "arg_perigee_deg": 40.0})
        rt, vt = truth.target_at_epoch()
        x = np.concatenate([[10.0, -250.0, 3.0], [0.01, 0.02, -0.03],
                            np.array(h.random_quaternion(rng)), [0.01, -0.02, 0.005]])
        if x[6] < 0:
            x[6:10] = -x[6:10]
        y = tb.to_inertial(rt, vt, x, truth.j2)
        back = tb.to_relative(y, truth.j2)
        self.assertLess(np.abs(back - x).max(), 1e-9)

    def test_elements(self):
        a, e = 7.5e6, 0.1
        r, v = tb.elements_to_state(a, e, 0.3, 1.0, 2.0, 0.0)
        self.assertAlmostEqual(np.linalg.norm(r), a * (1 - e), delta=1e-6)
        self.assertAlmostEqual(0.5 * v.dot(v) - tb.MU / np.linalg.norm(r), -tb.MU / (2 * a),
                               delta=1e-6)
        hv = np.cross(r, v)
        self.assertAlmostEqual(math.acos(hv[2] / np.linalg.norm(hv)), 0.3, delta=1e-12)

    def test_bad_settings(self):
        with self.assertRaises(InputError):
            tb.Truth(0.0)
        with self.assertRaises(InputError):
            tb.Truth(N400, elements={"eccentricity": 1.2})
        with self.assertRaises(InputError):
            tb.Truth(N400, elements={"semi_major_axis_m": 6.0e6})
        with self.assertRaises(InputError):
            tb.Truth(N400, elements={"inclination": 3})
        with self.assertRaises(InputError):
            tb.Truth.from_dict({"model": "planner"})
        with self.assertRaises(InputError):
            tb.replay(np.zeros((3, 20)), tb.Truth(N400), 100.0, J100)  # times do not increase


class Invariants(unittest.TestCase):
    def test_energy_and_angular_momentum(self):
        for j2 in (False, True):
            truth = tb.Truth(N400, j2=j2, elements={"eccentricity": 0.01})
            rhs = tb.make_rhs(truth, 100.0, J100)
            rt, vt = truth.target_at_epoch()
            y0 = tb.to_inertial(rt, vt, rest((100.0, -300.0, 50.0), (0.05, -0.1, 0.02)), truth.j2)
            period = 2 * math.pi / N400
            sol = solve_ivp(rhs, (0.0, 3 * period), y0, method="DOP853", rtol=tb.RTOL,
                            atol=tb._ATOL, args=(np.zeros(3), np.zeros(3)))
            y1 = sol.y[:, -1]
            for k in (0, 6):
                e0 = 0.5 * y0[k + 3:k + 6].dot(y0[k + 3:k + 6]) + tb.potential(y0[k:k + 3], truth.j2)
                e1 = 0.5 * y1[k + 3:k + 6].dot(y1[k + 3:k + 6]) + tb.potential(y1[k:k + 3], truth.j2)
                self.assertLess(abs(e1 / e0 - 1.0), 1e-11)
                h0 = np.cross(y0[k:k + 3], y0[k + 3:k + 6])
                h1 = np.cross(y1[k:k + 3], y1[k + 3:k + 6])
                self.assertLess(abs(h1[2] / h0[2] - 1.0), 1e-11)
                if j2:
                    self.assertGreater(np.linalg.norm(h1 - h0) / np.linalg.norm(h0), 1e-4)
                else:
                    self.assertLess(np.linalg.norm(h1 - h0) / np.linalg.norm(h0), 1e-11)

    def test_j2_node_rate(self):
        """dOmega/dt = -3/2 n J2 (R_E/p)^2 cos i: the least-squares slope of the osculating
        node over 15 orbits, to 1 % (osculating against mean elements: order J2)."""
        for inc in (51.6, 98.0):
            truth = tb.Truth(N400, j2=True, elements={"inclination_deg": inc})
            rt, vt = truth.target_at_epoch()
            period = 2 * math.pi / N400
            t = np.arange(0.0, 15 * period, 120.0)

            def f(_t, y):
                return np.concatenate([y[3:6], tb.gravity(y[0:3], truth.j2)])

            sol = solve_ivp(f, (0.0, t[-1]), np.concatenate([rt, vt]), method="DOP853",
                            rtol=1e-11, atol=1e-6, t_eval=t)
            hv = np.cross(sol.y[0:3].T, sol.y[3:6].T)
            node = np.unwrap(np.arctan2(hv[:, 0], -hv[:, 1]))
            slope = np.polyfit(t, node, 1)[0]
            n = math.sqrt(tb.MU / truth.a ** 3)
            expected = -1.5 * n * tb.J2_EARTH * (tb.R_EARTH / truth.a) ** 2 * math.cos(truth.i)
            self.assertAlmostEqual(slope / expected, 1.0, delta=0.01)

    def test_lvlh_rate_with_j2(self):
        truth = tb.Truth(N400, j2=True, elements={"eccentricity": 0.02, "true_anomaly_deg": 60.0})
        rt, vt = truth.target_at_epoch()

        def f(_t, y):
            return np.concatenate([y[3:6], tb.gravity(y[0:3], truth.j2)])

        dt = 0.5
        sol = solve_ivp(f, (0.0, 2 * dt), np.concatenate([rt, vt]), method="DOP853", rtol=1e-13,
                        atol=1e-8, t_eval=[0.0, dt, 2 * dt])
        c = [tb.lvlh(sol.y[0:3, k], sol.y[3:6, k], truth.j2)[0] for k in range(3)]
        w_mid = tb.lvlh(sol.y[0:3, 1], sol.y[3:6, 1], truth.j2)[1]
        m = c[1].T @ (c[2] - c[0]) / (2 * dt)
        fd = np.array([m[2, 1], m[0, 2], m[1, 0]])
        self.assertGreater(abs(w_mid[0]), 1e-7)
        self.assertAlmostEqual(fd[0] / w_mid[0], 1.0, delta=1e-4)
        self.assertAlmostEqual(fd[2] / w_mid[2], 1.0, delta=1e-7)


class AgainstTheLinearModel(unittest.TestCase):
    def test_short_range_agrees_with_cw_to_second_order(self):
        """Over one orbit from 10 m and 100 m: the error against the CW drift grows as the
        square of the range (ten times the range, about a hundred times the error)."""
        truth = tb.Truth(N400, elements={"inclination_deg": 20.0})
        period = 2 * math.pi / N400
        times = np.arange(0.0, period, 300.0)
        errs = []
        for d in (10.0, 100.0):
            r0 = d * np.array([0.6, -0.8, 0.0])
            v0 = 1e-4 * d * np.array([0.3, -0.5, 0.2])
            rep = tb.replay(coast_rows(rest(r0, v0), times), truth, 100.0, J100)
            cw_r, _ = dynamics.free_drift(N400, r0, v0, times)
            errs.append(np.linalg.norm(rep[:, 0:3] - cw_r, axis=1).max())
        self.assertGreater(errs[1], 1e-4)
        self.assertAlmostEqual(errs[1] / errs[0], 100.0, delta=10.0)

    def test_attitude_at_the_target_matches_the_hcw_replay(self):
        """At r = 0 on a circular orbit the HCW attitude equations with the gravity-gradient
        torque are exact: the verifier's HCW replay and this one agree for an asymmetric body."""
        truth = tb.Truth(N400, gravity_gradient=True)
        d = h.base_scenario(dynamics={"model": "hcw", "mean_motion_rad_s": N400,
                                      "gravity_gradient": True},
                            spacecraft={"inertia": [10.0, 16.0, 21.0]})
        sc = scenario.load_scenario(d, load_meshes=False)
        x0 = np.concatenate([[0.0] * 6, np.array(h.unit([0.9, 0.2, -0.3, 0.1])),
                             [2e-3, -1e-3, 1.5e-3]])
        times = np.arange(0.0, 3001.0, 100.0)
        controls = np.zeros((len(times), 6))
        controls[:, 3] = 1e-4
        rows = coast_rows(x0, times)
        rows[:, 14:20] = controls
        hcw = dynamics.replay(sc.spacecraft, sc.dynamics, times, x0, controls, 8.0)
        mine = tb.replay(rows, truth, 100.0, np.diag([10.0, 16.0, 21.0]))
        ref = hcw.states[hcw.row_index]
        ang = [2 * math.atan2(np.linalg.norm(tb._qmul(a * [1, -1, -1, -1], b)[1:]),
                              abs(tb._qmul(a * [1, -1, -1, -1], b)[0]))
               for a, b in zip(ref[:, 6:10], mine[:, 6:10])]
        self.assertLess(max(ang), 1e-8)
        self.assertLess(np.abs(ref[:, 10:13] - mine[:, 10:13]).max(), 1e-11)


class Cli(unittest.TestCase):
    """sbmpo_truth_replay.py: 0 when the rows follow the truth, 1 when one does not, 2 for input
    it cannot use."""

    def test_exit_codes(self):
        import sbmpo_truth_replay as cli
        tmp = tempfile.mkdtemp(prefix="sbmpo-truth-replay-")
        try:
            truth_d = {"model": "two_body", "j2": True, "mean_motion_rad_s": N400}
            truth = tb.Truth.from_dict(truth_d)
            times = np.arange(0.0, 601.0, 60.0)
            rows = coast_rows(rest((5.0, -80.0, 1.0), (0.01, 0.0, 0.0)), times)
            rows[:-1, 14] = 0.2                       # a thrust held to the last row
            rows[:, 1:14] = tb.replay(rows, truth, 100.0, J100)
            run, settings = os.path.join(tmp, "run.csv"), os.path.join(tmp, "s.json")
            h.write_csv(run, rows)
            with open(settings, "w") as f:
                json.dump({"truth": truth_d, "spacecraft": {"mass_kg": 100.0,
                                                            "inertia_kgm2": J100.tolist()}}, f)
            self.assertEqual(cli.main([run, settings, "--json", os.path.join(tmp, "o.json")]), 0)
            rows[5, 2] += 1e-2                        # 1 cm off at one row
            h.write_csv(run, rows)
            self.assertEqual(cli.main([run, settings]), 1)
            self.assertEqual(cli.main([os.path.join(tmp, "none.csv"), settings]), 2)
            with open(settings, "w") as f:
                f.write("{not json")
            self.assertEqual(cli.main([run, settings]), 2)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
