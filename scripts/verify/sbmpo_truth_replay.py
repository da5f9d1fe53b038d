#!/usr/bin/python3
"""Replay an executed run in the two-body (+J2) truth with the verifier's own propagation
(sbmpo_verifier/two_body.py) and compare it row by row.

    /usr/bin/python3 scripts/verify/sbmpo_truth_replay.py RUN.csv SETTINGS.json [--json OUT.json]
        [--position-tol-m M] [--velocity-tol-mps V] [--attitude-tol-rad A] [--rate-tol-radps W]

RUN.csv: the plan CSV layout (an executed run's extra commanded columns are read and dropped),
the applied controls held from each row to the next, the first row the run's true start.
SETTINGS.json: {"truth": {"model": "two_body", "j2", "gravity_gradient", "mean_motion_rad_s" or
"elements": {...}}, "spacecraft": {"mass_kg", "inertia_kgm2": 3x3}} (the files
tests/sim/replay/write_truth_runs writes; "agreement" in it gives the default tolerances).

Exit codes: 0 every row within the tolerances, 1 a deviation beyond one (one line each on
stderr), 2 unreadable or invalid input (one line naming the file).
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

from sbmpo_verifier import InputError, plan_csv, two_body  # noqa: E402

KEYS = ("position_m", "velocity_mps", "attitude_rad", "rate_radps")
FLAGS = ("position_tol_m", "velocity_tol_mps", "attitude_tol_rad", "rate_tol_radps")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run")
    ap.add_argument("settings")
    ap.add_argument("--json")
    defaults = (1e-3, 1e-6, 1e-6, 1e-8)
    for flag, d in zip(FLAGS, defaults):
        ap.add_argument("--" + flag.replace("_", "-"), type=float, default=None,
                        help="default: the settings' agreement, else %g" % d)
    args = ap.parse_args(argv)
    try:
        try:
            with open(args.settings) as f:
                meta = json.load(f)
        except (OSError, ValueError) as e:
            raise InputError("%s: cannot read the settings: %s" % (args.settings, e))
        if not isinstance(meta, dict) or "truth" not in meta or "spacecraft" not in meta:
            raise InputError("%s: expected the keys truth and spacecraft" % args.settings)
        try:
            mass = float(meta["spacecraft"]["mass_kg"])
            inertia = np.array(meta["spacecraft"]["inertia_kgm2"], dtype=float).reshape(3, 3)
        except (KeyError, TypeError, ValueError) as e:
            raise InputError("%s: spacecraft: needs mass_kg and a 3x3 inertia_kgm2 (%s)"
                             % (args.settings, e))
        try:
            truth = two_body.Truth.from_dict(meta["truth"])
        except InputError as e:
            raise InputError("%s: %s" % (args.settings, e))
        rows = plan_csv.read_plan(args.run)
        replayed = two_body.replay(rows, truth, mass, inertia)
    except InputError as e:
        print(str(e), file=sys.stderr)
        return 2
    report = two_body.compare(rows, replayed)
    agreement = meta.get("agreement", {})
    failed = False
    for key, flag, d in zip(KEYS, FLAGS, defaults):
        tol = getattr(args, flag)
        if tol is None:
            tol = float(agreement.get(key, d))
        report[key]["limit"] = tol
        report[key]["pass"] = report[key]["max"] <= tol
        if not report[key]["pass"]:
            failed = True
            print("%s: %s deviates by %.3g (limit %.3g) at row %d, t = %.3f s"
                  % (args.run, key, report[key]["max"], tol, report[key]["row"], report[key]["t_s"]),
                  file=sys.stderr)
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"run": args.run, "verified": not failed, "deviations": report}, f, indent=2)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
