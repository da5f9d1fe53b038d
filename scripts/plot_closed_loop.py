#!/usr/bin/env python3
"""Draw a closed-loop Monte Carlo campaign written by `sbmpo-plan SCENARIO.yaml --closed-loop`.

    plot_closed_loop.py --data CAMPAIGN.json --out F.png [--title T]

CAMPAIGN.json is what sbmpo-plan hands over: {"scene": (as for plot_trajectory.py), "summary":
(NAME.closed_loop.json), "runs": [{"run", "success", "delta_v_mps", "final_position_m",
"final_velocity_mps", "final_attitude_deg", "final_angular_velocity_deg_s", "path": [[x, y, z],
...], "fallbacks": [{"t_s", "mode", "position": [x, y, z]}, ...]}], "nominal_path": [[x, y, z],
...]}. Positions in m, target frame.

Panels: the fan of executed true trajectories with the obstacles (successes grey, failures red,
the nominal plan black, where guidance fell back marked by kind: coast, avoid, hold); final
position and velocity errors against the tolerance box; final attitude and rate errors against
theirs; the delta-v histogram with the nominal plan's delta-v.
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_trajectory as pt  # noqa: E402  (obstacle drawing, equal axes)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    with open(a.data, encoding="utf-8") as f:
        data = json.load(f)
    scene, summary, runs = data["scene"], data["summary"], data["runs"]
    tol = summary["goal_tolerance"]

    fig = plt.figure(figsize=(15, 10))
    ax = fig.add_subplot(2, 2, 1, projection="3d")
    pts = []
    for o in scene.get("obstacles", []):
        try:
            pt.draw_obstacle(ax, o)
        except Exception as e:  # an obstacle the trajectory script cannot draw: skip it, say so
            print("plot_closed_loop.py: obstacle not drawn: %s" % e, file=sys.stderr)
    for r in sorted(runs, key=lambda r: r["success"], reverse=True):
        p = r["path"]
        if not p:
            continue
        xs, ys, zs = zip(*p)
        ax.plot(xs, ys, zs, color="0.55" if r["success"] else "red", lw=0.6, alpha=0.6)
        pts.extend(p)
    # Where guidance fell back (sbmpo-plan's "fallbacks" per run: coast, avoid, hold).
    marks = {"coast": ("tab:green", "o"), "avoid": ("tab:orange", "^"), "hold": ("magenta", "s")}
    for kind, (color, marker) in marks.items():
        at = [f["position"] for r in runs for f in r.get("fallbacks", []) if f.get("mode") == kind]
        if at:
            xs, ys, zs = zip(*at)
            ax.scatter(xs, ys, zs, color=color, marker=marker, s=18, depthshade=False,
                       label="%s fallback (%d)" % (kind, len(at)))
    nom = data.get("nominal_path") or []
    if nom:
        xs, ys, zs = zip(*nom)
        ax.plot(xs, ys, zs, color="black", lw=1.4, label="nominal plan")
        pts.extend(nom)
    if pts:
        pt.set_equal(ax, pts)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title("executed true trajectories (%d runs, %d failed)"
                 % (len(runs), sum(1 for r in runs if not r["success"])))
    ax.legend(loc="upper left", fontsize=7)

    def scatter(axp, kx, ky, tx, ty, lx, ly):
        ok = [r for r in runs if r["success"]]
        bad = [r for r in runs if not r["success"]]
        axp.scatter([r[kx] for r in ok], [r[ky] for r in ok], s=10, color="tab:blue", label="success")
        if bad:
            axp.scatter([r[kx] for r in bad], [r[ky] for r in bad], s=14, color="red", marker="x",
                        label="failure")
        axp.add_patch(plt.Rectangle((0, 0), tx, ty, fill=False, ls="--", color="black",
                                    label="goal tolerance"))
        xm = max([tx] + [r[kx] for r in runs]) * 1.1
        ym = max([ty] + [r[ky] for r in runs]) * 1.1
        axp.set_xlim(0, xm)
        axp.set_ylim(0, ym)
        axp.set_xlabel(lx)
        axp.set_ylabel(ly)
        axp.legend(loc="upper right", fontsize=8)

    scatter(fig.add_subplot(2, 2, 2), "final_position_m", "final_velocity_mps",
            tol["position_m"], tol["velocity_mps"], "final position error [m]",
            "final velocity error [m/s]")
    scatter(fig.add_subplot(2, 2, 3), "final_attitude_deg", "final_angular_velocity_deg_s",
            tol["attitude_deg"], tol["angular_velocity_deg_s"], "final attitude error [deg]",
            "final rate error [deg/s]")
    axh = fig.add_subplot(2, 2, 4)
    dv = [r["delta_v_mps"] for r in runs]
    axh.hist(dv, bins=min(40, max(5, len(dv) // 4)), color="tab:blue", alpha=0.8)
    axh.axvline(summary["nominal_delta_v_mps"], color="black", ls="--", label="nominal plan")
    axh.axvline(summary["delta_v_mps"]["p95"], color="tab:orange", ls=":", label="p95")
    axh.set_xlabel("delta-v [m/s]")
    axh.set_ylabel("runs")
    axh.legend(fontsize=8)
    mode = summary.get("mode", "closed_loop").replace("_", " ")
    lat = summary.get("replan_latency_s")  # null when no replan was made (open loop)
    lat_text = ("latency median %.2f ms, p99 %.2f ms" % (1e3 * lat["median"], 1e3 * lat["p99"])
                if lat else "no in-flight replan")
    fig.suptitle("%s: %s, %d/%d succeeded; replan every %g s; %s"
                 % (a.title or summary.get("name", ""), mode, summary["successes"], summary["runs"],
                    summary["replan_every_s"], lat_text))
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    fig.savefig(a.out, format="png", dpi=90)


if __name__ == "__main__":
    try:
        main()
    except (OSError, KeyError, ValueError) as e:
        print("plot_closed_loop.py: %s" % e, file=sys.stderr)
        sys.exit(1)
