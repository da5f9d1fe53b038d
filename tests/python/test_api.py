"""sbmpo's Problem / plan / Result API: fields, shapes and dtypes, errors, the CLI's CSV to the
last bit, the verifier in one line."""
import os
import pickle

import numpy as np
import pytest

import sbmpo
from conftest import scenario

MINIMAL = {"start": {"position": [-20.0, 10.0, 5.0]}, "goal": {"position": [0.0, 0.0, 0.0]}}


def test_plan_paper_b_shapes_and_dtypes():
    p = sbmpo.Problem.from_yaml(scenario("paper-cluttered.yaml"))
    r = sbmpo.plan(p)
    assert r.status == "solved" and r.solved
    n = len(r.t)
    assert n >= 2
    assert r.t.shape == (n,) and r.x.shape == (n, 13) and r.u.shape == (n, 6)
    assert r.t.dtype == np.float64 and r.x.dtype == np.float64 and r.u.dtype == np.float64
    assert np.array_equal(r.position, r.x[:, 0:3]) and np.array_equal(r.velocity, r.x[:, 3:6])
    assert np.array_equal(r.quaternion, r.x[:, 6:10]) and np.array_equal(r.rate, r.x[:, 10:13])
    assert np.array_equal(r.thrust, r.u[:, :3]) and np.array_equal(r.torque, r.u[:, 3:])
    assert np.all(r.u[-1] == 0.0)
    assert np.allclose(np.linalg.norm(r.quaternion, axis=1), 1.0)
    assert np.all(np.diff(r.t) > 0)
    assert r.cost == pytest.approx(r.t[-1] - r.t[0])  # min_time
    assert r.metrics["duration_s"] == pytest.approx(r.t[-1])
    assert r.metrics["final_error"]["position_m"] <= p.goal_tolerance_position_m
    assert r.search["first_solution_time_s"] >= 0 and r.timings["planning_time_s"] > 0
    assert r.approach_margins is None
    q = pickle.loads(pickle.dumps(r))  # Results travel (Dask): the summary and the arrays
    assert q.summary == r.summary and np.array_equal(q.x, r.x) and q.status == r.status and q.cost == r.cost


def test_csv_equals_cli_to_the_last_bit(cli, tmp_path):
    path = scenario("paper-cluttered.yaml")
    out = tmp_path / "b.csv"
    summary = tmp_path / "b.json"
    res = cli(path, "--out", str(out), "--summary", str(summary), "--quiet", "--seed", "5")
    assert res.returncode == 0, res.stderr
    r = sbmpo.plan(path, seed=5)
    assert r.csv_text() == out.read_text()
    import json
    js = json.loads(summary.read_text())
    for k in ("status", "cost", "iterations", "nodes", "delta_v_mps", "path_length_m", "final_error", "seed"):
        assert r.summary[k] == js[k], k


def test_seed_is_used_and_plans_are_deterministic():
    p = sbmpo.Problem.from_yaml(scenario("paper-cluttered.yaml"))
    a, b, c = sbmpo.plan(p, seed=1), sbmpo.plan(p, seed=1), sbmpo.plan(p, seed=2)
    assert np.array_equal(a.x, b.x) and a.seed == 1 and c.seed == 2
    p.seed = 2
    d = sbmpo.plan(p)
    assert d.seed == 2 and np.array_equal(d.x, c.x) and d.iterations == c.iterations


def test_fields_read_and_set():
    p = sbmpo.Problem.from_dict(MINIMAL, name="mini")
    assert p.name == "mini" and p.file == "mini"
    assert np.array_equal(p.start[:3], [-20.0, 10.0, 5.0]) and p.start.shape == (13,)
    p.goal_position_m = [1.0, 2.0, 3.0]
    assert np.array_equal(p.goal_position_m, [1.0, 2.0, 3.0])
    p.max_iterations = 123
    p.time_budget_s = 2.5
    p.objective = "min_distance"
    p.goal_tolerance_position_m = 0.5
    assert (p.max_iterations, p.time_budget_s, p.objective, p.goal_tolerance_position_m) == (123, 2.5, "min_distance", 0.5)
    assert p.dynamics == "free_space"
    assert set(p.changes) == {"goal_position_m", "max_iterations", "time_budget_s", "objective",
                              "goal_tolerance_position_m"}
    q = pickle.loads(pickle.dumps(p))
    for k in ("name", "max_iterations", "objective", "goal_tolerance_position_m"):
        assert getattr(q, k) == getattr(p, k)
    assert np.array_equal(q.goal_position_m, p.goal_position_m)
    r = sbmpo.plan(q)
    assert r.solved and np.allclose(r.position[-1], [1.0, 2.0, 3.0], atol=0.5)


def test_from_dict_equals_from_yaml():
    a = sbmpo.plan(sbmpo.Problem.from_yaml(scenario("minimal.yaml")))
    b = sbmpo.plan(MINIMAL)
    assert np.array_equal(a.x, b.x) and np.array_equal(a.u, b.u)


def test_bad_key_same_message_as_yaml(tmp_path):
    bad = {"start": {"position": [-20.0, 10.0, 5.0]}, "goal": {"position": [0, 0, 0]}, "planner": {"sed": 3}}
    with pytest.raises(sbmpo.ScenarioError) as d:
        sbmpo.Problem.from_dict(bad, name="s.yaml")
    f = tmp_path / "s.yaml"
    f.write_text("start:\n  position: [-20.0, 10.0, 5.0]\ngoal:\n  position: [0, 0, 0]\nplanner:\n  sed: 3\n")
    with pytest.raises(sbmpo.ScenarioError) as y:
        sbmpo.Problem.from_yaml(str(f))
    assert d.value.key_path == y.value.key_path == "planner.sed"
    assert d.value.message == y.value.message and "seed" in d.value.message
    assert str(y.value).startswith(str(f) + ": planner.sed: ")
    assert isinstance(d.value, ValueError)


def test_errors():
    with pytest.raises(sbmpo.ScenarioError, match="cannot open scenario file") as e:
        sbmpo.Problem.from_yaml("/nonexistent/x.yaml")
    assert e.value.file == "/nonexistent/x.yaml"
    with pytest.raises(sbmpo.ScenarioError) as e:
        sbmpo.Problem.from_dict({"start": {"position": [1, 2]}, "goal": {"position": [0, 0, 0]}})
    assert e.value.key_path.startswith("start.position")
    with pytest.raises(sbmpo.ScenarioError) as e:
        sbmpo.Problem.from_dict({"start": {"position": [float("nan"), 0, 0]}, "goal": {"position": [0, 0, 0]}})
    assert e.value.key_path.startswith("start.position")
    with pytest.raises(sbmpo.ScenarioError):
        sbmpo.Problem.from_dict([1, 2])
    p = sbmpo.Problem.from_dict(MINIMAL)
    with pytest.raises(ValueError, match=r"start: expected shape \(13,\), got \(12,\)"):
        p.start = np.zeros(12)
    with pytest.raises(ValueError, match=r"goal.position: expected shape \(3,\), got \(3, 1\)"):
        p.goal_position_m = np.zeros((3, 1))
    with pytest.raises(ValueError, match="must be finite"):
        p.goal_velocity_mps = [0.0, float("inf"), 0.0]
    with pytest.raises(ValueError, match="planner.objective"):
        p.objective = "min_cost"
    with pytest.raises(ValueError, match="planner.seed: must be >= 0"):
        p.seed = -1
    with pytest.raises(AttributeError, match="no field 'sede'"):
        p.sede = 1
    with pytest.raises(AttributeError, match="read-only"):
        p.file = "x"
    p.step_s = -1.0
    with pytest.raises(sbmpo.ScenarioError, match="planner.step_s") as e:
        p.validate()
    assert e.value.key_path == "planner.step_s"
    with pytest.raises(sbmpo.ScenarioError, match="planner.step_s"):
        sbmpo.plan(p)


def test_start_inside_obstacle_is_a_scenario_error():
    d = dict(MINIMAL, obstacles=[{"sphere": {"center": [-20.0, 10.0, 5.0], "radius": 2.0}}])
    with pytest.raises(sbmpo.ScenarioError) as e:
        sbmpo.plan(d)
    assert e.value.key_path == "start.position" and "inside obstacle obstacles[0].sphere" in e.value.message


def test_unsolved_is_a_result():
    p = sbmpo.Problem.from_yaml(scenario("paper-cluttered.yaml"))
    p.max_iterations = 3
    p.time_budget_s = 0.0
    r = sbmpo.plan(p)
    assert not r.solved and r.status == "iteration_limit" and r.x.shape[1] == 13


def test_verify_in_one_line():
    p = sbmpo.Problem.from_yaml(scenario("paper-cluttered.yaml"))
    r = sbmpo.plan(p)
    assert sbmpo.verify(p, r)["verified"] is True
    assert sbmpo.verify(scenario("paper-cluttered.yaml"), r)["verified"] is True
    # A corrupted plan is caught by the verifier (it replays the controls).
    r.u[3, 0] += 0.5 * np.max(np.abs(r.u[:, 0])) + 0.1
    assert sbmpo.verify(p, r)["verified"] is False
    q = sbmpo.Problem.from_dict(MINIMAL)
    q.goal_position_m = [1.0, 0.0, 0.0]
    with pytest.raises(ValueError, match="goal_position_m"):
        sbmpo.verify(q, sbmpo.plan(q))


def test_docking_approach_margins():
    path = scenario("paper-uncluttered-docking.yaml")
    p = sbmpo.Problem.from_yaml(path)
    r = sbmpo.plan(p)
    if p.has_approach:
        assert set(r.approach_margins) >= {"cone_angle_deg", "closing_speed_mps"}
    assert sbmpo.verify(p, r)["verified"] is (True if r.solved else False)
    assert os.path.exists(path)
