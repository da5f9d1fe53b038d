#!/usr/bin/python3
"""The docking-approach family benchmark (issue 12), driving sbmpo-plan with its defaults.

N random approach scenarios under HCW at 400 km: the target a 1.4 m sphere at the origin
(flagged as the target's body), a port 2 m out along one of +-x (R-bar), +-y (V-bar), +-z
(H-bar) (cycled), the docking tolerance of the shipped scenarios (0.1 m, 0.01 m/s, 2 deg,
0.5 deg/s) around a 0.02 m/s contact velocity, a cone of 8-15 deg and 30 m, closing speed 0.01/m with a 0.03 m/s floor,
a 20 m keep-out sphere, a 20 m / 30 deg plume rule, 1800 s passive safety; the start at rest
100-300 m from the target in a uniformly random direction. A start that breaks a rule itself
(sbmpo-plan exits 2, e.g. an H-bar point at rest drifts through the target) is redrawn and
counted. Each plan is replayed by the independent verifier (scripts/verify/sbmpo_verify.py):
"solved" means sbmpo-plan solved it AND the verifier passes every check, every approach
margin >= 0.

The same scenarios with the constraints removed (no approach block, no target obstacle, the
goal velocity kept) are planned too, and their plans are checked by the verifier against the
constrained scenario: the fraction that would break each rule.

Usage: /usr/bin/python3 bench/approach_family.py --cli build/src/sbmpo-plan --out build/bench/approach_family [-n 30] [--seed 1]
Writes OUT/results.md (the table) and OUT/results.json. Exit 0, or 1 when fewer than
--require-solved scenarios were solved and verified.
"""
import argparse
import json
import math
import os
import random
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "scripts", "verify"))
from sbmpo_verify import verify  # noqa: E402

RULES = ["cone", "closing_speed", "keep_out_sphere", "plume", "passive_safety"]
AXES = [("+V-bar", (0, 1, 0)), ("-V-bar", (0, -1, 0)), ("+R-bar", (1, 0, 0)), ("-R-bar", (-1, 0, 0)),
        ("+H-bar", (0, 0, 1)), ("-H-bar", (0, 0, -1))]


def scenario_text(name, start, axis, half_deg, constrained):
    port = [2.0 * a for a in axis]
    vel = [-0.02 * a for a in axis]
    lines = ["name: %s" % name,
             "dynamics: {model: hcw, orbit_altitude_km: 400}",
             "start: {position: [%.6f, %.6f, %.6f]}" % tuple(start),
             "goal: {position: [%g, %g, %g], velocity: [%g, %g, %g]," % (tuple(port) + tuple(vel)),
             "       tolerance: {position: 0.1, velocity: 0.01, attitude_deg: 2.0, angular_velocity_deg_s: 0.5}}"]
    if constrained:
        lines += ["obstacles:",
                  "  - sphere: {center: [0, 0, 0], radius: 1.4, target: true}",
                  "approach:",
                  "  port: {position: [%g, %g, %g], axis: [%g, %g, %g]}" % (tuple(port) + tuple(axis)),
                  "  cone: {half_angle_deg: %.4f, range_m: 30.0}" % half_deg,
                  "  closing_speed: {per_m: 0.01, floor_mps: 0.03}",
                  "  keep_out_sphere: {center: [0, 0, 0], radius_m: 20.0}",
                  "  plume: {range_m: 20.0, half_angle_deg: 30.0}",
                  "  passive_safety: {horizon_s: 1800.0}"]
    return "\n".join(lines) + "\n"


def run_cli(cli, yaml_path, out_dir, tag):
    csv = os.path.join(out_dir, tag + ".csv")
    js = os.path.join(out_dir, tag + ".json")
    p = subprocess.run([cli, yaml_path, "--out", csv, "--summary", js, "--partial", "--quiet"],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=120)
    summary = None
    if os.path.exists(js) and p.returncode in (0, 1):
        with open(js) as f:
            summary = json.load(f)
    return p.returncode, p.stderr.strip(), csv, summary


def approach_failures(report):
    out = {}
    for r in RULES:
        c = report["checks"].get("approach." + r)
        out[r] = c is not None and not c.get("pass", True)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("-n", type=int, default=30)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--require-solved", type=int, default=0,
                    help="exit 1 when fewer scenarios are solved and verified (for ctest)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rng = random.Random(a.seed)
    rows, redrawn = [], 0
    i = 0
    while len(rows) < a.n:
        label, axis = AXES[len(rows) % len(AXES)]
        half = rng.uniform(8.0, 15.0)
        while True:
            d = [rng.gauss(0, 1) for _ in range(3)]
            nd = math.sqrt(sum(x * x for x in d))
            dist = rng.uniform(100.0, 300.0)
            start = [dist * x / nd for x in d]
            name = "family-%03d" % i
            i += 1
            ypath = os.path.join(a.out, name + ".yaml")
            with open(ypath, "w") as f:
                f.write(scenario_text(name, start, axis, half, True))
            rc, err, csv, summ = run_cli(a.cli, ypath, a.out, name)
            if rc == 2 and "approach." in err:
                redrawn += 1
                continue
            break
        row = {"name": name, "axis": label, "half_angle_deg": half, "start_m": dist, "rc": rc, "error": err}
        row["planned"] = rc == 0
        row["time_s"] = summ["planning_time_s"] if summ else None
        row["delta_v_mps"] = summ["delta_v_mps"] if summ and rc == 0 else None
        row["margins"] = summ.get("approach_margins") if summ else None
        ok = False
        if rc == 0:
            rep = verify(ypath, csv)
            ok = bool(rep["verified"])
            row["failed_checks"] = rep.get("failed_checks")
        row["verified"] = ok
        # the same without the constraints
        upath = os.path.join(a.out, name + "-free.yaml")
        with open(upath, "w") as f:
            f.write(scenario_text(name + "-free", start, axis, half, False))
        urc, uerr, ucsv, usumm = run_cli(a.cli, upath, a.out, name + "-free")
        row["free_planned"] = urc == 0
        row["free_time_s"] = usumm["planning_time_s"] if usumm else None
        row["free_delta_v_mps"] = usumm["delta_v_mps"] if usumm and urc == 0 else None
        if urc == 0:
            rep = verify(ypath, ucsv, check_goal=False)
            row["free_violations"] = approach_failures(rep)
        rows.append(row)
        print("%s %s %.1f deg %.0f m: rc %d verified %s t %.3f s | free rc %d" % (
            name, label, half, dist, rc, ok, row["time_s"] or -1, urc), flush=True)

    n = len(rows)
    solved = [r for r in rows if r["verified"]]
    times = [r["time_s"] for r in rows if r["time_s"] is not None]
    ftimes = [r["free_time_s"] for r in rows if r["free_time_s"] is not None]
    both = [r for r in rows if r["verified"] and r["free_planned"]]
    free_planned = [r for r in rows if r["free_planned"]]
    lines = ["| quantity | value |", "|---|---|",
             "| scenarios | %d (%d starts redrawn: the start itself broke a rule) |" % (n, redrawn),
             "| solved by sbmpo-plan and verified (all margins >= 0) | %d / %d (%.0f %%) |" % (
                 len(solved), n, 100.0 * len(solved) / n),
             "| planned (exit 0) | %d / %d |" % (sum(r["planned"] for r in rows), n),
             "| median planning time, constrained (all runs) | %s s |" % (
                 "%.3f" % statistics.median(times) if times else "-"),
             "| median planning time, constraints removed | %s s |" % (
                 "%.3f" % statistics.median(ftimes) if ftimes else "-")]
    if both:
        lines.append("| median delta-v, constrained / removed (%d pairs) | %.3f / %.3f m/s |" % (
            len(both), statistics.median(r["delta_v_mps"] for r in both),
            statistics.median(r["free_delta_v_mps"] for r in both)))
    for rule in RULES:
        k = sum(1 for r in free_planned if r.get("free_violations", {}).get(rule))
        lines.append("| constraints removed: plans breaking `%s` | %d / %d |" % (rule, k, len(free_planned)))
    by_axis = {}
    for r in rows:
        by_axis.setdefault(r["axis"], [0, 0])
        by_axis[r["axis"]][1] += 1
        by_axis[r["axis"]][0] += r["verified"]
    lines.append("| solved per port axis | %s |" % ", ".join(
        "%s %d/%d" % (k, v[0], v[1]) for k, v in sorted(by_axis.items())))
    text = "\n".join(lines) + "\n"
    with open(os.path.join(a.out, "results.md"), "w") as f:
        f.write(text)
    with open(os.path.join(a.out, "results.json"), "w") as f:
        json.dump(rows, f, indent=1)
    print(text)
    if len(solved) < a.require_solved:
        print("FAILED: %d solved and verified, %d required" % (len(solved), a.require_solved))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
