"""Executed closed-loop runs (sbmpo-plan --closed-loop, NAME/run-NNN.csv): the extra commanded
columns are read and dropped, the dispersed start is not held against the scenario's start, and
the obstacle check asks for no contact only."""
import os
import shutil
import tempfile
import unittest

import yaml

from tests import helpers as h
from sbmpo_verifier import plan_csv, verify


def write_executed(path, rows):
    with open(path, "w") as f:
        f.write(plan_csv.HEADER + plan_csv.EXECUTED_EXTRA + "\n")
        for r in rows:
            f.write(",".join(repr(float(x)) for x in r) + ",9,9,9,9,9,9\n")


class ExecutedRun(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="sbmpo-verify-executed-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def scenario(self, **extra):
        d = h.base_scenario(start_r=(-10.0, 0.0, 0.0), goal_r=(0.0, 0.0, 0.0), **extra)
        d["goal"]["tolerance"] = {"position": 1.0, "velocity": 0.05}
        p = os.path.join(self.tmp, "s.yaml")
        with open(p, "w") as f:
            yaml.safe_dump(d, f)
        return p

    def test_reads_the_commanded_columns_and_skips_the_start(self):
        scen = self.scenario()
        # A coast from 0.5 m off the scenario's start (the dispersed truth) that ends in the goal.
        rows = h.coast_rows((-10.5, 0.0, 0.0), (0.01, 0.0, 0.0), 1000.0)
        run = os.path.join(self.tmp, "run-000.csv")
        write_executed(run, rows)
        self.assertEqual(plan_csv.read_plan(run).shape, (11, 20))
        rep = verify(scen, run, executed_run=True)
        self.assertTrue(rep["verified"], rep["failures"])
        self.assertIsNone(rep["checks"]["start"]["pass"])
        # Without the option the start check holds it against the scenario's start.
        self.assertFalse(verify(scen, run)["verified"])

    def test_reads_the_guidance_columns(self):
        # A run that records guidance: the mode (a word) and the 13 estimate columns follow.
        scen = self.scenario()
        rows = h.coast_rows((-10.5, 0.0, 0.0), (0.01, 0.0, 0.0), 1000.0)
        run = os.path.join(self.tmp, "run-002.csv")
        with open(run, "w") as f:
            f.write(plan_csv.HEADER + plan_csv.EXECUTED_EXTRA + plan_csv.EXECUTED_GUIDANCE + "\n")
            for r in rows:
                f.write(",".join(repr(float(x)) for x in r) + ",9,9,9,9,9,9,coast" + ",0.5" * 13 + "\n")
        self.assertEqual(plan_csv.read_plan(run).shape, (11, 20))
        self.assertTrue(verify(scen, run, executed_run=True)["verified"])
        # One field short is still a structural error.
        with open(run, encoding="utf-8") as f:
            lines = f.read().split("\n")
        lines[3] = lines[3].rsplit(",", 1)[0]
        with open(run, "w") as f:
            f.write("\n".join(lines))
        with self.assertRaises(Exception):
            plan_csv.read_plan(run)

    def test_contact_fails_and_the_margin_alone_does_not(self):
        obstacle = {"sphere": {"center": [-5.0, 1.2, 0.0], "radius": 0.5}}
        scen = self.scenario(obstacles=[obstacle], planner={"clearance_m": 0.5})
        rows = h.coast_rows((-10.5, 0.0, 0.0), (0.01, 0.0, 0.0), 1000.0, rows=201)
        run = os.path.join(self.tmp, "run-001.csv")
        write_executed(run, rows)
        # The box (half-width 0.5 m) passes 0.2 m from the sphere: inside the 0.5 m planning
        # margin, not touching.
        self.assertTrue(verify(scen, run, executed_run=True)["verified"])
        touch = {"sphere": {"center": [-5.0, 0.9, 0.0], "radius": 0.5}}
        scen2 = self.scenario(obstacles=[touch])
        self.assertFalse(verify(scen2, run, executed_run=True)["verified"])


if __name__ == "__main__":
    unittest.main()
