#!/usr/bin/python3
"""sbmpo_verify: independent verifier of sbmpo-plan trajectories (shares no code with it).

    sbmpo_verify.py SCENARIO.yaml PLAN.csv [--json OUT.json] [--quiet]
                    [--substeps-per-second K] [--applied-controls] [--no-goal] [--executed-run]
                    [--replay-position-tol-m M] [--replay-velocity-tol-mps MPS]
    sbmpo_verify.py --batch PAIRS.txt [--json OUT.json] [same options]

PAIRS.txt: one pair per line, "scenario.yaml plan.csv" (shell-style quoting for paths with
spaces; blank lines and lines starting with # are ignored; relative paths are relative to
the current directory, like the command-line arguments).

Exit codes: 0 every plan verified; 1 a check failed (each failing check is one line on
stderr: the check, the worst value and where); 2 usage error or unreadable/invalid input
(one line naming the file and what is wrong). In batch mode an invalid pair is reported in
its entry ("error") and the other pairs are still verified; the exit code is the worst.

The JSON report is one object per pair (a list in batch mode); see sbmpo_verifier/core.py.

Python API (this file's folder on sys.path):

    from sbmpo_verify import verify, InputError
    report = verify("scenario.yaml", "plan.csv", substeps_per_second=8)
    report["verified"], report["checks"]["obstacles"]["margin"]

Always run it with /usr/bin/python3 (numpy and PyYAML).
"""
import argparse
import json
import os
import shlex
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from sbmpo_verifier import InputError, verify  # noqa: E402
from sbmpo_verifier.scenario import load_scenario  # noqa: E402

__all__ = ["verify", "InputError", "main"]


class _UsageError(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise _UsageError(message)


def _parser():
    p = _Parser(prog="sbmpo_verify.py", add_help=True,
                description="Independent verifier of sbmpo-plan trajectories.")
    p.add_argument("scenario", nargs="?", help="scenario YAML")
    p.add_argument("plan", nargs="?", help="plan CSV")
    p.add_argument("--batch", metavar="PAIRS.txt", help="verify every 'scenario plan' line")
    p.add_argument("--json", metavar="OUT.json", help="write the report here")
    p.add_argument("--quiet", action="store_true", help="no summary on stdout")
    p.add_argument("--substeps-per-second", type=float, default=4.0, metavar="K",
                   help="RK4 sub-steps per second of plan (at least 16 per row), default 4")
    p.add_argument("--applied-controls", action="store_true",
                   help="controls include actuator dispersions: allow 10%% over the limits")
    p.add_argument("--no-goal", action="store_true", help="skip the goal check")
    p.add_argument("--executed-run", action="store_true",
                   help="an executed closed-loop run (NAME/run-NNN.csv of sbmpo-plan --closed-loop): "
                        "no start check, applied controls, contact-only obstacle check")
    p.add_argument("--replay-position-tol-m", type=float, default=1e-3, metavar="M",
                   help="largest replay position deviation, default 1e-3 m")
    p.add_argument("--replay-velocity-tol-mps", type=float, default=1e-4, metavar="MPS",
                   help="largest replay velocity deviation, default 1e-4 m/s")
    return p


def _options(args):
    for name in ("substeps_per_second", "replay_position_tol_m", "replay_velocity_tol_mps"):
        value = getattr(args, name)
        if not (value > 0 and value < float("inf")):
            raise _UsageError("--%s must be a positive number" % name.replace("_", "-"))
    return {"substeps_per_second": args.substeps_per_second,
            "applied_controls": args.applied_controls, "check_goal": not args.no_goal,
            "executed_run": args.executed_run,
            "replay_position_tol_m": args.replay_position_tol_m,
            "replay_velocity_tol_mps": args.replay_velocity_tol_mps}


def _one(scenario, plan, opts, cache=None):
    """(report, exit code) of one pair; invalid input gives an error report and code 2.

    cache (batch mode): parsed scenarios (with their meshes) by path, reused while the
    scenario file is unchanged.
    """
    t0 = time.perf_counter()
    try:
        report = verify(_cached_scenario(scenario, cache), plan, **opts)
    except InputError as e:
        return {"scenario": scenario, "plan": plan, "verified": False, "error": str(e)}, 2
    report["verify_time_s"] = time.perf_counter() - t0
    return report, 0 if report["verified"] else 1


def _cached_scenario(path, cache):
    if cache is None:
        return path
    try:
        stamp = os.stat(path).st_mtime_ns
    except OSError:
        return path                      # let verify() report it
    key = os.path.abspath(path)
    hit = cache.get(key)
    if hit is None or hit[0] != stamp:
        hit = (stamp, load_scenario(path))
        cache[key] = hit
    return hit[1]


def _print(report, code, quiet, prefix=""):
    if code == 2:
        print(prefix + report["error"], file=sys.stderr)
        return
    for line in report["failures"]:
        print("%s%s: %s" % (prefix, report["plan"], line), file=sys.stderr)
    if quiet:
        return
    s = report.get("summary", {})
    status = "verified" if code == 0 else "FAILED (%s)" % ", ".join(report["failed_checks"])
    extra = ""
    if s:
        extra = " - %.2f s, %.2f m, delta-v %.4f m/s" % (s["duration_s"], s["path_length_m"],
                                                          s["delta_v_L2_mps"])
        ob = report["checks"].get("obstacles", {})
        if ob.get("min_clearance_m") is not None:
            extra += ", min clearance %.3f m" % ob["min_clearance_m"]
        dev = report.get("replay_deviation", {})
        extra += ", replay deviation %.2g m" % dev.get("position_m", float("nan"))
    print("%s%s: %s%s (%.3f s)" % (prefix, report["plan"], status, extra,
                                   report.get("verify_time_s", 0.0)))


def _read_pairs(path):
    try:
        with open(path, "r", encoding="utf-8") as f:
            lines = f.read().splitlines()
    except (OSError, UnicodeDecodeError) as e:
        raise InputError("%s: cannot read the pairs file: %s" % (path, getattr(e, "strerror",
                                                                              None) or e))
    pairs = []
    for number, line in enumerate(lines, 1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        try:
            fields = shlex.split(line)
        except ValueError as e:
            raise InputError("%s: line %d: %s" % (path, number, e))
        if len(fields) != 2:
            raise InputError("%s: line %d: expected 'scenario.yaml plan.csv', got %d field(s)"
                             % (path, number, len(fields)))
        pairs.append(tuple(fields))
    if not pairs:
        raise InputError("%s: no pairs" % path)
    return pairs


def _write_json(path, data):
    tmp = path + ".tmp%d" % os.getpid()
    try:
        with open(tmp, "w", encoding="utf-8") as f:
            json.dump(data, f, indent=2, allow_nan=False)
            f.write("\n")
        os.replace(tmp, path)
    except OSError as e:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise InputError("%s: cannot write the report: %s" % (path, e.strerror or e))


def main(argv=None):
    try:
        args = _parser().parse_args(argv)
        opts = _options(args)
        if args.batch:
            if args.scenario or args.plan:
                raise _UsageError("--batch takes no SCENARIO or PLAN argument")
            return _batch(args, opts)
        if not args.scenario or not args.plan:
            raise _UsageError("expected SCENARIO.yaml PLAN.csv (or --batch PAIRS.txt)")
        report, code = _one(args.scenario, args.plan, opts)
        _print(report, code, args.quiet)
        if args.json:
            _write_json(args.json, report)
        return code
    except _UsageError as e:
        print("sbmpo_verify.py: usage error: %s (see --help)" % e, file=sys.stderr)
        return 2
    except InputError as e:
        print(str(e), file=sys.stderr)
        return 2


def _batch(args, opts):
    pairs = _read_pairs(args.batch)
    reports, worst, cache = [], 0, {}
    for scenario, plan in pairs:
        report, code = _one(scenario, plan, opts, cache)
        _print(report, code, args.quiet)
        reports.append(report)
        worst = max(worst, code)
    if not args.quiet:
        ok = sum(1 for r in reports if r.get("verified"))
        print("%d/%d plans verified" % (ok, len(reports)))
    if args.json:
        _write_json(args.json, reports)
    return worst


if __name__ == "__main__":
    sys.exit(main())
