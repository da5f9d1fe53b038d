#!/usr/bin/env python3
"""Replay every executed run of a closed-loop campaign with the independent verifier and compare
its verdicts with the campaign's own (NAME.runs.csv, column `success`).

    /usr/bin/python3 scripts/verify/verify_campaign.py SCENARIO.yaml DIR [--json OUT.json]

DIR is the --out folder of `sbmpo-plan SCENARIO.yaml --closed-loop`; the runs are
DIR/NAME/run-NNN.csv (applied controls in ux..tauz), checked with executed_run=True (no start
check, contact-only obstacle check, the goal with its tolerance). The files must be ONE
campaign's: each run file's FNV-1a 64-bit digest must be the one its runs.csv row records
(`run_file_fnv1a64`), and runs.csv's the one NAME.closed_loop.json records (`runs_csv_fnv1a64`);
a folder that mixes two campaigns fails. Exit 0 when every verdict agrees, 1 when one differs or
the files mix campaigns, 2 on unusable input.
"""
import argparse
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


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario")
    ap.add_argument("dir")
    ap.add_argument("--json", metavar="OUT.json")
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
    json_path = os.path.join(a.dir, stem + ".closed_loop.json")
    if os.path.exists(json_path):
        with open(json_path, encoding="utf-8") as f:
            recorded = json.load(f).get("runs_csv_fnv1a64")
        if recorded is not None and recorded != file_digest(runs_files[0]):
            mixed.append("%s is not the runs.csv %s describes" % (runs_files[0], json_path))
    width = max(3, len(str(max(int(r["run"]) for r in rows)))) if rows else 3
    out = {"scenario": a.scenario, "dir": a.dir, "runs": len(rows), "verified": 0, "agree": 0,
           "disagreements": []}
    for r in rows:
        k = int(r["run"])
        path = os.path.join(a.dir, stem, "run-%0*d.csv" % (width, k))
        if not os.path.exists(path):
            path = os.path.join(a.dir, stem, "run-%03d.csv" % k)
        if r.get("run_file_fnv1a64") and os.path.exists(path) and file_digest(path) != r["run_file_fnv1a64"]:
            mixed.append("%s is not the file run %d of %s was written as" % (path, k, runs_files[0]))
        try:
            rep = verify(a.scenario, path, executed_run=True, applied_controls=True)
        except InputError as e:
            print("verify_campaign.py: %s" % e, file=sys.stderr)
            return 2
        ok = bool(rep["verified"])
        out["verified"] += ok
        if ok == (r["success"] == "1"):
            out["agree"] += 1
        else:
            out["disagreements"].append({"run": k, "campaign": r["success"] == "1", "verifier": ok,
                                         "failures": rep["failures"]})
    print("%s: %d runs, verifier passes %d, campaign successes %d, verdicts agree on %d"
          % (stem, out["runs"], out["verified"], sum(r["success"] == "1" for r in rows), out["agree"]))
    for m in mixed:
        print("verify_campaign.py: %s: the folder mixes two campaigns" % m, file=sys.stderr)
    out["mixed"] = mixed
    if a.json:
        with open(a.json, "w", encoding="utf-8") as f:
            json.dump(out, f, indent=1)
    return 0 if out["agree"] == out["runs"] and not mixed else 1


if __name__ == "__main__":
    sys.exit(main())
