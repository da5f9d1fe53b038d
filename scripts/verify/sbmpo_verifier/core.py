"""verify(): every check of one (scenario, plan) pair, as a JSON-ready report.

Checks, in order (a check that cannot run because an earlier one failed is reported with
"pass": null and the reason in "skipped"):

  format      header and numbers (plan_csv), t_0 = 0, t strictly increasing, |q| = 1 (1e-6)
  start       row 0 equals the scenario's start: 1e-9 m, 1e-9 m/s, 1e-9 rad, 1e-9 rad/s
  controls    |u_k| <= max_thrust_k, |tau_k| <= max_torque_k, relative slack 1e-9
              (10 % with applied_controls=True, for executed closed-loop controls)
  replay      open-loop RK4 replay from row 0 (dynamics.py) against every row: position
              <= 1e-3 m and velocity <= 1e-4 m/s (attitude and rate deviations reported);
              with truth= (a two_body truth: a campaign flown in it) the replay is the
              two-body (+J2) propagation of two_body.py instead, with the same limits
  goal        the replayed final state against the goal and its tolerances, or with
              approach.capture against the capture envelope (_check_capture) (attitude: the
              rotation angle between q and q_goal, q ~ -q); skipped with check_goal=False
  obstacles   minimum clearance of the chaser's box to every obstacle over the dense poses
              (sampling.py, clearance.py): clearance >= required = max(0, clearance_m - 0.02 m)
              (the 2 cm is the pose spacing); for obstacles with target: true while the
              chaser's centre is inside the approach corridor, clearance > 0. Contact
              (clearance <= 0) always fails, even when clearance_m < 0.02 m. Reported per
              obstacle: the raw minimum clearance and the minimum of clearance - required.
  executed_run=True (an executed closed-loop run, sbmpo-plan --closed-loop): row 0 is the
              dispersed true start, so the start check is skipped; the controls are the applied
              ones (applied_controls); the obstacle check asks for no contact only
              (clearance > 0: the run's success criterion), not the planning margin clearance_m.
  approach.*  cone, closing_speed, keep_out_sphere, plume, passive_safety (approach.py)

If the replay diverges (a state not finite or beyond +-1e12), replay fails and the goal,
obstacle and approach checks are skipped.

Tolerances: the start (1e-9), control (1e-9 relative) and replay (1e-3 m, 1e-4 m/s)
tolerances, and the approach tolerances (approach.py: 1e-3 deg, 1e-5 m/s, 1e-3 m), exist only
for floating-point and integrator differences between the planner and this verifier; the
0.02 m obstacle slack is the dense pose spacing. None of them is a design margin.

Margins: >= 0 means satisfied. For the single-quantity geometric rules the margin is in the
quantity's unit (m, m/s, deg). For checks made of several quantities against limits
(start, controls, replay, goal) the margin is 1 - max(value / limit) over the quantities
(dimensionless), and each quantity is reported with its value, limit and unit.
"""
import math
import os

import numpy as np

from . import approach as appr
from . import clearance
from . import dynamics as dyn
from . import plan_csv
from . import rotations as rot
from . import sampling
from . import two_body
from .errors import InputError
from .scenario import load_scenario

DEFAULTS = {
    "substeps_per_second": 4.0,
    "applied_controls": False,
    "check_goal": True,
    "replay_position_tol_m": 1e-3,
    "replay_velocity_tol_mps": 1e-4,
    "angle_tol_deg": 1e-3,
    "speed_tol_mps": 1e-5,
    "distance_tol_m": 1e-3,
    "pose_step_m": 0.02,
    "obstacle_slack_m": 0.02,
    "executed_run": False,
    # The truth the plan is replayed in: None (the scenario's dynamics, RK4) or a two_body.Truth
    # / its dict ({"model": "two_body", "j2", "mean_motion_rad_s", "elements", ...}: the campaign
    # JSON's "truth"), replayed by two_body.dense_replay (DOP853, rtol 1e-13).
    "truth": None,
}
START_TOL = 1e-9
MAX_SUBSTEPS = 5_000_000       # a day-long plan at 4 sub-steps per second is 345 600
MAX_POSES = 5_000_000          # 100 km of path at 2 cm
CONTROL_SLACK = 1e-9
APPLIED_CONTROL_SLACK = 0.10


def verify(scenario, plan, **options):
    """Verify one plan against its scenario.

    scenario: a YAML path, a parsed dict (meshes resolved from ``base_dir``, default the
    current directory) or a scenario.Scenario. plan: a CSV path or (N, 20) rows in the CSV's
    column order. Options (see DEFAULTS): substeps_per_second, applied_controls,
    check_goal, replay_position_tol_m, replay_velocity_tol_mps, angle_tol_deg,
    speed_tol_mps, distance_tol_m, pose_step_m, obstacle_slack_m, base_dir.
    Raises InputError for unreadable or invalid input. Returns the report dict; its
    "verified" is True when every check that ran passed.
    """
    base_dir = options.pop("base_dir", None)
    unknown = set(options) - set(DEFAULTS)
    if unknown:
        raise InputError("verify(): unknown option(s) %s" % ", ".join(sorted(unknown)))
    opt = dict(DEFAULTS, **options)
    if not opt["substeps_per_second"] > 0:
        raise InputError("--substeps-per-second must be positive, got %r"
                         % opt["substeps_per_second"])
    sc = load_scenario(scenario, base_dir=base_dir)
    plan_name = os.fspath(plan) if isinstance(plan, (str, bytes, os.PathLike)) else "<rows>"
    rows = plan_csv.read_plan(plan)
    v = _Verification(sc, rows, plan_name, opt)
    if opt["executed_run"]:
        v.commanded = plan_csv.read_commanded(plan)
    return v.run()


class _Verification:
    def __init__(self, sc, rows, plan_name, opt):
        self.sc, self.rows, self.opt = sc, rows, opt
        # An executed run's commanded controls (which thrusters fire: the plume rule), or None.
        self.commanded = None
        self.report = {"scenario": sc.path or sc.name, "plan": plan_name, "name": sc.name,
                       "verified": None, "checks": {}, "failures": [], "notes": [],
                       "options": dict(opt)}

    # ------------------------------------------------------------------ driver

    def run(self):
        fmt = plan_csv.check_format(self.rows)
        self._record("format", fmt, "; ".join(fmt["problems"]))
        later = ["start", "controls", "replay", "goal", "obstacles"]
        if not fmt["pass"]:
            for name in later + self._approach_checks():
                self._skip(name, "the format check failed")
            return self._finish()
        if self.opt["executed_run"]:
            self._skip("start", "an executed run starts at its dispersed true start")
        else:
            self._check_start()
        self._check_controls()
        self._replay()
        sane = np.all(np.isfinite(self.replay.states) & (np.abs(self.replay.states) < 1e12),
                      axis=1)
        if not np.all(sane):
            bad = int(np.nonzero(~sane)[0][0])
            row = int(self.replay.row_of[bad])
            self._record("replay", {"pass": False, "margin": None, "row": row,
                                    "t_s": float(self.replay.times[bad])},
                         "the replay diverged (a state beyond +-1e12 or not finite)%s"
                         % self._where(row))
            for name in ["goal", "obstacles"] + self._approach_checks():
                self._skip(name, "the replay diverged")
            return self._finish()
        self._check_replay()
        if self.opt["check_goal"]:
            self._check_goal()
        else:
            self._skip("goal", "--no-goal")
        self.trajectory = sampling.Trajectory(self.replay)
        try:
            self.poses = sampling.dense_poses(self.replay, self.sc.spacecraft.half_diagonal,
                                              self.opt["pose_step_m"], self.trajectory,
                                              MAX_POSES)
        except InputError as e:
            raise InputError("%s: %s" % (self.report["plan"], e))
        ap = self.sc.approach
        self.in_corridor = appr.corridor_mask(ap, self.poses.r)
        self._check_obstacles()
        if ap is not None:
            self._check_approach(ap)
        self._summary()
        return self._finish()

    def _approach_checks(self):
        ap = self.sc.approach
        if ap is None:
            return []
        blocks = [("cone", "approach.cone"), ("closing_speed", "approach.closing_speed"),
                  ("keep_out", _keep_out_check(ap)), ("plume", "approach.plume"),
                  ("passive_safety", "approach.passive_safety")]
        return [name for attr, name in blocks
                if getattr(ap, attr) is not None or (attr == "keep_out" and ap.zones)]

    def _finish(self):
        checks = self.report["checks"]
        self.report["verified"] = all(c.get("pass") is not False for c in checks.values())
        self.report["failed_checks"] = [k for k, c in checks.items() if c.get("pass") is False]
        return _json_safe(self.report)

    def _record(self, name, result, failure_text):
        self.report["checks"][name] = result
        if result.get("pass") is False:
            self.report["failures"].append("FAIL %s: %s" % (name, failure_text))

    def _skip(self, name, why):
        self.report["checks"][name] = {"pass": None, "skipped": why}

    def _where(self, row=None, t=None):
        if row is None:
            return ""
        t = self.rows[row, 0] if t is None else t
        return " at t=%.6g s (row %d)" % (t, row)

    # ------------------------------------------------------------------ start

    def _check_start(self):
        r0 = self.rows[0]
        st = self.sc.start
        errs = {
            "position_m": _norm(r0[1:4] - np.asarray(st.r)),
            "velocity_mps": _norm(r0[4:7] - np.asarray(st.v)),
            "attitude_rad": rot.angle_between(rot.qnormalize(tuple(r0[7:11])), st.q),
            "angular_velocity_rad_s": _norm(r0[11:14] - np.asarray(st.w)),
        }
        comps = {k: {"value": v, "limit": START_TOL} for k, v in errs.items()}
        res = _components(comps)
        worst = res["worst"]
        self._record("start", res, "row 0 differs from the scenario's start: %s = %.3g > %g%s"
                     % (worst, errs[worst], START_TOL, self._where(0)))

    # ------------------------------------------------------------------ controls

    def _check_controls(self):
        sp = self.sc.spacecraft
        applied = self.opt["applied_controls"] or self.opt["executed_run"]
        slack = APPLIED_CONTROL_SLACK if applied else CONTROL_SLACK
        limits = np.asarray(sp.max_thrust + sp.max_torque)
        mags = np.abs(self.rows[:, 14:20])
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(limits > 0, mags / np.where(limits > 0, limits, 1.0),
                             np.where(mags > 0, np.inf, 0.0))
        i, k = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
        worst = float(ratio[i, k])
        names = ["ux", "uy", "uz", "taux", "tauy", "tauz"]
        res = {"pass": bool(worst <= 1.0 + slack), "margin": 1.0 - worst / (1.0 + slack),
               "unit": "1 - ratio / (1 + slack)", "worst_ratio": worst,
               "worst_control": names[k], "row": int(i), "t_s": float(self.rows[i, 0]),
               "value": float(self.rows[i, 14 + k]), "limit": float(limits[k]),
               "relative_slack": slack, "applied_controls": self.opt["applied_controls"]}
        unit = "N" if k < 3 else "N m"
        self._record("controls", res, "|%s| = %.6g %s exceeds %.6g %s (ratio %.6g, slack %g)%s"
                     % (names[k], abs(res["value"]), unit, limits[k], unit, worst, slack,
                        self._where(int(i))))

    # ------------------------------------------------------------------ replay

    def _replay(self):
        truth = self.opt["truth"]
        if truth is not None:
            self._replay_two_body(truth)
            return
        dt = np.diff(self.rows[:, 0])
        total = sum(dyn.substeps(x, self.opt["substeps_per_second"]) for x in dt)
        if total > MAX_SUBSTEPS:
            raise InputError("%s: the plan needs %d RK4 sub-steps at %g per second (more than "
                             "%d): too long to replay" % (self.report["plan"], total,
                                                          self.opt["substeps_per_second"],
                                                          MAX_SUBSTEPS))
        self.replay = dyn.replay(self.sc.spacecraft, self.sc.dynamics, self.rows[:, 0],
                                 self.rows[0, 1:14], self.rows[:, 14:20],
                                 self.opt["substeps_per_second"])
        self.at_rows = self.replay.states[self.replay.row_index]

    def _replay_two_body(self, truth):
        if isinstance(truth, dict):
            if truth.get("model", "two_body") == "planner":
                self.opt["truth"] = None
                self._replay()
                return
            truth = two_body.Truth.from_dict(truth)
        sp = self.sc.spacecraft
        st, tt, ro, ri = two_body.dense_replay(self.rows, truth, sp.mass, np.asarray(sp.inertia, float),
                                               self.opt["substeps_per_second"])
        self.replay = dyn.Replay(st, tt, ro, ri)
        self.at_rows = self.replay.states[self.replay.row_index]
        self.report["truth"] = "two_body" + ("+J2" if truth.j2 else "")

    def _check_replay(self):
        a, b = self.at_rows, self.rows[:, 1:14]
        q_csv = b[:, 6:10] / np.linalg.norm(b[:, 6:10], axis=1)[:, None]
        dev = {
            "position_m": np.linalg.norm(a[:, 0:3] - b[:, 0:3], axis=1),
            "velocity_mps": np.linalg.norm(a[:, 3:6] - b[:, 3:6], axis=1),
            "attitude_rad": rot.angle_between_np(a[:, 6:10], q_csv),
            "angular_velocity_rad_s": np.linalg.norm(a[:, 10:13] - b[:, 10:13], axis=1),
        }
        limits = {"position_m": self.opt["replay_position_tol_m"],
                  "velocity_mps": self.opt["replay_velocity_tol_mps"]}
        comps = {}
        for key, values in dev.items():
            i = int(np.argmax(values))
            comps[key] = {"value": float(values[i]), "row": i, "t_s": float(self.rows[i, 0])}
            if key in limits:
                comps[key]["limit"] = limits[key]
        res = _components(comps)
        res["substeps"] = int(len(self.replay.states) - 1)
        self.report["replay_deviation"] = {k: v["value"] for k, v in comps.items()}
        w = res["worst"]
        self._record("replay", res, "replayed %s deviates by %.6g (limit %g)%s"
                     % (w, comps[w]["value"], limits.get(w, 0), self._where(comps[w]["row"])))

    # ------------------------------------------------------------------ goal

    def _check_goal(self):
        f = self.replay.states[-1]
        g, tol = self.sc.goal, self.sc.tolerance
        ap = self.sc.approach
        if ap is not None and getattr(ap, "capture", None) is not None:
            return self._check_capture(f, ap, g, tol)
        errs = {
            "position_m": (_norm(f[0:3] - np.asarray(g.r)), tol.position_m),
            "velocity_mps": (_norm(f[3:6] - np.asarray(g.v)), tol.velocity_mps),
            "attitude_deg": (math.degrees(rot.angle_between(tuple(f[6:10]), g.q)),
                             tol.attitude_deg),
            "angular_velocity_deg_s": (math.degrees(_norm(f[10:13] - np.asarray(g.w))),
                                       tol.angular_velocity_deg_s),
        }
        comps = {k: {"value": v, "limit": lim, "ratio": v / lim} for k, (v, lim) in errs.items()}
        res = _components(comps)
        res["t_s"] = float(self.rows[-1, 0])
        res["row"] = int(len(self.rows) - 1)
        self.report["goal_error"] = {k: v["value"] for k, v in comps.items()}
        self.report["goal_error_ratio"] = {k: v["ratio"] for k, v in comps.items()}
        w = res["worst"]
        self._record("goal", res, "replayed final %s error %.6g exceeds the tolerance %g"
                     " (ratio %.4g)%s" % (w, comps[w]["value"], comps[w]["limit"],
                                          comps[w]["ratio"], self._where(res["row"])))

    def _check_capture(self, f, ap, g, tol):
        """The goal of a docking approach with a capture block: the final state inside the
        capture envelope (axial distance to the port plane within the goal's position tolerance,
        lateral offset from the axis, attitude misalignment from the goal attitude, closing speed
        -v.a within [min, max]; the last as |s - mid| against the half width)."""
        cap = ap.capture
        a = np.asarray(ap.port_axis, dtype=float)
        rel = f[0:3] - np.asarray(ap.port_position, dtype=float)
        along = float(rel @ a)
        s = -float(f[3:6] @ a)
        mid = 0.5 * (cap["closing_speed_min_mps"] + cap["closing_speed_max_mps"])
        half = 0.5 * (cap["closing_speed_max_mps"] - cap["closing_speed_min_mps"])
        errs = {
            "axial_m": (abs(along), tol.position_m),
            "lateral_m": (_norm(rel - along * a), cap["lateral_m"]),
            "attitude_deg": (math.degrees(rot.angle_between(tuple(f[6:10]), g.q)), cap["angle_deg"]),
            "closing_speed_off_centre_mps": (abs(s - mid), half),
        }
        comps = {k: {"value": v, "limit": lim, "ratio": v / lim} for k, (v, lim) in errs.items()}
        res = _components(comps)
        res["t_s"] = float(self.rows[-1, 0])
        res["row"] = int(len(self.rows) - 1)
        res["capture"] = True
        res["closing_speed_mps"] = s
        self.report["goal_error"] = {k: v["value"] for k, v in comps.items()}
        self.report["goal_error_ratio"] = {k: v["ratio"] for k, v in comps.items()}
        w = res["worst"]
        self._record("goal", res, "final %s %.6g outside the capture envelope (limit %g, ratio %.4g)%s"
                     % (w, comps[w]["value"], comps[w]["limit"], comps[w]["ratio"],
                        self._where(res["row"])))

    # ------------------------------------------------------------------ obstacles

    def _check_obstacles(self):
        sc, poses = self.sc, self.poses
        required = (0.0 if self.opt["executed_run"]
                    else max(0.0, sc.clearance_m - self.opt["obstacle_slack_m"]))
        per, overall = [], None
        for ob in sc.obstacles:
            item = self._one_obstacle(ob, required)
            per.append(item)
            if overall is None or _lt(item["margin_m"], overall["margin_m"]):
                overall = item
        res = {"pass": all(o["pass"] for o in per), "unit": "m",
               "required_m": required, "poses": int(len(poses)), "per_obstacle": per}
        if per:
            lowest = min(per, key=lambda o: o["min_clearance_m"])
            res.update({"margin": overall["margin_m"], "t_s": overall["margin_t_s"],
                        "row": overall["margin_row"], "worst_obstacle": overall["obstacle"],
                        "min_clearance_m": lowest["min_clearance_m"],
                        "min_clearance_t_s": lowest["t_s"],
                        "min_clearance_obstacle": lowest["obstacle"]})
        else:
            res.update({"margin": None, "note": "no obstacles"})
        fails = [o for o in per if not o["pass"]]
        text = "; ".join("%s clearance %.6g m (required %s)%s" % (
            o["obstacle"], o["margin_clearance_m"], o["margin_rule"],
            self._where(o["margin_row"], o["margin_t_s"])) for o in fails)
        self._record("obstacles", res, text)

    def _one_obstacle(self, ob, required):
        """Minimum clearance and margin of one obstacle; the corridor split for targets."""
        poses, sp = self.poses, self.sc.spacecraft
        if ob.target and self.sc.approach is not None:
            subsets = [(np.nonzero(~self.in_corridor)[0], required, "outside_corridor"),
                       (np.nonzero(self.in_corridor)[0], 0.0, "in_corridor")]
        else:
            subsets = [(None, required, None)]
        item = {"obstacle": ob.label, "kind": ob.kind, "target": ob.target,
                "required_m": required, "min_clearance_m": math.inf, "t_s": None,
                "row": None, "margin_m": math.inf, "margin_t_s": None, "margin_row": None}
        for idx, req, key in subsets:
            value, p, detail = clearance.min_clearance(poses, sp, ob, idx)
            if p is None:
                continue
            t, row = float(poses.t[p]), int(poses.row[p])
            if key is not None:
                item[key + "_min_clearance_m"] = value
                item[key + "_t_s"] = t
            if value < item["min_clearance_m"]:
                item.update({"min_clearance_m": value, "t_s": t, "row": row})
                if detail and detail.get("triangle") is not None:
                    item["triangle"] = detail["triangle"]
            if value - req < item["margin_m"]:
                item.update({"margin_m": value - req, "margin_t_s": t, "margin_row": row,
                             "margin_clearance_m": value,
                             "margin_rule": ("> 0 (target, chaser in the corridor)"
                                             if key == "in_corridor"
                                             else ">= %.6g m and > 0" % req)})
        # required >= 0, so a contact (clearance <= 0) never passes
        item["pass"] = bool(item["margin_m"] > 0.0 or (item["margin_m"] == 0.0 and
                                                        item["margin_clearance_m"] > 0.0))
        return item

    # ------------------------------------------------------------------ approach

    def _check_approach(self, ap):
        o, poses, traj = self.opt, self.poses, self.trajectory
        if ap.cone is not None:
            res = appr.cone_rule(ap, poses, o["angle_tol_deg"], traj)
            self._record("approach.cone", res, "outside the cone: angle %s deg > half angle "
                         "%g deg at %s m from the port%s" % (
                             _fmt(res.get("angle_deg")), ap.cone["half_angle_deg"],
                             _fmt(res.get("range_m")), self._where(res["row"], res["t_s"])))
        if ap.closing_speed is not None:
            res = appr.closing_speed_rule(ap, poses, o["speed_tol_mps"], traj)
            self._note("approach.closing_speed", res)
            self._record("approach.closing_speed", res, "closing at %s m/s, limit %s m/s at "
                         "range %s m%s" % (_fmt(res.get("closing_speed_mps")),
                                           _fmt(res.get("limit_mps")),
                                           _fmt(res.get("range_m")),
                                           self._where(res["row"], res["t_s"])))
        if ap.keep_out is not None or ap.zones:
            res = appr.keep_out_rule(ap, poses, o["distance_tol_m"], traj)
            self._record(_keep_out_check(ap), res, "%s m inside keep-out zone %s outside the "
                         "corridor%s" % (_fmt(-res["margin"] if res.get("margin") is not None
                                              else None), res.get("zone"),
                                         self._where(res["row"], res["t_s"])))
        if ap.plume is not None:
            # The thrusters that fire: an executed run's commanded ones (its applied force is
            # tilted by the thrust misalignment, not fired by the thruster it leans toward).
            firing = self.commanded if self.commanded is not None else self.rows[:, 14:20]
            res = appr.plume_rule(ap, poses, firing,
                                  self.sc.spacecraft.max_thrust, o["angle_tol_deg"], traj,
                                  self._row_end_poses())
            self._note("approach.plume", res)
            self._record("approach.plume", res, "thruster on the %s axis exhausts %s deg from "
                         "the direction to the port (limit %g deg) at %s m%s" % (
                             res.get("thruster_axis"), _fmt(res.get("angle_deg")),
                             ap.plume["half_angle_deg"], _fmt(res.get("range_m")),
                             self._where(res["row"], res["t_s"])))
        if ap.passive_safety is not None:
            self._check_passive_safety(ap)

    def _note(self, name, res):
        if res.get("note_port"):
            self.report["notes"].append("%s: %s" % (name, res["note_port"]))

    def _row_end_poses(self):
        """Each row's end state (t_(i+1)) labelled with row i, whose control acts up to it."""
        ends = self.replay.row_index[1:]
        st = self.replay.states[ends]
        return sampling.Poses(self.replay.times[ends], st[:, 0:3], st[:, 3:6], st[:, 6:10],
                              np.arange(len(ends)))

    def _check_passive_safety(self, ap):
        """From every CSV row outside the corridor (its own state) and, between the rows, from
        the replayed states at least PASSIVE_SPACING_S apart (the whole path, not only the
        waypoints), each labelled with the row it belongs to."""
        rows = self.rows
        rp = self.replay
        picks = np.unique(np.searchsorted(
            rp.times, np.arange(rp.times[0], rp.times[-1], PASSIVE_SPACING_S)))
        picks = picks[picks < len(rp.times)]
        t = np.concatenate([rows[:, 0], rp.times[picks]])
        r = np.concatenate([rows[:, 1:4], rp.states[picks, 0:3]])
        v = np.concatenate([rows[:, 4:7], rp.states[picks, 3:6]])
        label = np.concatenate([np.arange(len(rows)), rp.row_of[picks]])
        outside = ~appr.corridor_mask(ap, r)
        n = self.sc.dynamics.mean_motion if self.sc.dynamics.model == "hcw" else 0.0
        res = appr.passive_safety_rule(ap, n, t[outside], r[outside], v[outside],
                                       label[outside], self.opt["distance_tol_m"])
        res["rows_checked"] = int(outside[:len(rows)].sum())
        res["states_checked"] = int(outside.sum())
        self._record("approach.passive_safety", res, "a free drift from this row comes %s m "
                     "inside keep-out zone %s after %s s%s" % (
                         _fmt(-res["min_distance_m"] if res.get("min_distance_m") is not None
                              else None), res.get("zone"),
                         _fmt(res.get("drift_time_s")), self._where(res["row"], res["t_s"])))

    # ------------------------------------------------------------------ summary

    def _summary(self):
        rows, m = self.rows, self.sc.spacecraft.mass
        dt = np.diff(rows[:, 0])
        u = rows[:-1, 14:17]
        steps = np.diff(self.replay.states[:, 0:3], axis=0)
        self.report["summary"] = {
            "duration_s": float(rows[-1, 0] - rows[0, 0]),
            "path_length_m": float(np.linalg.norm(steps, axis=1).sum()),
            "delta_v_L2_mps": float((np.linalg.norm(u, axis=1) * dt).sum() / m),
            "delta_v_L1_mps": float((np.abs(u).sum(axis=1) * dt).sum() / m),
            "rows": int(len(rows)), "substeps": int(len(steps)),
            "dense_poses": int(len(self.poses)),
        }


# ---------------------------------------------------------------------------- helpers


def _norm(v):
    return float(np.linalg.norm(v))


def _components(comps):
    """Check result from quantities {name: {value, limit?...}}: margin = 1 - max ratio."""
    gated = {k: c for k, c in comps.items() if c.get("limit") is not None}
    ratios = {k: c["value"] / c["limit"] for k, c in gated.items()}
    worst = max(ratios, key=ratios.get)
    return {"pass": all(c["value"] <= c["limit"] for c in gated.values()),
            "margin": 1.0 - ratios[worst], "unit": "1 - value / limit", "worst": worst,
            "components": comps}


def _lt(a, b):
    return a is not None and (b is None or a < b)


def _fmt(x):
    return "?" if x is None else "%.6g" % x


def _json_safe(obj):
    if isinstance(obj, dict):
        return {k: _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_json_safe(v) for v in obj]
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


PASSIVE_SPACING_S = 1.0   # replayed states drifted from between the rows, at least this apart


def _keep_out_check(ap):
    """The keep-out check's name: approach.keep_out_sphere for the shorthand alone (the name of
    earlier reports), approach.keep_out when the scenario lists zones."""
    return "approach.keep_out" if ap.zones else "approach.keep_out_sphere"
