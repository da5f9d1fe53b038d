"""The C++ two-body truth (include/sbmpo/spacecraft/sim/two_body.hpp) against this verifier's own
two-body replay (sbmpo_verifier/two_body.py): every flight written by the C++ program
tests/sim/replay/write_truth_runs is replayed from its first row with its applied controls, and
each row's state must agree within the tolerances its JSON states.

ctest runs this with SBMPO_TRUTH_RUNS set to the folder the program wrote
(ctest --test-dir build -R verify_truth_replay). Without it (the verify_unit discovery run) the
test is skipped: there is nothing to compare, and ctest runs it once with the flights."""
import glob
import json
import os
import unittest

import numpy as np

from tests import helpers  # noqa: F401  (puts the verifier on sys.path)
from sbmpo_verifier import plan_csv, two_body


class TruthReplay(unittest.TestCase):
    def test_every_flight_agrees(self):
        d = os.environ.get("SBMPO_TRUTH_RUNS")
        if not d:
            self.skipTest("SBMPO_TRUTH_RUNS is not set (ctest -R verify_truth_replay sets it)")
        files = sorted(glob.glob(os.path.join(d, "*.json")))
        if not files:
            self.fail("SBMPO_TRUTH_RUNS=%s holds no flights" % d)
        names = set()
        for path in files:
            with open(path) as f:
                meta = json.load(f)
            names.add(meta["name"])
            rows = plan_csv.read_plan(path[:-5] + ".csv")
            truth = two_body.Truth.from_dict(meta["truth"])
            sc = meta["spacecraft"]
            replayed = two_body.replay(rows, truth, sc["mass_kg"], np.array(sc["inertia_kgm2"]))
            report = two_body.compare(rows, replayed)
            tol = meta["agreement"]
            with self.subTest(flight=meta["name"]):
                for key in ("position_m", "velocity_mps", "attitude_rad", "rate_radps"):
                    self.assertLessEqual(report[key]["max"], tol[key],
                                         "%s: %s differs by %.3g at row %d (t = %.1f s)"
                                         % (meta["name"], key, report[key]["max"], report[key]["row"],
                                            report[key]["t_s"]))
                # The flight went somewhere: a replay that stood still would not agree.
                travel = np.linalg.norm(rows[-1, 1:4] - rows[0, 1:4])
                self.assertGreater(travel, 10.0, meta["name"])
        self.assertEqual(names, {"approach_pwm_j2", "coast_day_j2_eccentric", "slew_leading_pulses"})


if __name__ == "__main__":
    unittest.main()
