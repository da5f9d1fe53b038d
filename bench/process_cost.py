#!/usr/bin/python3
"""What a plan costs as a whole process: wall time and peak resident memory of `sbmpo-plan`.

    /usr/bin/python3 bench/process_cost.py --exe build/src/sbmpo-plan [--repeats 15] \
        [--out build/bench-results/process_cost.md] [--plot build/bench-results/rss_vs_nodes.png]

Measures, each as the median over --repeats runs (peak RSS from wait4's ru_maxrss, the
planning time from the JSON summary):
  - paper (a) (examples/scenarios/paper-uncluttered.yaml) with the defaults: wall time and
    peak RSS (targets: <= 20 ms, <= 20 MB);
  - paper (b) (examples/scenarios/paper-cluttered.yaml): wall time minus planning time
    (target: <= 30 ms);
  - a batch of 40 scenarios (paper (b) with seeds 1..40, `sbmpo-plan batch --jobs 1`): the
    per-scenario overhead, (wall - sum of planning times) / 40 (target: <= 5 ms);
  - peak RSS against the nodes a plan stores: the no-solution scenario with max_nodes swept,
    written as a table and, with --plot, a PNG;
  - big inputs (issue 18; --big, or --only-big for this section alone): the peak RSS of a
    scenario with 300 000 spheres (its YAML size beside it; target <= 200 MB) and of open-loop
    campaigns of 2 000 and 20 000 runs (memory must not grow with the runs).
Writes a Markdown section to --out (the build folder by default; scripts copy it into
bench/RESULTS.md), and prints it.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCEN = os.path.join(ROOT, "examples", "scenarios")


def run(cmd, cwd=None):
    """Run cmd; return (wall_s, peak_rss_bytes, returncode, stdout)."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=cwd)
    out = proc.stdout.read()
    proc.stderr.read()
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    rc = os.waitstatus_to_exitcode(status)
    return wall, usage.ru_maxrss * 1024, rc, out.decode("utf-8", "replace")


def plan_once(exe, scenario, tmp, extra=()):
    csv = os.path.join(tmp, "out.csv")
    js = os.path.join(tmp, "out.json")
    if os.path.exists(js):
        os.remove(js)  # never read a summary left by an earlier run
    wall, rss, rc, _ = run([exe, scenario, "--out", csv, "--summary", js, "--quiet", *extra])
    if rc not in (0, 1):
        sys.exit(f"process_cost: {scenario}: sbmpo-plan exited with {rc}")
    with open(js, encoding="utf-8") as f:
        summary = json.load(f)
    return wall, rss, rc, summary


def scenario_with(tmp, base, name, planner_lines):
    """A copy of `base` with extra `planner:` keys (put first in its planner block; a key the
    block already sets is replaced, not repeated)."""
    with open(base, encoding="utf-8") as f:
        text = f.read()
    for line in planner_lines:
        key = line.split(":")[0].strip()
        text = "\n".join(l for l in text.split("\n") if not l.startswith("  " + key + ":"))
    if "\nplanner:" not in text:
        text += "\nplanner:\n"
    for line in planner_lines:
        text = text.replace("\nplanner:\n", "\nplanner:\n  " + line + "\n", 1)
    path = os.path.join(tmp, name + ".yaml")
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    return path


def big_inputs(exe, tmp):
    """Peak RSS of 300 000 spheres and of 2 000- and 20 000-run open-loop campaigns."""
    out = []
    n = 300000
    path = os.path.join(tmp, "spheres.yaml")
    with open(path, "w", encoding="utf-8") as f:
        f.write("name: spheres\nstart: {position: [-20, 10, 5]}\ngoal: {position: [0, 0, 0]}\n"
                "planner: {max_iterations: 50, time_budget_s: 600}\nobstacles:\n")
        for i in range(n):  # a lattice far from the path (z from 1000 m up)
            f.write("- sphere: {center: [%d, %d, %d], radius: 0.4}\n" % (i % 100, (i // 100) % 100, 1000 + i // 10000))
    size = os.path.getsize(path)
    wall, rss, rc, _ = run([exe, path, "--out", os.path.join(tmp, "s.csv"), "--quiet"])
    out += ["| input | YAML size (MB) | peak RSS (MB) | RSS / YAML | wall (s) | exit |", "|---|---|---|---|---|---|",
            f"| {n} spheres | {size / 2**20:.1f} | {rss / 2**20:.0f} | {rss / size:.0f}x | {wall:.1f} | {rc} |", ""]
    base = os.path.join(SCEN, "paper-uncluttered.yaml")
    with open(base, encoding="utf-8") as f:
        text = f.read()
    rows = []
    for runs in (2000, 20000):
        cpath = os.path.join(tmp, f"campaign{runs}.yaml")
        with open(cpath, "w", encoding="utf-8") as f:
            f.write(text.rstrip("\n") + f"\nclosed_loop:\n  runs: {runs}\n  seed: 1\n  replan_every_s: 30.0\n"
                    "  dispersions: {start_position_m: 1.0, thrust_scale: 0.02}\n")
        wall, rss, rc, _ = run([exe, cpath, "--closed-loop", "--open-loop", "--out", os.path.join(tmp, f"c{runs}"),
                                "--jobs", "2", "--quiet"])
        rows.append(f"| {runs} | {rss / 2**20:.0f} | {wall:.0f} | {rc} |")
    out += ["Open-loop campaigns of paper (a) (`--closed-loop --open-loop --jobs 2`):", "",
            "| runs | peak RSS (MB) | wall (s) | exit |", "|---|---|---|---|"] + rows
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "src", "sbmpo-plan"))
    ap.add_argument("--repeats", type=int, default=15)
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "bench-results", "process_cost.md"))
    ap.add_argument("--plot", default=None)
    ap.add_argument("--big", action="store_true", help="also measure the big inputs (issue 18)")
    ap.add_argument("--only-big", action="store_true", help="measure the big inputs only")
    a = ap.parse_args()
    if not os.path.isfile(a.exe):
        sys.exit(f"process_cost: {a.exe}: no such executable (build sbmpo-plan first)")
    lines = ["## Process cost (issue 8, section 1)", "",
             f"`/usr/bin/python3 bench/process_cost.py --exe {os.path.relpath(a.exe, ROOT)} --repeats {a.repeats}`"
             + (" --plot ..." if a.plot else ""), ""]
    if a.only_big:
        lines = ["## Process cost: big inputs (issue 18)", "",
                 f"`/usr/bin/python3 bench/process_cost.py --exe {os.path.relpath(a.exe, ROOT)} --only-big`", ""]
        with tempfile.TemporaryDirectory(prefix="sbmpo-cost-") as tmp:
            lines += big_inputs(a.exe, tmp)
        text = "\n".join(lines) + "\n"
        os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
        with open(a.out, "w", encoding="utf-8") as f:
            f.write(text)
        print(text)
        return
    with tempfile.TemporaryDirectory(prefix="sbmpo-cost-") as tmp:
        rows = []
        for label, yaml, target in (
            ("paper (a), defaults", "paper-uncluttered.yaml", "<= 20 ms wall, <= 20 MB peak RSS"),
            ("paper (b), defaults", "paper-cluttered.yaml", "wall - planning <= 30 ms"),
        ):
            walls, rsss, over = [], [], []
            for _ in range(a.repeats):
                wall, rss, rc, s = plan_once(a.exe, os.path.join(SCEN, yaml), tmp)
                walls.append(wall)
                rsss.append(rss)
                over.append(wall - s["planning_time_s"])
            rows.append((label, statistics.median(walls) * 1e3, statistics.median(rsss) / 2**20,
                         statistics.median(over) * 1e3, target))
        lines += ["| run | median wall (ms) | median peak RSS (MB) | median wall - planning (ms) | target |",
                  "|---|---|---|---|---|"]
        for r in rows:
            lines.append(f"| {r[0]} | {r[1]:.1f} | {r[2]:.1f} | {r[3]:.1f} | {r[4]} |")

        # A batch of 40: paper (b) with seeds 1..40.
        files = [scenario_with(tmp, os.path.join(SCEN, "paper-cluttered.yaml"), f"b{i:02d}", [f"seed: {i}"])
                 for i in range(1, 41)]
        results = os.path.join(tmp, "batch.csv")
        overheads = []
        for _ in range(max(3, a.repeats // 5)):
            wall, _, _, _ = run([a.exe, "batch", *files, "--jobs", "1", "--out", results, "--quiet"])
            with open(results, encoding="utf-8") as f:
                header = f.readline().strip().split(",")
                k = header.index("planning_time_s")
                plan_sum = sum(float(line.split(",")[k]) for line in f if line.strip())
            overheads.append((wall - plan_sum) / 40)
        lines += ["", f"Batch of 40 scenarios (`sbmpo-plan batch` on paper (b) with seeds 1-40, one job): "
                  f"median overhead **{statistics.median(overheads) * 1e3:.2f} ms per scenario** beyond its "
                  f"planning time (target <= 5 ms).", ""]

        # Peak RSS against the nodes stored.
        sweep = []
        for cap in (1000, 3000, 10000, 30000, 100000, 300000, 1000000):
            path = scenario_with(tmp, os.path.join(SCEN, "no-solution.yaml"), f"cap{cap}",
                                 [f"max_nodes: {cap}", "max_iterations: 2000000", "time_budget_s: 60"])
            wall, rss, rc, s = plan_once(a.exe, path, tmp)
            sweep.append((cap, s["nodes"], rss / 2**20, wall))
        lines += ["Peak resident memory against the nodes a plan stores (no-solution scenario, max_nodes swept):", "",
                  "| max_nodes | nodes stored | peak RSS (MB) | wall (s) |", "|---|---|---|---|"]
        for cap, nodes, rss, wall in sweep:
            lines.append(f"| {cap} | {nodes} | {rss:.1f} | {wall:.2f} |")
        if a.plot:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
            fig, ax = plt.subplots(figsize=(6, 4))
            ax.plot([s[1] for s in sweep], [s[2] for s in sweep], "o-")
            ax.set_xscale("log")
            ax.set_xlabel("nodes stored")
            ax.set_ylabel("peak resident memory (MB)")
            ax.set_title("sbmpo-plan: memory follows the work")
            ax.grid(True, which="both", alpha=0.3)
            fig.tight_layout()
            os.makedirs(os.path.dirname(os.path.abspath(a.plot)), exist_ok=True)
            fig.savefig(a.plot, dpi=120)
            lines += ["", f"Plot: `{os.path.relpath(a.plot, ROOT)}`."]
        if a.big:
            lines += [""] + big_inputs(a.exe, tmp)
    text = "\n".join(lines) + "\n"
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w", encoding="utf-8") as f:
        f.write(text)
    print(text)


if __name__ == "__main__":
    main()
