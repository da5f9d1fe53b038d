#!/usr/bin/env python3
"""The closed-loop campaign targets of issue 20, flown and independently replayed.

    /usr/bin/python3 bench/campaign_targets.py [--build build] [--jobs 2] [--out build/campaign_targets]
        [--only NAME ...] [--markdown OUT.md]

Each campaign is flown by `sbmpo-plan SCENARIO --closed-loop --out DIR --jobs J`, then every run
file is replayed by the independent verifier (scripts/verify/verify_campaign.py, which shares no
code with the planner). One table row per campaign: the campaign's own verdicts (successes,
collisions, rule breaks, fallbacks), the verifier's agreement, the replans' CPU time (thread CPU
of the guidance cycles with a replan: free of the preemption a shared machine adds to the wall
clock) and the wall time.
"""
import argparse
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

CAMPAIGNS = [
    ("hcw_b_shipped", "examples/scenarios/paper-cluttered-hcw-closed-loop.yaml"),
    ("hcw_b_layout_2", "examples/closed_loop/paper-cluttered-hcw-closed-loop-layout-2.yaml"),
    ("hcw_b_layout_3", "examples/closed_loop/paper-cluttered-hcw-closed-loop-layout-3.yaml"),
    ("hcw_b_layout_4", "examples/closed_loop/paper-cluttered-hcw-closed-loop-layout-4.yaml"),
    ("hcw_b_layout_5", "examples/closed_loop/paper-cluttered-hcw-closed-loop-layout-5.yaml"),
    ("hcw_b_layout_6", "examples/closed_loop/paper-cluttered-hcw-closed-loop-layout-6.yaml"),
    ("hcw_b_nav10", "examples/closed_loop/paper-cluttered-hcw-closed-loop-nav10.yaml"),
    ("free_b", "examples/scenarios/paper-cluttered-closed-loop.yaml"),
    ("vbar_200m", "examples/closed_loop/approach-vbar-hcw-200m-closed-loop.yaml"),
    ("rbar_150m", "examples/closed_loop/approach-rbar-hcw-150m-closed-loop.yaml"),
    ("flyaround", "examples/closed_loop/approach-flyaround-hcw-closed-loop.yaml"),
]


def fmt_ms(spread):
    if not isinstance(spread, dict) or spread.get("median") is None:
        return "n/a"
    return "%.1f / %.1f" % (1e3 * spread["median"], 1e3 * spread["p99"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=None)
    ap.add_argument("--only", nargs="*", default=None)
    ap.add_argument("--markdown", default=None)
    a = ap.parse_args()
    exe = os.path.join(a.build, "src", "sbmpo-plan")
    if not os.access(exe, os.X_OK):
        sys.exit("campaign_targets.py: %s not built" % exe)
    out_root = a.out or os.path.join(a.build, "campaign_targets")
    os.makedirs(out_root, exist_ok=True)
    rows = []
    for name, scenario in CAMPAIGNS:
        if a.only and name not in a.only:
            continue
        path = os.path.join(ROOT, scenario)
        if not os.path.exists(path):
            print("skip %s: %s missing" % (name, scenario), file=sys.stderr)
            continue
        d = os.path.join(out_root, name)
        cmd = [exe, path, "--closed-loop", "--out", d, "--jobs", str(a.jobs), "--quiet"]
        t0 = time.time()
        p = subprocess.run(cmd, capture_output=True, text=True)
        wall = time.time() - t0
        if p.returncode not in (0, 1):
            print("%s: sbmpo-plan exit %d: %s" % (name, p.returncode, p.stderr.strip()), file=sys.stderr)
            continue
        js = [f for f in os.listdir(d) if f.endswith(".closed_loop.json")]
        with open(os.path.join(d, js[0])) as f:
            j = json.load(f)
        v = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts/verify/verify_campaign.py"), path, d],
                           capture_output=True, text=True)
        verdict = (v.stdout.strip().splitlines() or ["(no output)"])[-1]
        fb = j.get("fallbacks", {})
        rows.append("| %s | %d/%d | %d | %d | %d / %d / %d in %d runs | %s | %s | %.0f | %s |" % (
            name, j["successes"], j["runs"], j.get("collisions", -1), j.get("rule_violations", -1),
            fb.get("coast", 0), fb.get("avoid", 0), fb.get("hold", 0), j.get("runs_with_fallback", 0),
            fmt_ms(j.get("replan_cycle_cpu_s")), fmt_ms(j.get("replan_latency_s")), wall,
            verdict.split(": ", 1)[-1]))
        print(rows[-1], flush=True)
    table = ["| campaign | successes | collisions | rule breaks | fallbacks coast / avoid / hold | "
             "replan cycle CPU p50 / p99, ms | replan wall p50 / p99, ms | wall, s | independent verifier |",
             "|---|---|---|---|---|---|---|---|---|"] + rows
    text = "\n".join(table) + "\n"
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write(text)
    print(text)


if __name__ == "__main__":
    main()
