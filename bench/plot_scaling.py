#!/usr/bin/python3
"""Plot bench/scaling's CSV: median planning time and node count for each sweep.

usage: plot_scaling.py scaling.csv scaling.png
"""
import csv
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    rows = list(csv.DictReader(open(argv[1], newline="")))
    sweeps = [("obstacles", "spheres in the corridor"),
              ("distance", "distance to goal (m)"),
              ("samples", "samples per expansion")]
    fig, axes = plt.subplots(2, 3, figsize=(13, 7))
    for col, (sweep, label) in enumerate(sweeps):
        for conn in ("1", "0"):
            sel = [r for r in rows if r["sweep"] == sweep and r["analytic_connection"] == conn]
            if not sel:
                continue
            xs = sorted({float(r["value"]) for r in sel})
            t = [statistics.median(float(r["time_s"]) * 1e3 for r in sel if float(r["value"]) == x)
                 for x in xs]
            n = [statistics.median(float(r["nodes"]) for r in sel if float(r["value"]) == x)
                 for x in xs]
            solved = [sum(int(r["solved"]) for r in sel if float(r["value"]) == x) for x in xs]
            runs = [sum(1 for r in sel if float(r["value"]) == x) for x in xs]
            name = "analytic connection " + ("on" if conn == "1" else "off")
            axes[0][col].plot(xs, t, "o-", label=name)
            axes[1][col].plot(xs, n, "s-", label=name)
            for x, y, s, k in zip(xs, t, solved, runs):
                axes[0][col].annotate(f"{s}/{k}", (x, y), textcoords="offset points",
                                      xytext=(3, 5), fontsize=8)
        axes[0][col].set_title(sweep)
        axes[1][col].set_xlabel(label)
        for row in (0, 1):
            axes[row][col].set_yscale("log")
            axes[row][col].grid(True, alpha=0.3)
        if sweep == "distance":
            for row in (0, 1):
                axes[row][col].set_xscale("log")
    axes[0][0].set_ylabel("median planning time (ms)")
    axes[1][0].set_ylabel("median nodes")
    axes[0][0].legend(fontsize=8)
    fig.suptitle("sbmpo scaling (labels: solved/runs)")
    fig.tight_layout()
    fig.savefig(argv[2], dpi=100)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
