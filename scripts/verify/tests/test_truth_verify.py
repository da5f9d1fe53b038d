"""verify(truth=...): an executed run flown in the two-body (+J2) truth is replayed in that truth
(sbmpo_verifier/two_body.py's dense_replay), which verify_campaign.py asks for when the campaign
JSON names it; the scenario's HCW replay does not reproduce such a run. Also dense_replay's rows
are replay()'s."""
import math
import unittest

import numpy as np

from tests import helpers as h
from sbmpo_verifier import two_body as tb, verify

N400 = math.sqrt(tb.MU / (tb.R_EARTH + 400e3) ** 3)
TRUTH = {"model": "two_body", "j2": True, "gravity_gradient": False, "mean_motion_rad_s": N400,
         "elements": {"eccentricity": 0.0, "inclination_deg": 51.6}}


def two_body_run():
    """A 1 km V-bar approach of 600 s in 10 s rows, 0.05 N along-track then coasting, flown in
    the two-body + J2 truth (rows (N, 20) with the applied controls)."""
    times = np.arange(0.0, 601.0, 10.0)
    rows = np.zeros((len(times), 20))
    rows[:, 0] = times
    rows[0, 1:14] = [0.0, -1000.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    rows[:30, 15] = 0.05
    truth = tb.Truth.from_dict(dict(TRUTH))
    rows[:, 1:14] = tb.replay(rows, truth, 100.0, np.diag([16.67] * 3))
    return rows


class TruthReplay(unittest.TestCase):
    def setUp(self):
        self.rows = two_body_run()
        end = self.rows[-1, 1:4]
        self.scenario = h.base_scenario(start_r=(0.0, -1000.0, 0.0), goal_r=tuple(end),
                                        dynamics={"model": "hcw", "orbit_altitude_km": 400})
        self.scenario["goal"]["velocity"] = [float(v) for v in self.rows[-1, 4:7]]

    def test_the_two_body_run_verifies_in_its_truth_only(self):
        rep = verify(self.scenario, self.rows, executed_run=True, truth=dict(TRUTH))
        self.assertTrue(rep["verified"], rep["failures"])
        self.assertEqual(rep["truth"], "two_body+J2")
        self.assertLess(rep["replay_deviation"]["position_m"], 1e-6)
        hcw = verify(self.scenario, self.rows, executed_run=True)
        self.assertFalse(hcw["verified"])
        self.assertIn("replay", hcw["failed_checks"])
        self.assertGreater(hcw["replay_deviation"]["position_m"], 1e-2)
        # A planner truth named by the JSON is the scenario's own replay.
        same = verify(self.scenario, self.rows, executed_run=True, truth={"model": "planner"})
        self.assertEqual(same["replay_deviation"], hcw["replay_deviation"])

    def test_dense_replay_lands_on_the_rows(self):
        truth = tb.Truth.from_dict(dict(TRUTH))
        st, tt, ro, ri = tb.dense_replay(self.rows[:8], truth, 100.0, np.diag([16.67] * 3), 4.0)
        self.assertEqual(len(ri), 8)
        self.assertEqual(len(st), 1 + 7 * 40)  # 10 s rows at 4 per second
        self.assertTrue(np.all(np.diff(tt) > 0.0))
        np.testing.assert_array_equal(tt[ri], self.rows[:8, 0])
        self.assertLess(np.abs(st[ri, 0:3] - self.rows[:8, 1:4]).max(), 1e-6)
        self.assertEqual(ro[0], 0)
        self.assertEqual(ro[-1], 7)


if __name__ == "__main__":
    unittest.main()
