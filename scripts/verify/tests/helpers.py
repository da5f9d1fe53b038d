"""Shared helpers of the verifier's tests (no planner binary needed)."""
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
VERIFY_DIR = os.path.dirname(HERE)
REPO = os.path.dirname(os.path.dirname(VERIFY_DIR))
DATA = os.path.join(HERE, "data")
REPO_TEST_DATA = os.path.join(REPO, "tests", "data")
if VERIFY_DIR not in sys.path:
    sys.path.insert(0, VERIFY_DIR)

from sbmpo_verifier import dynamics, scenario  # noqa: E402


def base_scenario(start_r=(0.0, 0.0, 0.0), start_v=(0.0, 0.0, 0.0), goal_r=(0.0, 0.0, 0.0),
                  **extra):
    """A scenario dict with the default spacecraft; extra keys are added at the top level."""
    d = {"start": {"position": list(start_r), "velocity": list(start_v)},
         "goal": {"position": list(goal_r)}}
    d.update(extra)
    return d


def plan_rows(scenario_dict, times, controls, x0=None, per_second=64.0):
    """CSV rows (N, 20) that follow the dynamics: a fine replay of the given controls.

    x0 defaults to the scenario's start state. controls: (N, 6), the last one unused.
    """
    sc = scenario.load_scenario(scenario_dict, load_meshes=False)
    if x0 is None:
        x0 = sc.start.as_tuple()
    controls = np.asarray(controls, dtype=float)
    rp = dynamics.replay(sc.spacecraft, sc.dynamics, np.asarray(times, float), x0, controls,
                         per_second)
    states = rp.states[rp.row_index]
    rows = np.zeros((len(times), 20))
    rows[:, 0] = times
    rows[:, 1:14] = states
    rows[:, 14:20] = controls
    rows[-1, 14:20] = 0.0
    return rows


def coast_rows(r0, v0, duration, rows=11, q=(1.0, 0.0, 0.0, 0.0)):
    """Rows of an unforced straight-line coast in free space (exact, no integration)."""
    t = np.linspace(0.0, duration, rows)
    out = np.zeros((rows, 20))
    out[:, 0] = t
    out[:, 1:4] = np.asarray(r0) + np.outer(t, v0)
    out[:, 4:7] = v0
    out[:, 7:11] = q
    return out


def write_csv(path, rows):
    from sbmpo_verifier.plan_csv import HEADER
    with open(path, "w") as f:
        f.write(HEADER + "\n")
        for r in rows:
            f.write(",".join(repr(float(x)) for x in r) + "\n")


def unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def random_quaternion(rng):
    q = rng.normal(size=4)
    return tuple(q / np.linalg.norm(q))


def deg(x):
    return math.degrees(x)
