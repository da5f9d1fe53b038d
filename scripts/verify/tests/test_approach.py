"""Approach rules on hand-made trajectories: on the limit, just inside, just outside."""
import math
import unittest

import numpy as np

from tests import helpers as h
from sbmpo_verifier import approach as appr
from sbmpo_verifier import dynamics, keep_out, sampling, scenario, verify
from sbmpo_verifier import rotations as rot

N_HCW = 0.00113


def scenario_for(rows, approach=None, dynamics_block=None, **extra):
    """Scenario dict whose start is row 0 of rows (so the start check passes)."""
    d = {"start": {"position": rows[0, 1:4].tolist(), "velocity": rows[0, 4:7].tolist(),
                   "attitude_quaternion": rows[0, 7:11].tolist(),
                   "angular_velocity_rad_s": rows[0, 11:14].tolist()},
         "goal": {"position": rows[-1, 1:4].tolist()}}
    if approach is not None:
        d["approach"] = approach
    if dynamics_block is not None:
        d["dynamics"] = dynamics_block
    d.update(extra)
    return d


def run(rows, approach, dynamics_block=None, **options):
    options.setdefault("check_goal", False)
    return verify(scenario_for(rows, approach, dynamics_block), rows, **options)


class Checks:
    def assert_rule(self, report, name, passed, sign=None):
        c = report["checks"][name]
        self.assertEqual(c["pass"], passed, "%s: %r" % (name, c))
        if sign == 0:
            self.assertLess(abs(c["margin"]), 1e-9, c)
        elif sign is not None:
            self.assertEqual(np.sign(c["margin"]), sign, c)
        if not passed:
            self.assertIn(name, report["failed_checks"])
            self.assertTrue(any(f.startswith("FAIL %s:" % name) for f in report["failures"]))
        return c


class TestCone(unittest.TestCase, Checks):
    AP = {"port": {"position": [0.0, -2.0, 0.0], "axis": [0.0, -3.0, 0.0]},
          "cone": {"half_angle_deg": 10.0, "range_m": 30.0}}

    def ray_rows(self, alpha_deg, start=25.0, end=5.0):
        a = np.array([0.0, -1.0, 0.0])
        e = np.array([1.0, 0.0, 0.0])
        al = math.radians(alpha_deg)
        d = math.cos(al) * a + math.sin(al) * e
        p = np.array([0.0, -2.0, 0.0])
        return h.coast_rows(p + start * d, -0.1 * d, (start - end) / 0.1, rows=21)

    def test_on_limit_inside_outside(self):
        self.assert_rule(run(self.ray_rows(10.0), self.AP), "approach.cone", True, 0)
        c = self.assert_rule(run(self.ray_rows(9.99), self.AP), "approach.cone", True, 1)
        self.assertAlmostEqual(c["margin"], 0.01, places=9)
        c = self.assert_rule(run(self.ray_rows(10.01), self.AP), "approach.cone", False, -1)
        self.assertAlmostEqual(c["margin"], -0.01, places=9)

    def test_outside_range_does_not_count(self):
        rep = run(self.ray_rows(45.0, start=80.0, end=31.0), self.AP)
        c = self.assert_rule(rep, "approach.cone", True)
        self.assertIsNone(c["margin"])

    def test_entering_range_outside_the_cone_fails(self):
        rep = run(self.ray_rows(45.0, start=40.0, end=20.0), self.AP)
        c = self.assert_rule(rep, "approach.cone", False, -1)
        self.assertAlmostEqual(c["margin"], -35.0, places=6)


class TestClosingSpeed(unittest.TestCase, Checks):
    AP = {"port": {"position": [0.0, -2.0, 0.0], "axis": [0.0, -1.0, 0.0]},
          "closing_speed": {"per_m": 0.01, "floor_mps": 0.03}}

    def axis_rows(self, speed, start, end):
        p, a = np.array([0.0, -2.0, 0.0]), np.array([0.0, -1.0, 0.0])
        return h.coast_rows(p + start * a, -speed * a, (start - end) / speed, rows=21)

    def test_floor_regime(self):
        self.assert_rule(run(self.axis_rows(0.03, 10.0, 1.0), self.AP),
                         "approach.closing_speed", True, 0)
        self.assert_rule(run(self.axis_rows(0.0299, 10.0, 1.0), self.AP),
                         "approach.closing_speed", True, 1)
        c = self.assert_rule(run(self.axis_rows(0.0301, 10.0, 1.0), self.AP),
                             "approach.closing_speed", False, -1)
        self.assertAlmostEqual(c["margin"], -1e-4, places=12)

    def test_proportional_regime(self):
        self.assert_rule(run(self.axis_rows(0.1, 30.0, 10.0), self.AP),
                         "approach.closing_speed", True, 0)
        c = self.assert_rule(run(self.axis_rows(0.1, 30.0, 10.1), self.AP),
                             "approach.closing_speed", True, 1)
        self.assertAlmostEqual(c["margin"], 0.001, places=12)
        c = self.assert_rule(run(self.axis_rows(0.1, 30.0, 9.9), self.AP),
                             "approach.closing_speed", False, -1)
        self.assertAlmostEqual(c["margin"], -0.001, places=12)
        self.assertAlmostEqual(c["range_m"], 9.9, places=9)

    def test_moving_away_is_never_closing(self):
        rows = self.axis_rows(-0.5, 1.0, 50.0)
        self.assert_rule(run(rows, self.AP), "approach.closing_speed", True, 1)


class TestKeepOut(unittest.TestCase, Checks):
    SPHERE = {"keep_out_sphere": {"center": [0.0, 0.0, 0.0], "radius_m": 20.0}}

    def pass_by(self, d):
        return h.coast_rows([-50.0, d, 0.0], [0.5, 0.0, 0.0], 200.0, rows=21)

    def test_on_limit_inside_outside(self):
        self.assert_rule(run(self.pass_by(20.0), self.SPHERE), "approach.keep_out_sphere",
                         True, 0)
        c = self.assert_rule(run(self.pass_by(20.01), self.SPHERE),
                             "approach.keep_out_sphere", True, 1)
        self.assertAlmostEqual(c["margin"], 0.01, places=9)
        c = self.assert_rule(run(self.pass_by(19.99), self.SPHERE),
                             "approach.keep_out_sphere", False, -1)
        self.assertAlmostEqual(c["margin"], -0.01, places=9)
        self.assertAlmostEqual(c["t_s"], 100.0, places=9)
        self.assertEqual(c["row"], 10)

    def test_worst_point_between_poses_is_found(self):
        # coarse poses (0.8 m apart) and a closest approach between them: the sampled minimum
        # alone is millimetres too large; the refinement on the curve recovers it
        for d, passed in ((20.0, True), (19.998, False)):
            rows = h.coast_rows([-516.5, d, 0.0], [5.0, 0.0, 0.0], 200.0, rows=21)
            rep = run(rows, self.SPHERE, pose_step_m=1.0)
            c = self.assert_rule(rep, "approach.keep_out_sphere", passed)
            self.assertAlmostEqual(c["margin"], d - 20.0, delta=1e-8)
            self.assertAlmostEqual(c["t_s"], 103.3, delta=1e-3)
            # the dense poses alone miss the closest approach by more than the tolerance
            sc = scenario.load_scenario(scenario_for(rows), load_meshes=False)
            rp = dynamics.replay(sc.spacecraft, sc.dynamics, rows[:, 0], rows[0, 1:14],
                                 rows[:, 14:20])
            poses = sampling.dense_poses(rp, sc.spacecraft.half_diagonal, 1.0)
            sampled = np.linalg.norm(poses.r, axis=1).min() - 20.0
            self.assertGreater(sampled - (d - 20.0), 1.5e-3)   # 19.998 would pass

    def test_corridor_is_exempt(self):
        rows = h.coast_rows([0.0, -50.0, 0.0], [0.0, 0.2, 0.0], 200.0, rows=21)   # to y=-10
        ap = dict(self.SPHERE, port={"position": [0.0, -5.0, 0.0], "axis": [0.0, -1.0, 0.0]},
                  cone={"half_angle_deg": 30.0, "range_m": 40.0})
        self.assert_rule(run(rows, ap), "approach.keep_out_sphere", True, 1)
        c = self.assert_rule(run(rows, self.SPHERE), "approach.keep_out_sphere", False, -1)
        self.assertAlmostEqual(c["margin"], -10.0, places=9)
        # the same straight line but off the cone's axis: outside the corridor, so it fails
        off = h.coast_rows([8.0, -50.0, 0.0], [0.0, 0.2, 0.0], 200.0, rows=21)
        self.assert_rule(run(off, ap), "approach.keep_out_sphere", False, -1)


class TestPlume(unittest.TestCase, Checks):
    PHI = math.radians(30.0)

    def braking_rows(self):
        """Moving toward the port at the origin along +y, braking with the x and y thrusters.

        Attitude: 30 deg about z. ux = -0.1 N, uy = ux cot(30 deg): the net thrust is along -y,
        so the chaser stays on the y axis. The y thruster (uy < 0) exhausts along +R e_y, 30
        deg from the direction to the port; the x thruster along +R e_x, 60 deg from it.
        """
        ux = -0.1
        uy = ux / math.tan(self.PHI)
        q = rot.axis_angle((0.0, 0.0, 1.0), self.PHI)
        d = h.base_scenario(start_r=(0.0, -15.0, 0.0), start_v=(0.0, 0.2, 0.0))
        d["start"]["attitude_quaternion"] = list(q)
        times = np.arange(0.0, 61.0, 5.0)
        ctrl = np.tile([ux, uy, 0.0, 0.0, 0.0, 0.0], (len(times), 1))
        return h.plan_rows(d, times, ctrl)

    def ap(self, half):
        return {"port": {"position": [0.0, 0.0, 0.0], "axis": [0.0, -1.0, 0.0]},
                "plume": {"range_m": 20.0, "half_angle_deg": half}}

    def test_on_limit_inside_outside(self):
        rows = self.braking_rows()
        self.assertLess(np.abs(rows[:, 1]).max(), 1e-12)       # stays on the y axis
        c = self.assert_rule(run(rows, self.ap(30.0)), "approach.plume", True, 0)
        self.assertEqual(c["thruster_axis"], "y")
        c = self.assert_rule(run(rows, self.ap(29.99)), "approach.plume", True, 1)
        self.assertAlmostEqual(c["margin"], 0.01, places=9)
        c = self.assert_rule(run(rows, self.ap(30.01)), "approach.plume", False, -1)
        self.assertAlmostEqual(c["margin"], -0.01, places=9)
        # beyond the plume range nothing applies
        far = dict(self.ap(45.0), plume={"range_m": 5.0, "half_angle_deg": 45.0})
        c = self.assert_rule(run(rows, far), "approach.plume", True)
        self.assertIsNone(c["margin"])

    def hover_rows(self, uy):
        d = h.base_scenario(start_r=(0.0, -10.0, 0.0))
        times = np.arange(0.0, 21.0, 5.0)
        ctrl = np.tile([0.0, uy, 0.0, 0.0, 0.0, 0.0], (len(times), 1))
        return h.plan_rows(d, times, ctrl)

    def test_sign_convention_and_firing_threshold(self):
        ap = self.ap(30.0)
        # uy > 0 exhausts along -e_y, away from the port: 180 deg
        c = self.assert_rule(run(self.hover_rows(0.1), ap), "approach.plume", True, 1)
        self.assertAlmostEqual(c["angle_deg"], 180.0, places=6)
        # uy < 0 exhausts along +e_y, straight at the port
        c = self.assert_rule(run(self.hover_rows(-0.1), ap), "approach.plume", False, -1)
        self.assertAlmostEqual(c["angle_deg"], 0.0, places=6)
        # below 1e-9 of max_thrust a thruster is not firing
        c = self.assert_rule(run(self.hover_rows(-1e-12), ap), "approach.plume", True)
        self.assertIsNone(c["margin"])
        self.assert_rule(run(self.hover_rows(-1e-6), ap), "approach.plume", False, -1)

    def test_at_the_port_is_skipped(self):
        ap = scenario.load_scenario(scenario_for(self.hover_rows(0.1),
                                                 self.ap(30.0)), load_meshes=False).approach
        r = np.array([[0.0, 0.0, 0.0], [0.0, -5.0, 0.0]])
        q = np.tile([1.0, 0.0, 0.0, 0.0], (2, 1))
        poses = sampling.Poses(np.array([0.0, 1.0]), r, np.zeros_like(r), q, np.array([0, 0]))
        ctrl = np.array([[0.0, 0.1, 0.0, 0.0, 0.0, 0.0]])
        res = appr.plume_rule(ap, poses, ctrl, (1.0, 1.0, 1.0), 1e-3)
        self.assertEqual(res["skipped_at_port"], 1)
        self.assertIn("skipped", res["note_port"])
        self.assertEqual(res["evaluated"], 1)


class TestPassiveSafety(unittest.TestCase, Checks):
    def test_free_space_exact_closest_point(self):
        ap = {"keep_out_sphere": {"center": [0.0, 0.0, 0.0], "radius_m": 20.0},
              "passive_safety": {"horizon_s": 1800.0}}
        for delta, passed, sign in ((0.0, True, 0), (0.01, True, 1), (-0.01, False, -1)):
            rows = h.coast_rows([-100.0, 20.0 + delta, 0.0], [0.1, 0.0, 0.0], 10.0, rows=3)
            c = self.assert_rule(run(rows, ap), "approach.passive_safety", passed, sign)
            self.assertEqual(c["row"], 0)                  # row 0 drifts the longest
            self.assertAlmostEqual(c["drift_time_s"], 1000.0, places=6)
            self.assertAlmostEqual(c["margin"], delta, places=9)
        # with a 500 s horizon the drift from row 0 never gets that close
        ap["passive_safety"]["horizon_s"] = 500.0
        rows = h.coast_rows([-100.0, 19.0, 0.0], [0.1, 0.0, 0.0], 10.0, rows=3)
        self.assert_rule(run(rows, ap), "approach.passive_safety", True, 1)

    def hcw_rows(self, y_at_closest, t_closest=1200.0, vz=0.05):
        """Free drift under HCW that is closest to the origin (distance |y|) at t_closest.

        At t_closest: r = (0, y, 0), v = (0, 0, vz); x = vx = vy = 0 keeps the in-plane motion
        at rest, so the drift is z = vz/n sin(n (t - t_closest)) and the distance
        sqrt(y^2 + z^2), smallest (= |y|) at t_closest only, within 1800 s.
        """
        r1, v1 = np.array([0.0, y_at_closest, 0.0]), np.array([0.0, 0.0, vz])
        r0, v0 = dynamics.free_drift(N_HCW, r1, v1, np.array(-t_closest))
        d = h.base_scenario(start_r=tuple(r0), start_v=tuple(v0),
                            dynamics={"model": "hcw", "mean_motion_rad_s": N_HCW})
        times = np.array([0.0, 5.0, 10.0])
        return h.plan_rows(d, times, np.zeros((3, 6)))

    def test_hcw_on_limit_inside_outside(self):
        dyn = {"model": "hcw", "mean_motion_rad_s": N_HCW}
        ap = {"keep_out_sphere": {"center": [0.0, 0.0, 0.0], "radius_m": 20.0},
              "passive_safety": {"horizon_s": 1800.0}}
        for y, passed, sign in ((-20.0, True, 0), (-20.01, True, 1), (-19.99, False, -1)):
            c = self.assert_rule(run(self.hcw_rows(y), ap, dyn), "approach.passive_safety",
                                 passed, sign)
            self.assertAlmostEqual(c["margin"], -20.0 - y, places=7)
            self.assertAlmostEqual(c["drift_time_s"], 1200.0, delta=0.01)

    def test_hcw_late_entry_needs_the_long_horizon(self):
        dyn = {"model": "hcw", "mean_motion_rad_s": N_HCW}
        rows = self.hcw_rows(-19.0)
        # the drift from row 0 enters the sphere only after 1000 s
        r, _ = dynamics.free_drift(N_HCW, rows[0, 1:4], rows[0, 4:7], np.arange(0.0, 1001.0))
        self.assertGreater(np.linalg.norm(r, axis=1).min(), 20.0)
        for horizon, passed in ((1800.0, False), (500.0, True)):
            ap = {"keep_out_sphere": {"center": [0.0, 0.0, 0.0], "radius_m": 20.0},
                  "passive_safety": {"horizon_s": horizon}}
            self.assert_rule(run(rows, ap, dyn), "approach.passive_safety", passed)

    def test_hcw_minimum_matches_dense_sampling(self):
        rng = np.random.default_rng(31)
        for _ in range(5):
            r0 = rng.normal(size=(1, 3)) * 60.0
            v0 = rng.normal(size=(1, 3)) * 0.1
            c = rng.normal(size=3) * 10.0
            zone = keep_out.sphere(c, 0.0)
            dmin, tmin = appr._drift_min_signed_distance(N_HCW, r0, v0, zone, 1800.0)
            t = np.arange(0.0, 1800.0 + 1e-9, 0.01)
            r, _ = dynamics.free_drift(N_HCW, r0[0], v0[0], t)
            d = np.linalg.norm(r - c, axis=1)
            self.assertLessEqual(dmin[0], d.min() + 1e-12)
            self.assertLess(d.min() - dmin[0], 1e-6)

    def test_rows_in_the_corridor_are_exempt(self):
        ap = {"port": {"position": [0.0, -20.0, 0.0], "axis": [0.0, -1.0, 0.0]},
              "cone": {"half_angle_deg": 10.0, "range_m": 30.0},
              "keep_out_sphere": {"center": [0.0, 0.0, 0.0], "radius_m": 20.0},
              "passive_safety": {"horizon_s": 1800.0}}
        rows = h.coast_rows([0.0, -45.0, 0.0], [0.0, 0.05, 0.0], 100.0, rows=11)
        c = self.assert_rule(run(rows, ap), "approach.passive_safety", True)
        self.assertEqual(c["rows_checked"], 0)
        ap["cone"]["range_m"] = 20.0        # only the last row (y = -40) is still inside
        c = self.assert_rule(run(rows, ap), "approach.passive_safety", False, -1)
        self.assertEqual(c["rows_checked"], 10)


class TestCorridor(unittest.TestCase):
    def test_membership(self):
        ap = scenario.load_scenario(scenario_for(h.coast_rows([0, 0, 0], [0, 0, 0], 1.0, 2), {
            "port": {"position": [1.0, 0.0, 0.0], "axis": [1.0, 0.0, 0.0]},
            "cone": {"half_angle_deg": 45.0, "range_m": 10.0}}), load_meshes=False).approach
        pts = np.array([[1.0, 0.0, 0.0], [5.0, 3.9, 0.0], [5.0, 4.1, 0.0], [12.0, 0.0, 0.0],
                        [0.0, 0.0, 0.0]])
        self.assertEqual(list(appr.corridor_mask(ap, pts)), [True, True, False, False, False])


if __name__ == "__main__":
    unittest.main()
