"""End to end on golden plans of the frozen planner build, and tampered copies of them."""
import os
import time
import unittest

import numpy as np
import yaml

from tests import helpers as h
from sbmpo_verifier import InputError, plan_csv, verify


def golden(name):
    return os.path.join(h.DATA, name + ".yaml"), os.path.join(h.DATA, name + ".csv")


def scenario_dict(name):
    with open(golden(name)[0]) as f:
        return yaml.safe_load(f)


def rows_of(name):
    return plan_csv.read_plan(golden(name)[1])


class TestGoldenPlans(unittest.TestCase):
    def test_solved_examples_verify(self):
        for name in ("minimal", "paper-uncluttered-docking", "docking-box-target",
                     "debris-mesh"):
            rep = verify(*golden(name))
            self.assertTrue(rep["verified"], "%s: %s" % (name, rep["failures"]))
            self.assertEqual(rep["failed_checks"], [])
            for check in ("format", "start", "controls", "replay", "goal", "obstacles"):
                self.assertTrue(rep["checks"][check]["pass"], check)

    def test_paper_cluttered_replay_deviation_is_reported(self):
        # Known finding: the planner integrates each 5 s step with a single RK4 step while the
        # chaser slews, and its CSV ends 2.2 mm from the converged replay, above the default
        # 1e-3 m. Every other check passes; with a 5 mm replay tolerance the plan verifies.
        rep = verify(*golden("paper-cluttered"))
        self.assertEqual(rep["failed_checks"], ["replay"])
        self.assertAlmostEqual(rep["replay_deviation"]["position_m"], 2.18e-3, delta=0.05e-3)
        self.assertLess(rep["replay_deviation"]["velocity_mps"], 1e-4)
        self.assertIn("row 51", rep["failures"][0])
        rep = verify(*golden("paper-cluttered"), replay_position_tol_m=5e-3)
        self.assertTrue(rep["verified"], rep["failures"])
        self.assertGreater(rep["checks"]["obstacles"]["min_clearance_m"], 0.48)

    def test_partial_path_fails_only_the_goal(self):
        rep = verify(*golden("no-solution"))
        self.assertEqual(rep["failed_checks"], ["goal"])
        self.assertGreater(rep["goal_error"]["position_m"], 10.0)
        rep = verify(*golden("no-solution"), check_goal=False)
        self.assertTrue(rep["verified"])
        self.assertIsNone(rep["checks"]["goal"]["pass"])

    def test_summary(self):
        rep = verify(*golden("docking-box-target"))
        s = rep["summary"]
        rows = rows_of("docking-box-target")
        self.assertAlmostEqual(s["duration_s"], rows[-1, 0])
        self.assertAlmostEqual(s["delta_v_L2_mps"], 1.3868, delta=1e-4)    # planner's figure
        chords = np.linalg.norm(np.diff(rows[:, 1:4], axis=0), axis=1).sum()
        self.assertGreaterEqual(s["path_length_m"], chords - 1e-6)
        self.assertLess(s["path_length_m"], chords * 1.01)
        self.assertGreaterEqual(s["delta_v_L1_mps"], s["delta_v_L2_mps"])

    def test_dict_and_rows_api(self):
        d = scenario_dict("debris-mesh")
        rep = verify(d, rows_of("debris-mesh"), base_dir=h.DATA)
        self.assertTrue(rep["verified"], rep["failures"])
        with self.assertRaises(InputError):
            verify(d, rows_of("debris-mesh"))          # meshes not found from the cwd
        with self.assertRaises(InputError):
            verify(d, rows_of("debris-mesh"), base_dir=h.DATA, no_such_option=1)

    def test_speed(self):
        best = min(self._time(golden("paper-cluttered")) for _ in range(2))
        self.assertLess(best, 1.0)

    @staticmethod
    def _time(pair):
        t0 = time.perf_counter()
        verify(*pair)
        return time.perf_counter() - t0


class TestTampered(unittest.TestCase):
    def test_tampered_control(self):
        rows = rows_of("docking-box-target")
        k = int(np.nonzero(np.abs(rows[:, 14]) > 0.2)[0][1])
        rows[k, 14] *= 0.95                       # within the limits, but not what was flown
        rep = verify(golden("docking-box-target")[0], rows)
        self.assertIn("replay", rep["failed_checks"])
        self.assertNotIn("controls", rep["failed_checks"])
        rows[3, 15] = 1.5                         # over max_thrust
        rep = verify(golden("docking-box-target")[0], rows)
        self.assertIn("controls", rep["failed_checks"])
        self.assertEqual(rep["checks"]["controls"]["row"], 3)
        self.assertEqual(rep["checks"]["controls"]["worst_control"], "uy")
        self.assertAlmostEqual(rep["checks"]["controls"]["worst_ratio"], 1.5)

    def test_tampered_torque(self):
        rows = rows_of("paper-uncluttered-docking")
        k = int(np.nonzero(np.abs(rows[:, 17]) > 1e-3)[0][0])
        rows[k, 17] *= 0.9
        rep = verify(golden("paper-uncluttered-docking")[0], rows)
        self.assertIn("replay", rep["failed_checks"])

    def test_shifted_final_row(self):
        rows = rows_of("minimal")
        rows[-1, 1] += 0.01
        rep = verify(golden("minimal")[0], rows)
        self.assertEqual(rep["failed_checks"], ["replay"])
        self.assertEqual(rep["checks"]["replay"]["components"]["position_m"]["row"],
                         len(rows) - 1)
        self.assertAlmostEqual(rep["replay_deviation"]["position_m"], 0.01, delta=1e-6)

    def test_obstacle_moved_onto_the_path(self):
        d = scenario_dict("docking-box-target")
        rows = rows_of("docking-box-target")
        d["obstacles"][1]["box"]["center"] = rows[10, 1:4].tolist()
        rep = verify(d, rows)
        self.assertEqual(rep["failed_checks"], ["obstacles"])
        ob = rep["checks"]["obstacles"]
        self.assertLess(ob["min_clearance_m"], 0.0)
        self.assertEqual(ob["worst_obstacle"], "obstacles[1].box")
        self.assertIn("obstacles[1].box", rep["failures"][0])
        # a sphere that only grazes: clearance positive but below clearance_m - 0.02
        d = scenario_dict("minimal")
        rows = rows_of("minimal")
        c = rows[8, 1:4] + np.array([0.0, 0.0, 0.5 + 1.0 + 0.3])
        d["obstacles"] = [{"sphere": {"center": c.tolist(), "radius": 1.0}}]
        rep = verify(d, rows)
        self.assertEqual(rep["failed_checks"], ["obstacles"])
        ob = rep["checks"]["obstacles"]["per_obstacle"][0]
        self.assertGreater(ob["min_clearance_m"], 0.0)
        self.assertLess(ob["min_clearance_m"], 0.48)

    def test_start_changed(self):
        d = scenario_dict("minimal")
        d["start"]["position"][0] += 0.1
        rep = verify(d, rows_of("minimal"))
        self.assertEqual(rep["failed_checks"], ["start"])
        self.assertAlmostEqual(rep["checks"]["start"]["components"]["position_m"]["value"], 0.1,
                               places=9)
        d = scenario_dict("minimal")
        d["start"]["attitude_euler_deg"] = [0.0, 0.0, 1e-3]
        rep = verify(d, rows_of("minimal"))
        self.assertEqual(rep["failed_checks"], ["start"])

    def test_format_failures(self):
        rows = rows_of("minimal")
        bad = rows.copy()
        bad[4, 0] = bad[3, 0]
        rep = verify(golden("minimal")[0], bad)
        self.assertEqual(rep["failed_checks"], ["format"])
        self.assertIsNone(rep["checks"]["replay"]["pass"])
        bad = rows.copy()
        bad[:, 0] += 1.0
        self.assertEqual(verify(golden("minimal")[0], bad)["failed_checks"], ["format"])
        bad = rows.copy()
        bad[2, 7] *= 1.001
        self.assertEqual(verify(golden("minimal")[0], bad)["failed_checks"], ["format"])

    def test_applied_controls_slack(self):
        rows = rows_of("minimal")
        k = int(np.argmax(np.abs(rows[:, 14])))
        rows[k, 14] = 1.05 * np.sign(rows[k, 14])          # max_thrust is 1 N
        scen = golden("minimal")[0]
        rep = verify(scen, rows, check_goal=False, replay_position_tol_m=1.0,
                     replay_velocity_tol_mps=1.0)
        self.assertEqual(rep["failed_checks"], ["controls"])
        rep = verify(scen, rows, check_goal=False, replay_position_tol_m=1.0,
                     replay_velocity_tol_mps=1.0, applied_controls=True)
        self.assertTrue(rep["verified"])
        self.assertAlmostEqual(rep["checks"]["controls"]["worst_ratio"], 1.05)


class TestHCWPlan(unittest.TestCase):
    def test_forced_plan_under_hcw_with_gravity_gradient(self):
        d = h.base_scenario(start_r=(-60.0, 40.0, 10.0), start_v=(0.02, -0.01, 0.0),
                            dynamics={"model": "hcw", "orbit_altitude_km": 400,
                                      "gravity_gradient": True},
                            spacecraft={"inertia": [10.0, 16.0, 22.0]},
                            obstacles=[{"sphere": {"center": [-30.0, 20.0, 5.0],
                                                   "radius": 3.0}}])
        d["start"]["attitude_euler_deg"] = [20.0, -10.0, 5.0]
        rng = np.random.default_rng(41)
        times = np.concatenate([[0.0], np.cumsum(rng.uniform(3.0, 8.0, 30))])
        ctrl = np.hstack([rng.uniform(-1, 1, (31, 3)), rng.uniform(-0.05, 0.05, (31, 3))])
        rows = h.plan_rows(d, times, ctrl)
        rep = verify(d, rows, check_goal=False)
        self.assertTrue(rep["verified"], rep["failures"])
        self.assertLess(rep["replay_deviation"]["position_m"], 1e-7)
        self.assertLess(rep["replay_deviation"]["attitude_rad"], 1e-9)
        # the same controls in free space are a different trajectory
        d_free = dict(d, dynamics={"model": "free_space"})
        rep = verify(d_free, rows, check_goal=False)
        self.assertIn("replay", rep["failed_checks"])
        # and without the gravity-gradient torque the attitude differs
        d_nogg = dict(d, dynamics={"model": "hcw", "orbit_altitude_km": 400})
        rep = verify(d_nogg, rows, check_goal=False)
        self.assertGreater(rep["replay_deviation"]["attitude_rad"], 1e-7)


class TestTargetObstacles(unittest.TestCase):
    """A target-body obstacle may be approached closer than clearance_m inside the corridor."""

    def rows(self):
        # straight along -x toward a box target whose face is at x = 2: stop 0.1 m short
        return h.coast_rows([-30.0, 0.0, 0.0], [0.1, 0.0, 0.0], (30.0 + 1.4) / 0.1, rows=33)

    def scen(self, target, cone=True):
        rows = self.rows()
        d = {"start": {"position": rows[0, 1:4].tolist(), "velocity": [0.1, 0.0, 0.0]},
             "goal": {"position": rows[-1, 1:4].tolist()},
             "obstacles": [{"box": {"center": [4.0, 0.0, 0.0], "size": [4.0, 3.0, 3.0],
                                    "target": target}}],
             "approach": {"port": {"position": [2.0, 0.0, 0.0], "axis": [-1.0, 0.0, 0.0]}}}
        if cone:
            d["approach"]["cone"] = {"half_angle_deg": 10.0, "range_m": 20.0}
        return d

    def test_corridor_exemption(self):
        rows = self.rows()
        rep = verify(self.scen(True), rows, check_goal=False)
        self.assertTrue(rep["verified"], rep["failures"])
        ob = rep["checks"]["obstacles"]["per_obstacle"][0]
        self.assertAlmostEqual(ob["min_clearance_m"], 0.1, places=9)
        self.assertAlmostEqual(ob["in_corridor_min_clearance_m"], 0.1, places=9)
        self.assertGreater(ob["outside_corridor_min_clearance_m"], 19.0)
        for d in (self.scen(False), self.scen(True, cone=False)):
            rep = verify(d, rows, check_goal=False)
            self.assertEqual(rep["failed_checks"], ["obstacles"])
            self.assertAlmostEqual(rep["checks"]["obstacles"]["margin"], 0.1 - 0.48, places=9)


if __name__ == "__main__":
    unittest.main()
