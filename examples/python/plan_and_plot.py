#!/usr/bin/python3
"""Plan the paper's scenarios (a) and (b) and a docking approach with the Python module, check
each plan with the independent verifier, and plot them (matplotlib, Agg: PNG files).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/plan_and_plot.py OUT_DIR

Writes OUT_DIR/paths.png (the three paths in 3-D, obstacles as spheres), OUT_DIR/profiles.png
(speed, thrust and body rate against time) and prints one line per plan. Run it cell by cell
in a notebook if you prefer: every step is a plain call.
"""
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import sbmpo  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIOS = os.path.join(HERE, "..", "scenarios")
CASES = [("(a) uncluttered", "paper-uncluttered.yaml"),
         ("(b) cluttered", "paper-cluttered.yaml"),
         ("docking approach (V-bar, HCW)", os.path.join("approach", "vbar-hcw-200m.yaml"))]


def spheres(path):
    """The sphere obstacles of a scenario (centre, radius), read with PyYAML for the drawing."""
    import yaml
    with open(path) as f:
        doc = yaml.safe_load(f)
    return [(np.array(o["sphere"]["center"]), o["sphere"]["radius"]) for o in doc.get("obstacles") or []
            if "sphere" in o]


def main(out_dir):
    os.makedirs(out_dir, exist_ok=True)
    plans = []
    for label, rel in CASES:
        path = os.path.join(SCENARIOS, rel)
        problem = sbmpo.Problem.from_yaml(path)
        result = sbmpo.plan(problem)
        report = sbmpo.verify(problem, result)
        m = result.metrics
        print("%-32s %-15s cost %8.2f  %3d waypoints  delta-v %.3f m/s  planned in %.3f s  verified %s"
              % (label, result.status, result.cost, len(result.t), m["delta_v_mps"], result.planning_time_s,
                 report["verified"]))
        plans.append((label, path, result))

    fig = plt.figure(figsize=(15, 5))
    for i, (label, path, r) in enumerate(plans):
        ax = fig.add_subplot(1, len(plans), i + 1, projection="3d")
        p = r.position
        ax.plot(p[:, 0], p[:, 1], p[:, 2], "b.-", ms=3, lw=1)
        ax.scatter(*p[0], c="g", s=30, label="start")
        ax.scatter(*p[-1], c="r", s=30, label="end")
        u, v = np.mgrid[0:2 * np.pi:16j, 0:np.pi:8j]
        for c, rad in spheres(path):
            ax.plot_wireframe(c[0] + rad * np.cos(u) * np.sin(v), c[1] + rad * np.sin(u) * np.sin(v),
                              c[2] + rad * np.cos(v), color="0.6", lw=0.4)
        ax.set_title(label)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_zlabel("z (m)")
        ax.legend(loc="upper left", fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "paths.png"), dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=False)
    for label, _, r in plans:
        axes[0].plot(r.t, np.linalg.norm(r.velocity, axis=1), label=label)
        axes[1].step(r.t, np.linalg.norm(r.thrust, axis=1), where="post", label=label)
        axes[2].plot(r.t, np.degrees(np.linalg.norm(r.rate, axis=1)), label=label)
    axes[0].set_ylabel("speed (m/s)")
    axes[1].set_ylabel("|thrust| (N)")
    axes[2].set_ylabel("|body rate| (deg/s)")
    axes[2].set_xlabel("t (s)")
    axes[0].legend(fontsize=8)
    for a in axes:
        a.grid(True, lw=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "profiles.png"), dpi=110)
    plt.close(fig)
    print("wrote %s and %s" % (os.path.join(out_dir, "paths.png"), os.path.join(out_dir, "profiles.png")))
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print("usage: plan_and_plot.py OUT_DIR", file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
