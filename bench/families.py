#!/usr/bin/python3
"""Family benchmark: sbmpo-plan on every scenario family, with the analytic connection on and off,
every claimed success replayed by the independent verifier, one Markdown table per family.

    /usr/bin/python3 bench/families.py [--build build] [--budget 3] [--jobs 2]
        [--families a,b,...] [--instances N] [--modes on,off] [--outdir DIR] [--update-results]
        [--no-extras] [--min-rate F]

Reads examples/families/FAMILY/*.yaml (scripts/gen_families.py writes them). For each mode it
writes a copy of each scenario into BUILD/families/MODE/ with two planner keys appended:
`time_budget_s: BUDGET` (so a failure ends; the CLI's own default is 60 s) and, for the mode
`off`, `analytic_connection: false`. Every other setting is the library default. It runs
`BUILD/src/sbmpo-plan SCENARIO --out PLAN.csv --summary PLAN.json --quiet` (JOBS at a time),
then verifies every plan whose summary says solved with scripts/verify/sbmpo_verify.py's
verify() (default options: RK4 replay at >= 4 sub-steps per second, goal, every obstacle against
the chaser's oriented box). Outputs, all in BUILD/families/: families.md (the tables),
families.json (every row). --update-results replaces the marked section of bench/RESULTS.md
(between `<!-- families:begin -->` and `<!-- families:end -->`; appended when absent).

Columns: `solved+verified` (the summary says solved and the verifier agrees),
`<= 1 s` (solved+verified with planning_time_s <= 1), median planning time over the solved
runs, and the median and worst ratio of the cost achieved to a lower bound:
  min_distance  path length / LB_d. LB_d = max(straight line, the shortest path around each
                single inflated sphere) - goal position tolerance. A sphere of radius R is
                inflated to R + min(size)/2 + max(0, clearance_m - 0.02): the chaser's box holds
                the ball of radius min(size)/2 about its centre and the verifier asks for
                clearance_m less its 2 cm pose slack. Any collision-free path avoids every
                inflated sphere, so it is at least as long as the shortest path around the
                worst one alone (tangent segment, great-circle arc, tangent segment, in the
                plane of the start, the goal and the centre).
  min_time      duration / LB_t. LB_t = max(T_trans, T_rot). T_trans: the minimum time of the
                projection on the start-goal line, a double integrator with |a| <= |max_thrust|/m
                (any attitude; the Euclidean norm of the per-axis bounds), from the start's to the
                goal's projected velocity, over the distance less the position tolerance.
                T_rot (when start and goal are at rest in rate): 2 sqrt(theta / alpha), theta the
                rotation angle less the attitude tolerance, alpha = |max_torque| / min inertia
                eigenvalue. Under HCW the natural accelerations are not included, so LB_t is then
                a free-space reference, not a strict bound (marked).
  min_fuel      not ratioed.
Exit status: 1 when the verifier rejects any plan that sbmpo-plan called solved (or, with
--min-rate F, when a family and mode solves less than F); 2 on usage errors; else 0.
Failures are counted by the summary's status (node_limit, time_limit, ...), or `unverified`
with the failed checks.
"""
import argparse
import concurrent.futures as cf
import datetime
import json
import math
import multiprocessing
import os
import platform
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts", "verify"))

from sbmpo_verify import verify  # noqa: E402
from sbmpo_verifier.scenario import load_scenario  # noqa: E402
from sbmpo_verifier import dynamics as vdyn  # noqa: E402

BEGIN, END = "<!-- families:begin -->", "<!-- families:end -->"


# ----------------------------------------------------------------------------- lower bounds

def _norm(v):
    return math.sqrt(sum(c * c for c in v))


def _sub(a, b):
    return [x - y for x, y in zip(a, b)]


def _dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def sphere_detour(a, b, c, r):
    """Shortest path from a to b that stays outside the ball (c, r); a and b outside it."""
    pa, pb = _sub(a, c), _sub(b, c)
    da, db = _norm(pa), _norm(pb)
    straight = _norm(_sub(a, b))
    if da <= r or db <= r:
        return straight  # the bound does not apply; the straight line is still a bound
    # does the segment a-b meet the ball?
    ab = _sub(b, a)
    L2 = _dot(ab, ab)
    t = 0.0 if L2 == 0 else max(0.0, min(1.0, -_dot(pa, ab) / L2))
    closest = [pa[i] + t * ab[i] for i in range(3)]
    if _norm(closest) >= r:
        return straight
    theta = math.acos(max(-1.0, min(1.0, _dot(pa, pb) / (da * db))))
    arc = theta - math.acos(r / da) - math.acos(r / db)
    if arc <= 0:
        return straight
    return math.sqrt(da * da - r * r) + math.sqrt(db * db - r * r) + r * arc


def distance_bound(sc):
    a, b = list(sc.start.r), list(sc.goal.r)
    best = _norm(_sub(a, b))
    inflate = min(sc.spacecraft.size) / 2.0 + max(0.0, sc.clearance_m - 0.02)
    kind = "line"
    for ob in sc.obstacles:
        if ob.kind == "sphere":
            d = sphere_detour(a, b, list(ob.center), ob.radius + inflate)
            if d > best + 1e-9:
                best, kind = d, "sphere tangent"
    return max(0.0, best - sc.tolerance.position_m), kind


def min_time_1d(d, v0, v1, A):
    """Minimum time of x'' = u, |u| <= A, from (0, v0) to (d, v1)."""
    best = math.inf
    # accelerate then decelerate: peak speed vp >= max(v0, v1)
    vp2 = A * d + 0.5 * (v0 * v0 + v1 * v1)
    if vp2 >= 0:
        vp = math.sqrt(vp2)
        if vp >= v0 - 1e-12 and vp >= v1 - 1e-12:
            best = min(best, (2 * vp - v0 - v1) / A)
    # decelerate then accelerate: extreme velocity vm <= min(v0, v1)
    vm2 = 0.5 * (v0 * v0 + v1 * v1) - A * d
    if vm2 >= 0:
        for vm in (math.sqrt(vm2), -math.sqrt(vm2)):
            if vm <= v0 + 1e-12 and vm <= v1 + 1e-12:
                best = min(best, (v0 + v1 - 2 * vm) / A)
    return best


def _quat_angle_deg(q1, q2):
    d = abs(_dot(q1, q2)) / (_norm(q1) * _norm(q2))
    return math.degrees(2.0 * math.acos(min(1.0, d)))


def _min_eig_sym3(m):
    import numpy as np
    return float(min(np.linalg.eigvalsh(np.array(m, dtype=float))))


def time_bound(sc):
    sp = sc.spacecraft
    A = _norm(sp.max_thrust) / sp.mass
    dvec = _sub(sc.goal.r, sc.start.r)
    dist = _norm(dvec)
    if dist > 0:
        e = [c / dist for c in dvec]
        t_tr = min_time_1d(max(0.0, dist - sc.tolerance.position_m), _dot(sc.start.v, e), _dot(sc.goal.v, e), A)
    else:
        t_tr = 0.0
    t_rot = 0.0
    if _norm(sc.start.w) == 0 and _norm(sc.goal.w) == 0:
        theta = math.radians(max(0.0, _quat_angle_deg(sc.start.q, sc.goal.q) - sc.tolerance.attitude_deg))
        alpha = _norm(sp.max_torque) / _min_eig_sym3(sp.inertia)
        t_rot = 2.0 * math.sqrt(theta / alpha)
    return max(t_tr, t_rot), ("rotation" if t_rot > t_tr else "translation")


# ----------------------------------------------------------------------------- running

def scenario_objective(path):
    with open(path, encoding="utf-8") as f:
        for line in f:
            s = line.strip()
            if s.startswith("objective:"):
                return s.split(":", 1)[1].split("#")[0].strip()
    return "min_time"


def prepare(src, dst, mode, budget, extra=()):
    with open(src, encoding="utf-8") as f:
        text = f.read()
    if "\nplanner:\n" not in text:
        text += "planner:\n"
    assert text.rstrip("\n").split("\n")[-1].startswith("  "), src  # planner is the last block
    if not any(kv.split(":")[0].strip() == "time_budget_s" for kv in extra):
        text += "  time_budget_s: %r          # added by bench/families.py\n" % budget
    if mode == "off":
        text += "  analytic_connection: false   # added by bench/families.py\n"
    for kv in extra:
        text += "  %s   # added by bench/families.py --set\n" % kv
    os.makedirs(os.path.dirname(dst), exist_ok=True)
    with open(dst, "w", encoding="utf-8") as f:
        f.write(text)


def plan_one(cli, yaml_path):
    base = yaml_path[:-5]
    csv, js = base + ".csv", base + ".json"
    for p in (csv, js):
        if os.path.exists(p):
            os.remove(p)
    t0 = time.monotonic()
    proc = subprocess.run([cli, yaml_path, "--out", csv, "--summary", js, "--quiet"],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = time.monotonic() - t0
    row = {"yaml": yaml_path, "csv": csv, "rc": proc.returncode, "wall_s": wall}
    if os.path.exists(js):
        with open(js, encoding="utf-8") as f:
            row["summary"] = json.load(f)
    else:
        row["summary"] = None
        row["stderr"] = proc.stderr.strip()[-400:]
    return row


def verify_one(args):
    yaml_path, csv = args
    try:
        rep = verify(yaml_path, csv)
        return {"verified": bool(rep["verified"]), "failed_checks": rep.get("failed_checks", [])}
    except Exception as e:  # an input the verifier refuses is a failed verification
        return {"verified": False, "failed_checks": ["error: %s" % e]}


def _median(xs):
    return statistics.median(xs) if xs else None


def _fmt(x, f="%.3f"):
    return "-" if x is None else f % x


def family_table(fam, rows_by_mode, budget):
    lines = ["#### %s (%d instances)" % (fam, len(next(iter(rows_by_mode.values())))), "",
             "| connection | solved+verified | <= 1 s | median planning time (s) | objective | median cost / LB | worst cost / LB | LB kind | failures |",
             "|---|---|---|---|---|---|---|---|---|"]
    for mode, rows in rows_by_mode.items():
        n = len(rows)
        ok = [r for r in rows if r["ok"]]
        fast = [r for r in ok if r["planning_time_s"] is not None and r["planning_time_s"] <= 1.0]
        times = [r["planning_time_s"] for r in rows if r["solved"] and r["planning_time_s"] is not None]
        objs = sorted({r["objective"] for r in rows})
        cells = []
        for o in objs:
            ratios = [r["ratio"] for r in ok if r["objective"] == o and r["ratio"] is not None]
            cells.append((o, _median(ratios), max(ratios) if ratios else None,
                          ",".join(sorted({r["lb_kind"] for r in rows if r["objective"] == o}))))
        fails = {}
        for r in rows:
            if not r["ok"]:
                fails[r["failure"]] = fails.get(r["failure"], 0) + 1
        fail_txt = ", ".join("%s %d" % kv for kv in sorted(fails.items())) or "-"
        for j, (o, med, worst, kind) in enumerate(cells):
            head = ("%s | %d/%d (%.0f %%) | %d/%d (%.0f %%) | %s" %
                    (mode, len(ok), n, 100.0 * len(ok) / n, len(fast), n, 100.0 * len(fast) / n,
                     _fmt(_median(times)))) if j == 0 else " | | | "
            lines.append("| %s | %s | %s | %s | %s | %s |" %
                         (head, o, _fmt(med, "%.4f"), _fmt(worst, "%.4f"), kind, fail_txt if j == 0 else ""))
    return "\n".join(lines)


def hcw_replay_extra(cli, outdir):
    """A free-space plan replayed open loop under HCW at 400 km: the miss at the end."""
    mu, re = 398600.4418, 6378.137
    n = math.sqrt(mu / (re + 400.0) ** 3)
    lines = ["#### A free-space plan flown under HCW at 400 km (n = %.6f rad/s)" % n, "",
             "Each shipped free-space scenario is planned as it is (library defaults), then its controls are",
             "replayed open loop through the verifier's HCW model (`sbmpo_verifier.dynamics.replay`,",
             "LVLH axes = the planner's target axes, 4 sub-steps per second) from the same start.", "",
             "| scenario | duration (s) | free-space end miss (m) | HCW end miss (m) | HCW end speed error (m/s) |",
             "|---|---|---|---|---|"]
    import numpy as np
    for name in ("paper-uncluttered", "paper-cluttered"):
        src = os.path.join(ROOT, "examples", "scenarios", name + ".yaml")
        base = os.path.join(outdir, "hcw-replay", name)
        os.makedirs(os.path.dirname(base), exist_ok=True)
        proc = subprocess.run([cli, src, "--out", base + ".csv", "--summary", base + ".json", "--quiet"],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if proc.returncode != 0:
            lines.append("| %s | plan failed (exit %d) | | | |" % (name, proc.returncode))
            continue
        rows = np.loadtxt(base + ".csv", delimiter=",", skiprows=1, ndmin=2)
        sc = load_scenario(src)
        times, x0, ctrl = rows[:, 0], rows[0, 1:14], rows[:, 14:20]
        goal_r, goal_v = np.array(sc.goal.r), np.array(sc.goal.v)
        res = {}
        for label, dyn in (("free", vdyn_free()), ("hcw", vdyn_hcw(n))):
            rep = vdyn.replay(sc.spacecraft, dyn, times, x0, ctrl, per_second=4.0)
            end = rep.states[-1]
            res[label] = (float(np.linalg.norm(end[0:3] - goal_r)), float(np.linalg.norm(end[3:6] - goal_v)))
        lines.append("| %s | %.1f | %.2e | %.2f | %.3f |" % (name, times[-1], res["free"][0], res["hcw"][0], res["hcw"][1]))
    return "\n".join(lines)


def vdyn_free():
    from sbmpo_verifier.scenario import Dynamics
    return Dynamics()


def vdyn_hcw(n):
    from sbmpo_verifier.scenario import Dynamics
    return Dynamics("hcw", n, False)


def main(argv=None):
    ap = argparse.ArgumentParser(description="sbmpo family benchmark")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--cli", default=None, help="the sbmpo-plan binary (default BUILD/src/sbmpo-plan)")
    ap.add_argument("--families-dir", default=os.path.join(ROOT, "examples", "families"))
    ap.add_argument("--budget", type=float, default=3.0, help="planner.time_budget_s for every run (s)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--families", default="", help="comma-separated subset (default: all)")
    ap.add_argument("--instances", type=int, default=0, help="first N instances of each family (0: all)")
    ap.add_argument("--modes", default="on,off")
    ap.add_argument("--outdir", default=None, help="where runs and tables go (default BUILD/families)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="an experiment: add planner KEY: VALUE to every scenario (not the defaults; "
                         "refused with --update-results)")
    ap.add_argument("--update-results", action="store_true")
    ap.add_argument("--no-extras", action="store_true", help="skip the HCW replay of free-space plans")
    ap.add_argument("--min-rate", type=float, default=None,
                    help="exit 1 unless every family and mode has at least this solved+verified fraction")
    a = ap.parse_args(argv)
    build = os.path.abspath(a.build)
    cli = os.path.abspath(a.cli) if a.cli else os.path.join(build, "src", "sbmpo-plan")
    if not os.access(cli, os.X_OK):
        print("families.py: %s not found; build it: cmake --build %s --target sbmpo-plan" % (cli, a.build), file=sys.stderr)
        return 2
    extra = []
    for kv in a.set:
        if "=" not in kv:
            ap.error("--set takes KEY=VALUE, got %r" % kv)
        k, v = kv.split("=", 1)
        extra.append("%s: %s" % (k.strip(), v.strip()))
    if extra and a.update_results:
        ap.error("--update-results records the defaults only; drop --set")
    modes = [m for m in a.modes.split(",") if m]
    for m in modes:
        if m not in ("on", "off"):
            ap.error("--modes: on and/or off, got %r" % m)
    fams = sorted(d for d in os.listdir(a.families_dir) if os.path.isdir(os.path.join(a.families_dir, d)))
    if a.families:
        want = a.families.split(",")
        unknown = [w for w in want if w not in fams]
        if unknown:
            ap.error("unknown families: %s (known: %s)" % (", ".join(unknown), ", ".join(fams)))
        fams = [f for f in fams if f in want]
    outdir = os.path.abspath(a.outdir) if a.outdir else os.path.join(build, "families-set" if extra else "families")
    jobs = []
    for fam in fams:
        files = sorted(f for f in os.listdir(os.path.join(a.families_dir, fam)) if f.endswith(".yaml"))
        if a.instances:
            files = files[:a.instances]
        for f in files:
            src = os.path.join(a.families_dir, fam, f)
            for m in modes:
                dst = os.path.join(outdir, m, fam, f)
                prepare(src, dst, m, a.budget, extra)
                jobs.append((fam, m, src, dst))
    t_start = time.monotonic()
    with cf.ThreadPoolExecutor(max_workers=a.jobs) as ex:
        planned = list(ex.map(lambda j: plan_one(cli, j[3]), jobs))
    t_plan = time.monotonic() - t_start
    to_verify = [(p["yaml"], p["csv"]) for p in planned
                 if p["summary"] and p["summary"].get("solved") and os.path.exists(p["csv"])]
    with multiprocessing.Pool(a.jobs) as pool:
        verdicts = dict(zip([v[0] for v in to_verify], pool.map(verify_one, to_verify)))
    rows = []
    for (fam, mode, src, dst), p in zip(jobs, planned):
        s = p["summary"] or {}
        sc = load_scenario(src)
        obj = s.get("objective") or scenario_objective(src)
        if obj == "min_distance":
            lb, kind = distance_bound(sc)
            cost = s.get("path_length_m")
        elif obj == "min_time":
            lb, kind = time_bound(sc)
            cost = s.get("duration_s")
            if sc.dynamics.model == "hcw":
                kind += " (free-space ref.)"
        else:
            lb, kind, cost = None, "-", None
        solved = bool(s.get("solved"))
        v = verdicts.get(dst)
        ok = solved and v is not None and v["verified"]
        if not p["summary"]:
            failure = "cli exit %d: %s" % (p["rc"], p.get("stderr", ""))
        elif not solved:
            failure = s.get("status", "?")
        elif not ok:
            failure = "unverified (%s)" % ",".join(v["failed_checks"] if v else ["no csv"])
        else:
            failure = None
        rows.append({"family": fam, "mode": mode, "scenario": os.path.relpath(src, ROOT), "objective": obj,
                     "status": s.get("status"), "solved": solved, "verified": bool(v and v["verified"]),
                     "ok": ok, "failure": failure,
                     "failed_checks": v["failed_checks"] if v else None,
                     "planning_time_s": s.get("planning_time_s"), "iterations": s.get("iterations"),
                     "nodes": s.get("nodes"), "path_length_m": s.get("path_length_m"),
                     "duration_s": s.get("duration_s"), "cost_metric": cost, "lower_bound": lb,
                     "lb_kind": kind, "ratio": (cost / lb) if (ok and cost is not None and lb) else None})
    # ---- report
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    cmd = "/usr/bin/python3 bench/families.py " + " ".join(argv if argv is not None else sys.argv[1:])
    md = ["### Scenario families (%s)" % stamp, "",
          "Command: `%s` (from the repository root, `build/src/sbmpo-plan` built Release; %s, %d cores; "
          "%d runs planned in %.0f s, %d plans verified). Library defaults except `time_budget_s: %g` (unless set below; and "
          "`analytic_connection: false` for `off`)%s. Scenarios: `examples/families/` "
          "(`/usr/bin/python3 scripts/gen_families.py --check`). Lower bounds (LB) and columns: bench/families.py's docstring."
          % (cmd.strip(), platform.node() or "host", os.cpu_count() or 0, len(jobs), t_plan, len(to_verify), a.budget,
             "".join(", **`%s`** (an experiment, not the defaults)" % e for e in extra)), ""]
    summary = ["| family | n | " + " | ".join("%s: solved+verified / <= 1 s" % m for m in modes) + " |",
               "|---|---|" + "---|" * len(modes)]
    worst = {}
    for fam in fams:
        by_mode = {m: [r for r in rows if r["family"] == fam and r["mode"] == m] for m in modes}
        cells = []
        for m in modes:
            rs = by_mode[m]
            ok = sum(r["ok"] for r in rs)
            fast = sum(r["ok"] and r["planning_time_s"] is not None and r["planning_time_s"] <= 1.0 for r in rs)
            cells.append("%.0f %% / %.0f %%" % (100.0 * ok / len(rs), 100.0 * fast / len(rs)))
            worst[(fam, m)] = ok / len(rs)
        summary.append("| %s | %d | %s |" % (fam, len(by_mode[modes[0]]), " | ".join(cells)))
    md += summary + [""]
    for m, target in (("on", 0.95), ("off", 0.80)):
        if m in modes:
            fast_rates = {}
            for fam in fams:
                rs = [r for r in rows if r["family"] == fam and r["mode"] == m]
                fast_rates[fam] = sum(r["ok"] and r["planning_time_s"] is not None and r["planning_time_s"] <= 1.0
                                      for r in rs) / len(rs)
            missed = [f for f in fams if (fast_rates[f] if m == "on" else worst[(f, m)]) < target]
            what = "solved+verified within 1 s" if m == "on" else "solved+verified"
            md.append("Target (issue 10 section 6), connection %s: >= %.0f %% of every family %s: **%s**%s." %
                      (m, 100 * target, what, "met" if not missed else "missed",
                       "" if not missed else " (%s)" % ", ".join(missed)))
    md.append("")
    for fam in fams:
        md.append(family_table(fam, {m: [r for r in rows if r["family"] == fam and r["mode"] == m] for m in modes}, a.budget))
        md.append("")
    if not a.no_extras:
        md.append(hcw_replay_extra(cli, outdir))
        md.append("")
    text = "\n".join(md)
    os.makedirs(outdir, exist_ok=True)
    with open(os.path.join(outdir, "families.md"), "w", encoding="utf-8") as f:
        f.write(text)
    with open(os.path.join(outdir, "families.json"), "w", encoding="utf-8") as f:
        json.dump(rows, f, indent=1)
    print(text)
    print("\nfamilies.py: wrote %s and families.json" % os.path.join(outdir, "families.md"))
    if a.update_results:
        path = os.path.join(ROOT, "bench", "RESULTS.md")
        with open(path, encoding="utf-8") as f:
            res = f.read()
        block = "%s\n%s\n%s" % (BEGIN, text.rstrip("\n"), END)
        if BEGIN in res and END in res:
            res = res[:res.index(BEGIN)] + block + res[res.index(END) + len(END):]
        else:
            res = res.rstrip("\n") + "\n\n## Scenario families (issue 10 section 6, issue 11)\n\n" + block + "\n"
        with open(path, "w", encoding="utf-8") as f:
            f.write(res)
        print("families.py: updated the families section of %s" % path)
    bad = [r["scenario"] + " (" + r["mode"] + ")" for r in rows if r["solved"] and not r["verified"]]
    if bad:
        print("families.py: the verifier rejects %d claimed successes: %s" % (len(bad), ", ".join(bad)), file=sys.stderr)
        return 1
    if a.min_rate is not None and any(v < a.min_rate for v in worst.values()):
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
