#!/usr/bin/python3
"""Issue 19 / 21 targets in orbit, measured in one run, every claimed success replayed by the
independent verifier (scripts/verify/sbmpo_verify.py).

    /usr/bin/python3 bench/orbit_targets.py [--build build] [--outdir DIR] [--layouts 20]
        [--jobs 2] [--budget 3] [--only b,vbar,prop]

  b     paper scenario (b) on clutter layouts 1..N (bench/orbit_layouts), minimum time, library
        defaults, planned in free space and under HCW at 400 km: solved+verified and the median
        planning time of each (target: HCW >= 19/20, median <= 2x free space's).
  vbar  minimum fuel from 1 km and 5 km behind the target on the V-bar to a hold point 20 m
        behind it, HCW at 400 km, planner.fuel_time_weight_mps2 = 1e-6 (the user's price on
        time, reported): the plan's delta-v against the best impulsive two-impulse CW transfer
        over every duration up to 3 orbits (target: <= 1.10x at 1 km, <= 1.20x at 5 km).
  prop  objective min_propellant, 10 seeded rest-to-rest transfers of 100 m - 1 km (HCW at
        400 km, fuel_time_weight_mps2 = 1e-5): the plan's propellant delta-v (L1, six body-axis
        thrusters) against the best L1 two-impulse transfer of the plan's own duration. With the
        body free to turn between impulses (reaction wheels), the best L1 two-impulse transfer
        fires each impulse along one body axis, so it costs |dv1| + |dv2| (target: <= 1.05x).

The two-impulse figures are computed here from the Clohessy-Wiltshire equations (numpy), not
by the planner's code. Writes DIR/orbit_targets.md and prints it.
"""
import argparse
import concurrent.futures as cf
import json
import math
import os
import random
import statistics
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts", "verify"))
from sbmpo_verify import verify  # noqa: E402

MU_KM3 = 398600.4418
RE_KM = 6378.137


def mean_motion(alt_km):
    a = RE_KM + alt_km
    return math.sqrt(MU_KM3 / a ** 3)


def cw_phi(n, t):
    s, c = math.sin(n * t), math.cos(n * t)
    return np.array([
        [4 - 3 * c, 0, 0, s / n, 2 * (1 - c) / n, 0],
        [6 * (s - n * t), 1, 0, -2 * (1 - c) / n, (4 * s - 3 * n * t) / n, 0],
        [0, 0, c, 0, 0, s / n],
        [3 * n * s, 0, 0, c, 2 * s, 0],
        [-6 * n * (1 - c), 0, 0, -2 * s, 4 * c - 3, 0],
        [0, 0, -n * s, 0, 0, c]])


def two_impulse(n, x0, xf, T):
    """(|dv1|, |dv2|) of the two-impulse CW transfer of duration T, or None near singular."""
    p = cw_phi(n, T)
    prv = p[:3, 3:]
    if np.linalg.cond(prv) > 1e9:
        return None
    v0p = np.linalg.solve(prv, xf[:3] - p[:3, :3] @ x0[:3])
    dv1 = v0p - x0[3:]
    dv2 = xf[3:] - (p[3:, :3] @ x0[:3] + p[3:, 3:] @ v0p)
    return np.linalg.norm(dv1), np.linalg.norm(dv2)


def best_two_impulse(n, x0, xf, T_max, samples=6000):
    best, best_T = math.inf, 0.0
    for k in range(1, samples + 1):
        T = T_max * k / samples
        r = two_impulse(n, x0, xf, T)
        if r and r[0] + r[1] < best:
            best, best_T = r[0] + r[1], T
    return best, best_T


def yaml_text(name, start, goal, planner, dynamics=True, obstacles=""):
    t = "name: %s\nstart:\n  position: [%.6f, %.6f, %.6f]\n" % ((name,) + tuple(start))
    t += "goal:\n  position: [%.6f, %.6f, %.6f]\n" % tuple(goal)
    if dynamics:
        t += "dynamics: {model: hcw, orbit_altitude_km: 400.0}\n"
    t += obstacles
    t += "planner:\n" + "".join("  %s: %s\n" % kv for kv in planner)
    return t


def plan_and_verify(cli, yaml_path):
    base = yaml_path[:-5]
    csv, js = base + ".csv", base + ".json"
    for p in (csv, js):
        if os.path.exists(p):
            os.remove(p)
    subprocess.run([cli, yaml_path, "--out", csv, "--summary", js, "--quiet"],
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    row = {"yaml": yaml_path, "summary": None, "verified": False}
    if os.path.exists(js):
        with open(js, encoding="utf-8") as f:
            row["summary"] = json.load(f)
    if row["summary"] and row["summary"].get("solved"):
        try:
            rep = verify(yaml_path, csv)
            row["verified"] = bool(rep["verified"])
            row["failed"] = rep.get("failed_checks", [])
        except Exception as e:  # noqa: BLE001 - a refused input is a failed verification
            row["failed"] = ["error: %s" % e]
    return row


def run_all(cli, paths, jobs):
    with cf.ThreadPoolExecutor(max_workers=jobs) as ex:
        return list(ex.map(lambda p: plan_and_verify(cli, p), paths))


def med(xs):
    return statistics.median(xs) if xs else float("nan")


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--outdir", default=None)
    ap.add_argument("--layouts", type=int, default=20)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--budget", type=float, default=3.0)
    ap.add_argument("--only", default="b,vbar,prop")
    a = ap.parse_args(argv)
    cli = os.path.join(a.build, "src", "sbmpo-plan")
    out = a.outdir or os.path.join(a.build, "orbit")
    os.makedirs(out, exist_ok=True)
    only = set(a.only.split(","))
    n = mean_motion(400.0)
    period = 2 * math.pi / n
    md = []

    if "b" in only:
        text = subprocess.run([os.path.join(a.build, "bench", "orbit_layouts"), str(a.layouts)],
                              check=True, stdout=subprocess.PIPE, text=True).stdout
        blocks = text.split("---\n")
        paths = {"free": [], "hcw": []}
        for k, blk in enumerate(blocks, 1):
            for mode in ("free", "hcw"):
                p = os.path.join(out, "b_%s_%02d.yaml" % (mode, k))
                with open(p, "w", encoding="utf-8") as f:
                    t = yaml_text("b-%s-%02d" % (mode, k), (-101.0, -87.5, -111.2), (0, 0, 0),
                                  [("objective", "min_time"), ("time_budget_s", a.budget)],
                                  dynamics=(mode == "hcw"), obstacles=blk.split("\n", 1)[1])
                    t = t.replace("start:\n  position: [-101.000000, -87.500000, -111.200000]\n",
                                  "start:\n  position: [-101.0, -87.5, -111.2]\n"
                                  "  attitude_euler_deg: [-45.0, -25.0, 0.0]\n")
                    f.write(t)
                paths[mode].append(p)
        res = {m: run_all(cli, paths[m], a.jobs) for m in paths}
        md.append("### Paper (b), %d layouts, free space against HCW at 400 km (one run)\n" % a.layouts)
        md.append("| dynamics | solved+verified | median planning time (s) | median duration (s) | failures |")
        md.append("|---|---|---:|---:|---|")
        meds = {}
        for m in ("free", "hcw"):
            rows = res[m]
            ok = [r for r in rows if r["verified"]]
            t = [r["summary"]["planning_time_s"] for r in ok]
            meds[m] = med(t)
            fails = [r["summary"]["status"] if r["summary"] else "no_summary" for r in rows if not r["verified"]]
            md.append("| %s | %d/%d | %.3f | %.1f | %s |" % (
                "free space" if m == "free" else "HCW 400 km", len(ok), len(rows), meds[m],
                med([r["summary"]["duration_s"] for r in ok]), ", ".join(fails) or "-"))
        md.append("\nHCW / free-space median planning time: **%.2fx**\n" % (meds["hcw"] / meds["free"]))

    if "vbar" in only:
        md.append("### Minimum fuel on the V-bar to a hold point 20 m behind (HCW 400 km, fuel_time_weight_mps2 1e-6)\n")
        md.append("| start | status | verified | plan delta-v (m/s) | duration (s) | best two-impulse up to 3 orbits (m/s, at T) | ratio |")
        md.append("|---|---|---|---:|---:|---:|---:|")
        paths = []
        for d in (1000.0, 5000.0):
            p = os.path.join(out, "vbar_%dm.yaml" % d)
            with open(p, "w", encoding="utf-8") as f:
                f.write(yaml_text("vbar-%dm" % d, (0, -d, 0), (0, -20.0, 0),
                                  [("objective", "min_fuel"), ("fuel_time_weight_mps2", 1e-6),
                                   ("time_budget_s", 10.0)]))
            paths.append((d, p))
        rows = run_all(cli, [p for _, p in paths], a.jobs)
        for (d, _), r in zip(paths, rows):
            x0 = np.array([0, -d, 0, 0, 0, 0.0])
            xf = np.array([0, -20.0, 0, 0, 0, 0.0])
            best, bT = best_two_impulse(n, x0, xf, 3 * period)
            s = r["summary"] or {}
            dv = s.get("delta_v_mps", float("nan"))
            md.append("| %.0f m | %s | %s | %.4f | %.0f | %.4f (%.0f s) | %.3f |" % (
                d, s.get("status", "-"), "yes" if r["verified"] else "no", dv,
                s.get("duration_s", float("nan")), best, bT, dv / best))
        md.append("")

    if "prop" in only:
        rng = random.Random(21)
        md.append("### min_propellant, 10 seeded rest-to-rest transfers (HCW 400 km, fuel_time_weight_mps2 1e-5)\n")
        md.append("| # | start (m) | status | verified | duration (orbits) | propellant delta-v L1 (m/s) | L2 (m/s) | best L1 two-impulse, same duration (m/s) | ratio |")
        md.append("|---|---|---|---|---:|---:|---:|---:|---:|")
        paths, starts = [], []
        for k in range(10):
            rng_r = rng.uniform(100.0, 1000.0)
            v = [rng.gauss(0, 1), rng.gauss(0, 1), 0.3 * rng.gauss(0, 1)]
            nv = math.sqrt(sum(c * c for c in v))
            r0 = [rng_r * c / nv for c in v]
            p = os.path.join(out, "prop_%02d.yaml" % k)
            with open(p, "w", encoding="utf-8") as f:
                f.write(yaml_text("prop-%02d" % k, r0, (0, 0, 0),
                                  [("objective", "min_propellant"), ("fuel_time_weight_mps2", 1e-5),
                                   ("time_budget_s", 10.0)]))
            paths.append(p)
            starts.append(r0)
        rows = run_all(cli, paths, a.jobs)
        ratios = []
        for k, (r0, r) in enumerate(zip(starts, rows)):
            s = r["summary"] or {}
            T = s.get("duration_s", 0.0)
            ti = two_impulse(n, np.array(r0 + [0, 0, 0.0]), np.zeros(6), T) if T > 0 else None
            best = ti[0] + ti[1] if ti else float("nan")
            l1 = s.get("propellant_delta_v_mps", float("nan"))
            ratio = l1 / best if ti else float("nan")
            if r["verified"]:
                ratios.append(ratio)
            md.append("| %d | (%.0f, %.0f, %.0f) | %s | %s | %.2f | %.4f | %.4f | %.4f | %.3f |" % (
                k, r0[0], r0[1], r0[2], s.get("status", "-"), "yes" if r["verified"] else "no",
                T / period, l1, s.get("delta_v_mps", float("nan")), best, ratio))
        if ratios:
            md.append("\nworst ratio over the verified plans: **%.3f** (%d/10 verified)\n" % (max(ratios), len(ratios)))

    text = "\n".join(md) + "\n"
    with open(os.path.join(out, "orbit_targets.md"), "w", encoding="utf-8") as f:
        f.write(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
