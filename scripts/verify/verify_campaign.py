#!/usr/bin/env python3
"""Replay every executed run of a closed-loop campaign with the independent verifier and compare
its verdicts with the campaign's own (NAME.runs.csv, column `success`).

    /usr/bin/python3 scripts/verify/verify_campaign.py SCENARIO.yaml DIR [--json OUT.json] [--jobs N]

DIR is the --out folder of `sbmpo-plan SCENARIO.yaml --closed-loop`; the runs are
DIR/NAME/run-NNN.csv (applied controls in ux..tauz), checked with executed_run=True (no start
check, contact-only obstacle check, the goal with its tolerance). The files must be ONE
campaign's: each run file's FNV-1a 64-bit digest must be the one its runs.csv row records
(`run_file_fnv1a64`), and runs.csv's the one NAME.closed_loop.json records (`runs_csv_fnv1a64`);
a folder that mixes two campaigns fails. The runs are replayed in the truth the JSON names
(`truth`: the scenario's own dynamics for `planner`, the verifier's own two-body (+J2)
propagation, sbmpo_verifier/two_body.py, for `two_body`). The propellant is checked too: the
verifier's L1 delta-v (sum over the body axes of |u_k| dt / m over the run file's applied
controls) against runs.csv's `propellant_delta_v_mps`, and its L2 one against `delta_v_mps`
(relative 1e-9). Exit 0 when every verdict and every delta-v agrees, 1 when one differs or the
files mix campaigns, 2 on unusable input.
"""
import argparse
import concurrent.futures
import csv
import glob
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sbmpo_verifier import verify  # noqa: E402
from sbmpo_verifier.errors import InputError  # noqa: E402


def fnv1a64(data):
    h = 0xcbf29ce484222325
    for b in data:
        h = ((h ^ b) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    return "%016x" % h


def file_digest(path):
    with open(path, "rb") as f:
        return fnv1a64(f.read())


def _verify_one(args):
    scenario, path, truth = args
    try:
        return verify(scenario, path, executed_run=True, applied_controls=True, truth=truth), None
    except InputError as e:
        return None, str(e)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario")
    ap.add_argument("dir")
    ap.add_argument("--json", metavar="OUT.json")
    ap.add_argument("--jobs", type=int, default=1, help="runs verified in parallel (processes)")
    a = ap.parse_args()
    runs_files = glob.glob(os.path.join(a.dir, "*.runs.csv"))
    if len(runs_files) != 1:
        print("verify_campaign.py: expected one *.runs.csv in %s, found %d" % (a.dir, len(runs_files)),
              file=sys.stderr)
        return 2
    stem = os.path.basename(runs_files[0])[:-len(".runs.csv")]
    with open(runs_files[0], encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    mixed = []
    truth = None
    json_path = os.path.join(a.dir, stem + ".closed_loop.json")
    if os.path.exists(json_path):
        with open(json_path, encoding="utf-8") as f:
            summary = json.load(f)
        recorded = summary.get("runs_csv_fnv1a64")
        if recorded is not None and recorded != file_digest(runs_files[0]):
            mixed.append("%s is not the runs.csv %s describes" % (runs_files[0], json_path))
        truth = summary.get("truth")
        if isinstance(truth, dict) and truth.get("model", "planner") == "planner":
            truth = None
    width = max(3, len(str(max(int(r["run"]) for r in rows)))) if rows else 3
    out = {"scenario": a.scenario, "dir": a.dir, "runs": len(rows), "verified": 0, "agree": 0,
           "disagreements": [], "truth": (truth or {}).get("model", "planner"),
           "delta_v_agree": 0, "delta_v_disagreements": [], "max_delta_v_relative_difference": 0.0,
           "max_replay_deviation_m": 0.0}
    paths = []
    for r in rows:
        k = int(r["run"])
        path = os.path.join(a.dir, stem, "run-%0*d.csv" % (width, k))
        if not os.path.exists(path):
            path = os.path.join(a.dir, stem, "run-%03d.csv" % k)
        if r.get("run_file_fnv1a64") and os.path.exists(path) and file_digest(path) != r["run_file_fnv1a64"]:
            mixed.append("%s is not the file run %d of %s was written as" % (path, k, runs_files[0]))
        paths.append(path)
    work = [(a.scenario, p, truth) for p in paths]
    if a.jobs > 1:
        with concurrent.futures.ProcessPoolExecutor(max_workers=a.jobs) as pool:
            results = list(pool.map(_verify_one, work))
    else:
        results = [_verify_one(w) for w in work]
    for r, (rep, err) in zip(rows, results):
        k = int(r["run"])
        if err is not None:
            print("verify_campaign.py: %s" % err, file=sys.stderr)
            return 2
        ok = bool(rep["verified"])
        dev = (rep.get("replay_deviation") or {}).get("position_m")
        if dev is not None:
            out["max_replay_deviation_m"] = max(out["max_replay_deviation_m"], dev)
        summ = rep.get("summary") or {}
        worst = None
        for mine, theirs in (("delta_v_L1_mps", "propellant_delta_v_mps"), ("delta_v_L2_mps", "delta_v_mps")):
            if mine in summ and r.get(theirs) not in (None, ""):
                c = float(r[theirs])
                d = abs(summ[mine] - c) / max(abs(c), 1e-12)
                worst = d if worst is None else max(worst, d)
        if worst is not None:
            out["max_delta_v_relative_difference"] = max(out["max_delta_v_relative_difference"], worst)
            if worst <= 1e-9:
                out["delta_v_agree"] += 1
            else:
                out["delta_v_disagreements"].append({"run": k, "relative_difference": worst})
        out["verified"] += ok
        if ok == (r["success"] == "1"):
            out["agree"] += 1
        else:
            out["disagreements"].append({"run": k, "campaign": r["success"] == "1", "verifier": ok,
                                         "failures": rep["failures"]})
    print("%s: %d runs in the %s truth, verifier passes %d, campaign successes %d, verdicts agree on %d;"
          " delta-v (L1 and L2) agrees on %d (largest relative difference %.2g); largest replay deviation %.2g m"
          % (stem, out["runs"], out["truth"], out["verified"], sum(r["success"] == "1" for r in rows),
             out["agree"], out["delta_v_agree"], out["max_delta_v_relative_difference"],
             out["max_replay_deviation_m"]))
    for m in mixed:
        print("verify_campaign.py: %s: the folder mixes two campaigns" % m, file=sys.stderr)
    out["mixed"] = mixed
    if a.json:
        with open(a.json, "w", encoding="utf-8") as f:
            json.dump(out, f, indent=1)
    dv_ok = not out["delta_v_disagreements"]
    return 0 if out["agree"] == out["runs"] and dv_ok and not mixed else 1


if __name__ == "__main__":
    sys.exit(main())
