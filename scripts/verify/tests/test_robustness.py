"""Seeded mutations of a scenario and a plan: the verifier answers or raises InputError."""
import copy
import json
import random
import unittest
import warnings

import numpy as np
import yaml

from tests import helpers as h
from sbmpo_verifier import InputError, plan_csv, verify


def _base():
    with open(h.DATA + "/minimal.yaml") as f:
        d = yaml.safe_load(f)
    d["obstacles"] = [{"sphere": {"center": [-10.0, 5.0, 10.0], "radius": 2.0}},
                      {"box": {"center": [-5.0, 0.0, -5.0], "size": [1, 2, 3],
                               "attitude_euler_deg": [10, 20, 30]}},
                      {"cylinder": {"center": [0.0, 8.0, 0.0], "radius": 1, "length": 3,
                                    "target": True}}]
    d["approach"] = {"port": {"position": [0, -2, 0], "axis": [0, -1, 0]},
                     "cone": {"half_angle_deg": 10, "range_m": 5},
                     "closing_speed": {"per_m": 0.01, "floor_mps": 0.03},
                     "keep_out_sphere": {"center": [0, 0, 0], "radius_m": 3},
                     "plume": {"range_m": 5, "half_angle_deg": 30},
                     "passive_safety": {"horizon_s": 200}}
    d["dynamics"] = {"model": "hcw", "mean_motion_rad_s": 0.001, "gravity_gradient": True}
    return d


def _paths(node, prefix=()):
    items = node.items() if isinstance(node, dict) else (
        enumerate(node) if isinstance(node, list) else [])
    for k, v in items:
        yield prefix + (k,)
        yield from _paths(v, prefix + (k,))


VALUES = [None, 0, -1, 1e300, float("nan"), "abc", "1e-3", [], [1], [1, 2, 3],
          [[1, 0, 0], [0, 1, 0], [0, 0, 1]], {}, True, "hcw", [0, 0, 0, 0], 1e11]


class TestMutations(unittest.TestCase):
    def check(self, scenario, rows):
        try:
            rep = verify(scenario, rows)
        except InputError as e:
            self.assertNotIn("\n", str(e))
            return
        self.assertIn(rep["verified"], (True, False))
        json.dumps(rep, allow_nan=False)

    def test_scenario_mutations(self):
        base = _base()
        rows = plan_csv.read_plan(h.DATA + "/minimal.csv")
        paths = list(_paths(base))
        rng = random.Random(7)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            for _ in range(80):
                d = copy.deepcopy(base)
                for _ in range(rng.randint(1, 3)):
                    p = rng.choice(paths)
                    node = d
                    try:
                        for k in p[:-1]:
                            node = node[k]
                        node[p[-1]] = copy.deepcopy(rng.choice(VALUES))
                    except (KeyError, IndexError, TypeError):
                        pass
                self.check(d, rows)

    def test_plan_mutations(self):
        base = _base()
        rows0 = plan_csv.read_plan(h.DATA + "/minimal.csv")
        rng = np.random.default_rng(8)
        values = [0.0, -0.0, 1e300, -1e300, 1e-300, 1e6, -5.0, 1.0, 1e11]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            for _ in range(60):
                rows = rows0.copy()
                for _ in range(rng.integers(1, 4)):
                    rows[rng.integers(0, len(rows)), rng.integers(0, 20)] = values[
                        rng.integers(0, len(values))]
                self.check(base, rows)


if __name__ == "__main__":
    unittest.main()
