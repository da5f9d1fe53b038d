#!/usr/bin/python3
"""The Python module's costs (issue 24 targets), measured on this machine:

  1. binding overhead: sbmpo.plan (Python call, copy of the problem, GIL release, NumPy arrays;
     the summary dict is made only when asked for) against the same C++ planner step with no
     Python in the loop (sbmpo._core.time_plan_step: copy of the problem, configure + plan on a
     reused planner, as sbmpo.plan's per-thread planner), medians over --repeats plans of each of
     the paper's scenarios (a) and (b); target: ratio <= 1.2;
  2. campaign: `sbmpo.campaign` on a 2-worker dask LocalCluster against
     `sbmpo-plan SCENARIO --closed-loop --jobs 2`, the same scenario and seed, wall clock of each,
     and whether the statistics agree (counts and spreads; latencies are wall-clock measurements
     and differ between any two campaigns); target: ratio <= 1.3.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_binding.py --plan build/src/sbmpo-plan \\
        [--repeats 30] [--runs 1000] [--skip-campaign]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import sbmpo

HERE = os.path.dirname(os.path.abspath(__file__))
SCEN = os.path.join(HERE, "..", "examples", "scenarios")


def overhead(name, repeats):
    p = sbmpo.Problem.from_yaml(os.path.join(SCEN, name))
    sbmpo.plan(p)  # warm-up (page faults of the first planner)
    cpp = sbmpo._core.time_plan_step(p._core, repeats)
    py = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        sbmpo.plan(p)
        py.append(time.perf_counter() - t0)
    a, b = statistics.median(cpp), statistics.median(py)
    print("%-22s C++ step median %.1f us, sbmpo.plan median %.1f us, ratio %.3f (%d plans each)"
          % (name, a * 1e6, b * 1e6, b / a, repeats))


def campaign(exe, runs):
    from dask.distributed import Client, LocalCluster
    path = os.path.join(SCEN, "paper-cluttered-closed-loop.yaml")
    p = sbmpo.Problem.from_yaml(path)
    with tempfile.TemporaryDirectory() as d:
        # The CLI on a copy with `runs` runs (its count comes from the file).
        text = open(path).read().replace("runs: 100 ", "runs: %d " % runs)
        scen = os.path.join(d, "c.yaml")
        with open(scen, "w") as f:
            f.write(text)
        t0 = time.perf_counter()
        subprocess.run([exe, scen, "--closed-loop", "--jobs", "2", "--out", os.path.join(d, "out"), "--quiet"],
                       check=False, capture_output=True)
        cli_s = time.perf_counter() - t0
        cli = json.load(open(os.path.join(d, "out", "paper-cluttered-closed-loop.closed_loop.json")))
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        t0 = time.perf_counter()
        c = sbmpo.campaign(p, runs=runs, client=client)
        py_s = time.perf_counter() - t0
    s = c.summary
    print("campaign %d runs: sbmpo-plan --jobs 2 %.1f s, sbmpo.campaign on a 2-worker LocalCluster %.1f s, ratio %.3f"
          % (runs, cli_s, py_s, py_s / cli_s))
    for k in ("successes", "collisions", "rule_violations", "aborted"):
        print("  %-16s CLI %s  Python %s" % (k, cli[k], s[k]))
    for k in ("delta_v_mps",):
        print("  %-16s CLI %s  Python %s" % (k, cli[k], s[k]))
    same = all(cli[k] == s[k] for k in ("successes", "collisions", "delta_v_mps", "final_error", "duration_s"))
    print("  statistics (successes, collisions, delta-v, final errors, durations) identical: %s" % same)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plan", default=os.path.join(HERE, "..", "build", "src", "sbmpo-plan"))
    ap.add_argument("--repeats", type=int, default=30)
    ap.add_argument("--runs", type=int, default=1000)
    ap.add_argument("--skip-campaign", action="store_true")
    a = ap.parse_args()
    for name in ("paper-uncluttered.yaml", "paper-cluttered.yaml"):
        overhead(name, a.repeats)
    if not a.skip_campaign:
        campaign(a.plan, a.runs)
    return 0


if __name__ == "__main__":
    sys.exit(main())
