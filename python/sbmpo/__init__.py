"""sbmpo: Sampling-Based Model Predictive Optimization for spacecraft rendezvous, from Python.

The compiled part (sbmpo._core) binds the C++ library: the YAML scenario reader, the planner
facade, the closed loop and the campaign statistics. Nothing here shells out to sbmpo-plan.

    import sbmpo
    p = sbmpo.Problem.from_yaml("examples/scenarios/paper-cluttered.yaml")
    r = sbmpo.plan(p, seed=3)
    r.status, r.cost, r.x.shape          # 'solved', seconds, (N, 13)
    sbmpo.verify(p, r)["verified"]       # the independent verifier (scripts/verify)
    c = sbmpo.campaign(sbmpo.Problem.from_yaml("examples/scenarios/paper-cluttered-closed-loop.yaml"), runs=20)
    c.summary["success_rate"]

Units are SI everywhere (m, m/s, rad, rad/s, kg, N, N m, s); positions and velocities in the
target frame T, quaternions body to T with the scalar first, rates and controls in the body frame.
"""
import math
import numbers
import os

import numpy as np

from . import _core
from ._core import ScenarioError

__version__ = _core.__version__

__all__ = ["Problem", "Result", "RunResult", "Replanner", "ScenarioError", "plan", "simulate_run", "verify",
           "campaign", "Campaign", "__version__"]

_FIELDS = ("name", "start", "goal_position_m", "goal_velocity_mps", "goal_attitude", "goal_angular_velocity_radps",
           "goal_tolerance_position_m", "goal_tolerance_velocity_mps", "goal_tolerance_attitude_rad",
           "goal_tolerance_angular_velocity_radps", "seed", "max_iterations", "max_nodes", "time_budget_s",
           "step_s", "clearance_m", "objective", "dynamics", "mean_motion_radps", "closed_loop_runs")
_READ_ONLY = ("file", "directory", "mass_kg", "obstacle_count", "has_approach", "has_closed_loop",
              "closed_loop_seed")
# Settings that change how the planner searches but not what a plan must satisfy: a problem
# changed only in these still verifies against its original scenario.
_SEARCH_ONLY = {"seed", "max_iterations", "max_nodes", "time_budget_s", "closed_loop_runs"}


def _yaml_text(value, path="(top level)"):
    """A Python value as YAML flow text: mappings, sequences (lists, tuples, NumPy arrays),
    strings, numbers (NaN as .nan, infinities as .inf), booleans and None."""
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, dict):
        items = []
        for k, v in value.items():
            if not isinstance(k, str):
                raise ScenarioError("%s: keys must be strings, got %r" % (path, k))
            sub = k if path == "(top level)" else path + "." + k
            items.append(_quote(k) + ": " + _yaml_text(v, sub))
        return "{" + ", ".join(items) + "}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_yaml_text(v, "%s[%d]" % (path, i)) for i, v in enumerate(value)) + "]"
    if value is None:
        return "null"
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        v = float(value)
        if math.isnan(v):
            return ".nan"
        if math.isinf(v):
            return ".inf" if v > 0 else "-.inf"
        return repr(v)
    if isinstance(value, str):
        return _quote(value)
    raise ScenarioError("%s: cannot be written as YAML: %s" % (path, type(value).__name__))


def _quote(s):
    out = ['"']
    for ch in s:
        if ch in '"\\':
            out.append("\\" + ch)
        elif ord(ch) < 0x20 or ord(ch) == 0x7f:
            out.append("\\x%02x" % ord(ch))
        else:
            out.append(ch)
    out.append('"')
    return "".join(out)


class Problem:
    """One rendezvous problem (spacecraft::Problem plus the scenario's closed_loop block), read by
    the library's YAML reader. Fields are readable and settable, SI units in their names:
    name, start (13,), goal_position_m, goal_velocity_mps, goal_attitude (4,),
    goal_angular_velocity_radps, goal_tolerance_{position_m, velocity_mps, attitude_rad,
    angular_velocity_radps}, seed, max_iterations, max_nodes, time_budget_s, step_s,
    clearance_m, objective, dynamics, mean_motion_radps, closed_loop_runs; read-only: file,
    directory, mass_kg, obstacle_count, has_approach, has_closed_loop, closed_loop_seed.
    A setter checks shapes and finiteness (ValueError naming the field); ranges are checked by
    validate() and by plan() (ScenarioError). Problems pickle (the scenario text and the changes),
    so Dask can ship them."""

    __slots__ = ("_core", "_text", "_file", "_directory", "_source", "_changes")

    def __init__(self, *args, **kwargs):
        raise TypeError("use sbmpo.Problem.from_yaml(path) or sbmpo.Problem.from_dict(d)")

    @classmethod
    def _make(cls, core, text, file, directory, source):
        self = object.__new__(cls)
        object.__setattr__(self, "_core", core)
        object.__setattr__(self, "_text", text)
        object.__setattr__(self, "_file", file)
        object.__setattr__(self, "_directory", directory)
        object.__setattr__(self, "_source", source)
        object.__setattr__(self, "_changes", {})
        return self

    @classmethod
    def from_yaml(cls, path):
        """Read and validate the scenario file at `path` (the CLI's reader, same checks and
        messages). Raises ScenarioError (file, key_path, message)."""
        path = os.fspath(path)
        core = _core.Problem.from_yaml(path)
        try:
            with open(path, "rb") as f:
                text = f.read().decode("utf-8", "surrogateescape")
        except OSError:
            text = None
        return cls._make(core, text, path, core.directory, path)

    @classmethod
    def from_dict(cls, d, name="<dict>", directory="."):
        """Build a problem from a dict with the YAML schema (README, "Scenario format"): the dict
        is written as YAML text and read by the same reader, so the keys, checks and messages are
        the file's. `name` stands for the file in messages; `directory` resolves mesh paths.
        Raises ScenarioError."""
        if not isinstance(d, dict):
            raise ScenarioError("%s: expected a dict with at least start and goal, got %s" % (name, type(d).__name__))
        text = _yaml_text(d) + "\n"
        core = _core.Problem.from_text(text, name, os.fspath(directory))
        return cls._make(core, text, name, os.fspath(directory), dict(d))

    def validate(self):
        """Raise ScenarioError naming the first unusable field (the library's Problem::validate)."""
        self._core.validate()

    def copy(self):
        """An independent copy (changes included)."""
        p = Problem._make(self._core_copy(), self._text, self._file, self._directory, self._source)
        for k, v in self._changes.items():
            setattr(p, k, v)
        return p

    def _core_copy(self):
        if self._text is None:
            return _core.Problem.from_yaml(self._file)
        return _core.Problem.from_text(self._text, self._file, self._directory)

    @property
    def changes(self):
        """The fields set from Python since the scenario was read (name -> value)."""
        return dict(self._changes)

    def __getattr__(self, key):
        if key in _FIELDS or key in _READ_ONLY:
            return getattr(self._core, key)
        raise AttributeError("sbmpo.Problem has no field '%s'" % key)

    def __setattr__(self, key, value):
        if key in _READ_ONLY:
            raise AttributeError("sbmpo.Problem.%s is read-only" % key)
        if key not in _FIELDS:
            raise AttributeError("sbmpo.Problem has no field '%s' (fields: %s)" % (key, ", ".join(_FIELDS)))
        setattr(self._core, key, value)
        self._changes[key] = getattr(self._core, key)

    def __dir__(self):
        return sorted(set(object.__dir__(self)) | set(_FIELDS) | set(_READ_ONLY))

    def __getstate__(self):
        return {"text": self._text, "file": self._file, "directory": self._directory, "source": self._source,
                "changes": self._changes}

    def __setstate__(self, st):
        object.__setattr__(self, "_text", st["text"])
        object.__setattr__(self, "_file", st["file"])
        object.__setattr__(self, "_directory", st["directory"])
        object.__setattr__(self, "_source", st["source"])
        object.__setattr__(self, "_core", self._core_copy())
        object.__setattr__(self, "_changes", {})
        for k, v in st["changes"].items():
            setattr(self, k, v)

    def __repr__(self):
        return "sbmpo.Problem(%r from %r, %d obstacles, %s, %s)" % (
            self.name, self.file, self.obstacle_count, self.objective, self.dynamics)


def _as_problem(problem):
    if isinstance(problem, Problem):
        return problem
    if isinstance(problem, (str, bytes, os.PathLike)):
        return Problem.from_yaml(problem)
    if isinstance(problem, dict):
        return Problem.from_dict(problem)
    raise TypeError("expected an sbmpo.Problem, a scenario path or a dict, got %s" % type(problem).__name__)


class Result:
    """One plan: status, solved, cost (the objective's unit), iterations, nodes, planning_time_s,
    seed, the trajectory t (N,) s, x (N, 13), u (N, 6) (row i's control held over [t_i, t_i+1),
    the last row's zero, as in the CSV), and the CLI's JSON summary (`summary`) with metrics,
    approach_margins and search taken from it."""

    __slots__ = ("_outcome", "_summary", "t", "x", "u")

    def __init__(self, summary, t, x, u):
        """`summary`: the summary dict, or the library's PlanOutcome (the dict is then made when
        first asked for: a plan's cheap fields need no JSON)."""
        if isinstance(summary, dict):
            self._outcome, self._summary = None, summary
        else:
            self._outcome, self._summary = summary, None
        self.t, self.x, self.u = t, x, u

    @property
    def summary(self):
        """The CLI's JSON summary of the plan (sbmpo-plan --summary) as a dict."""
        if self._summary is None:
            self._summary = self._outcome.summary
            self._outcome = None
        return self._summary

    def _field(self, key):
        return getattr(self._outcome, key) if self._outcome is not None else self._summary[key]

    def __getstate__(self):
        return {"summary": self.summary, "t": self.t, "x": self.x, "u": self.u}

    def __setstate__(self, st):
        self._outcome, self._summary = None, st["summary"]
        self.t, self.x, self.u = st["t"], st["x"], st["u"]

    status = property(lambda self: self._field("status"), doc="'solved', 'iteration_limit', 'time_limit', ...")
    solved = property(lambda self: self._field("solved"), doc="True when the plan reaches the goal region.")
    cost = property(lambda self: self._field("cost"), doc="Cost in the objective's unit (s, m or m/s).")
    iterations = property(lambda self: self._field("iterations"), doc="Vertices expanded.")
    nodes = property(lambda self: self._field("nodes"), doc="Vertices stored.")
    seed = property(lambda self: self._field("seed"), doc="The planner seed the plan used.")
    planning_time_s = property(lambda self: self._field("planning_time_s"), doc="Wall clock of plan(), s.")
    position = property(lambda self: self.x[:, 0:3], doc="(N, 3) position, m, target frame.")
    velocity = property(lambda self: self.x[:, 3:6], doc="(N, 3) velocity, m/s, target frame.")
    quaternion = property(lambda self: self.x[:, 6:10], doc="(N, 4) attitude body->T, scalar first.")
    rate = property(lambda self: self.x[:, 10:13], doc="(N, 3) angular velocity, rad/s, body frame.")
    thrust = property(lambda self: self.u[:, 0:3], doc="(N, 3) thrust, N, body frame.")
    torque = property(lambda self: self.u[:, 3:6], doc="(N, 3) torque, N m, body frame.")

    @property
    def metrics(self):
        """path_length_m, duration_s, delta_v_mps and final_error (position_m, velocity_mps,
        attitude_deg, angular_velocity_deg_s), as in the JSON summary."""
        return {k: self.summary[k] for k in ("path_length_m", "duration_s", "delta_v_mps", "final_error")}

    @property
    def approach_margins(self):
        """The worst margin of each docking-approach rule along the path (>= 0 holds; None for a
        rule that is off), or None when the scenario has no approach block."""
        return self.summary.get("approach_margins")

    @property
    def search(self):
        """The search block: first_solution_time_s, cost_lower_bound, improvements, ..."""
        return self.summary["search"]

    @property
    def timings(self):
        """planning_time_s and first_solution_time_s (s; -1: no solution)."""
        return {"planning_time_s": self.summary["planning_time_s"],
                "first_solution_time_s": self.summary["search"]["first_solution_time_s"]}

    def csv_text(self):
        """The trajectory CSV, written by the library's writer (what sbmpo-plan --out writes)."""
        return _core.trajectory_csv(self.t, self.x, self.u)

    def __repr__(self):
        return "sbmpo.Result(%s, cost %.6g, %d waypoints)" % (self.status, self.cost, len(self.t))


def plan(problem, seed=None):
    """Plan `problem` (an sbmpo.Problem, a scenario path or a dict) once, with planner.seed
    overridden by `seed` when given; the GIL is released while planning. Returns a Result
    (solved or not); raises ScenarioError when the problem cannot be planned (start inside an
    obstacle, settings the planner rejects)."""
    p = _as_problem(problem)
    out = _core.plan(p._core, seed)
    a = out.arrays
    return Result(out, a["t"], a["x"], a["u"])


class RunResult:
    """One closed-loop run: the verdict (success, in_goal, collision_free, aborted, ...), the
    run's record as the campaign keeps it (`record`, the runs.csv line in record['row']), and the
    executed truth t (N,), x (N, 13), u (N, 6) applied and u_commanded (N, 6)."""

    __slots__ = ("record", "t", "x", "u", "u_commanded")

    def __init__(self, record):
        self.t = record.pop("t")
        self.x = record.pop("x")
        self.u = record.pop("u_applied")
        self.u_commanded = record.pop("u_commanded")
        self.record = record

    success = property(lambda self: self.record["success"], doc="In the goal, no contact, not aborted.")
    in_goal = property(lambda self: self.record["in_goal"], doc="The true final state is in the goal region.")
    collision_free = property(lambda self: self.record["collision_free"], doc="Every truth check passed.")
    aborted = property(lambda self: self.record["aborted"], doc="Stopped by a library bound.")
    delta_v_mps = property(lambda self: self.record["delta_v_mps"], doc="Delta-v of the applied thrust, m/s.")

    @property
    def verdict(self):
        """'success', 'collision', 'rule_violation', 'aborted' or 'missed_goal'."""
        r = self.record
        if r["success"]:
            return "success"
        if not r["collision_free"]:
            return "rule_violation" if r["rule_violation"] else "collision"
        return "aborted" if r["aborted"] else "missed_goal"

    def __repr__(self):
        return "sbmpo.RunResult(run %d, %s)" % (self.record["index"], self.verdict)


def _nominal(p, seed, nominal):
    if nominal is None:  # as sbmpo-plan --closed-loop makes it (a work budget: no wall clock)
        out = _core.plan(_core.nominal_problem(p._core, seed), None)
        a = out.arrays
        nominal = Result(out, a["t"], a["x"], a["u"])
    if not nominal.solved:
        raise RuntimeError("%s: no nominal plan within the limits (%s): the closed loop needs a plan to fly"
                           % (p.file, nominal.status))
    return nominal


def simulate_run(problem, run_index, nominal=None, open_loop=False, seed=None):
    """Fly run `run_index` of the scenario's closed_loop campaign (its dispersions from the run
    seed, replanning every replan_every_s unless open_loop), as sbmpo-plan --closed-loop --run N
    does. `nominal`: the nominal Result (planned here when None); `seed` overrides the campaign's
    and the planner's seed (the CLI's --seed). Returns a RunResult."""
    p = _as_problem(problem)
    nominal = _nominal(p, seed, nominal)
    rec = _core.fly_runs(p._core, nominal.t, nominal.x, nominal.u, [int(run_index)], bool(open_loop), seed, True)[0]
    return RunResult(rec)


class Replanner:
    """The library's receding-horizon replanner (spacecraft/replanner.hpp) over one problem, for a
    closed loop written in Python:

        rp = sbmpo.Replanner(problem)
        rp.plan(problem.start)                     # or rp.adopt(nominal_result)
        u, active = rp.control_at(t)               # the control to hold at t (plan clock)
        out = rp.replan(x_estimate, t, budget_s=0.05)   # warm-started from the plan being flown

    plan() and replan() return a dict: status, solved, adopted (the new plan replaced the one
    being flown), cost, iterations, planning_time_s and the new plan's t, x, u arrays (a replan
    that finds nothing keeps the old plan: adopted False). The GIL is released while planning."""

    __slots__ = ("_core",)

    def __init__(self, problem):
        self._core = _core.Replanner(_as_problem(problem)._core)

    def plan(self, start):
        """Plan from `start` (13,) and adopt the plan."""
        return self._core.plan(start)

    def adopt(self, result):
        """Adopt `result` (a Result, or anything with t, x, u) as the plan being flown; False when it
        is longer than the replanner's capacity (nothing adopted)."""
        return self._core.adopt(result.t, result.x, result.u)

    def replan(self, x_now, t_now_s, budget_s=0.0):
        """Replan from `x_now` (13,) reached at `t_now_s` on the plan clock, within `budget_s` of wall
        clock (<= 0: the problem's planner.time_budget_s)."""
        return self._core.replan(x_now, float(t_now_s), float(budget_s))

    def control_at(self, t_s):
        """(u (6,), active): the control the adopted plan holds at t_s (thrust N, torque N m, body
        frame); zeros and False after the plan's end."""
        return self._core.control_at(float(t_s))

    end_time_s = property(lambda self: self._core.end_time_s, doc="When the adopted plan ends (plan clock), s.")
    plan_time_offset_s = property(lambda self: self._core.plan_time_offset_s,
                                  doc="The plan clock's time at which the adopted plan's own times start, s.")
    solved = property(lambda self: self._core.solved, doc="The adopted plan reaches the goal.")
    adopted = property(lambda self: self._core.adopted, doc="The adopted plan: dict of t, x, u arrays.")


def _verifier():
    import importlib
    import sys
    where = os.environ.get("SBMPO_VERIFY_DIR") or os.path.join(_core.SOURCE_DIR, "scripts", "verify")
    if where not in sys.path:
        sys.path.insert(0, where)
    try:
        return importlib.import_module("sbmpo_verifier")
    except ImportError as e:
        raise ImportError("sbmpo.verify needs the independent verifier (scripts/verify/sbmpo_verifier); not found "
                          "in %s (set SBMPO_VERIFY_DIR): %s" % (where, e))


def verify(problem, result, **options):
    """Check a plan with the independent verifier (scripts/verify, sbmpo_verifier: it shares no
    code with the planner): replay of the dynamics, limits, obstacles, approach rules, goal.
    `problem`: a scenario path, a dict, or an sbmpo.Problem (changed from Python only in search
    settings: the verifier reads the scenario as written). `result`: a Result (or anything with
    t, x, u). `options`: the verifier's (substeps_per_second, ...). Returns its report dict;
    report['verified'] is True when every check passed."""
    v = _verifier()
    base_dir = options.pop("base_dir", None)
    if isinstance(problem, Problem):
        changed = set(problem.changes) - _SEARCH_ONLY
        if changed:
            raise ValueError("sbmpo.verify: the problem was changed from Python (%s) and the verifier reads the "
                             "scenario as written; verify a scenario file or dict with those values instead"
                             % ", ".join(sorted(changed)))
        scenario = problem._source
        if base_dir is None:
            base_dir = problem.directory
    else:
        scenario = os.fspath(problem) if isinstance(problem, os.PathLike) else problem
    t, x, u = np.asarray(result.t), np.asarray(result.x), np.asarray(result.u)
    if t.ndim != 1 or x.shape != (len(t), 13) or u.shape != (len(t), 6):
        raise ValueError("sbmpo.verify: expected t (N,), x (N, 13), u (N, 6), got %s, %s, %s"
                         % (t.shape, x.shape, u.shape))
    rows = np.column_stack([t, x, u])
    if base_dir is not None:
        options["base_dir"] = base_dir
    return v.verify(scenario, rows, **options)


from ._campaign import Campaign, campaign  # noqa: E402  (uses the names above)
