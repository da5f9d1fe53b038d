"""sbmpo.simulate_run and sbmpo.campaign against sbmpo-plan --closed-loop (same scenario, same
seed): the same runs, bit for bit (run-file digests), and the same statistics."""
import json
import os

import numpy as np
import pytest

import sbmpo
from conftest import data, scenario

CL6 = data("cl6.yaml")
# Wall-clock measurements: they differ between any two campaigns, the CLI's included.
MEASURED = {"wall_time_s", "jobs", "nominal_plan_latency_s", "replan_latency_s", "initial_plan_latency_s",
            "replan_cycle_cpu_s", "cycle_cpu_s", "runs_csv_fnv1a64", "scenario"}
ROW_MEASURED = {"replan_latency_median_s", "replan_latency_max_s", "initial_plan_latency_s"}


def rows_without_latency(text):
    lines = text.strip().split("\n")
    head = lines[0].split(",")
    keep = [i for i, h in enumerate(head) if h not in ROW_MEASURED]
    return [[line.split(",")[i] for i in keep] for line in lines]


def stable(summary):
    return {k: v for k, v in summary.items() if k not in MEASURED}


@pytest.fixture(scope="module")
def cli_campaign(tmp_path_factory):
    exe = os.environ.get("SBMPO_PLAN")
    if not exe:
        pytest.skip("SBMPO_PLAN not set")
    import subprocess
    out = tmp_path_factory.mktemp("cl6")
    res = subprocess.run([exe, CL6, "--closed-loop", "--out", str(out), "--quiet", "--seed", "7"],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode in (0, 1), res.stderr
    return out


def test_simulate_run_matches_the_cli_run(cli_campaign):
    p = sbmpo.Problem.from_yaml(CL6)
    run = sbmpo.simulate_run(p, 2, seed=7)
    n = len(run.t)
    assert run.x.shape == (n, 13) and run.u.shape == (n, 6) and run.u_commanded.shape == (n, 6)
    assert run.verdict in ("success", "collision", "rule_violation", "aborted", "missed_goal")
    assert run.success == (run.verdict == "success")
    cli_rows = rows_without_latency((cli_campaign / "cl6.runs.csv").read_text())
    mine = rows_without_latency(sbmpo._core.RUNS_CSV_HEADER + run.record["row"])
    assert mine[1] == cli_rows[3]  # header, runs 0, 1, 2: the run-file digest column included
    cli_run = np.loadtxt(cli_campaign / "cl6" / "run-002.csv", delimiter=",", skiprows=1, usecols=range(26))
    assert np.array_equal(cli_run[:, 0], run.t) and np.array_equal(cli_run[:, 1:14], run.x)
    assert np.array_equal(cli_run[:, 14:20], run.u) and np.array_equal(cli_run[:, 20:26], run.u_commanded)


def test_local_campaign_equals_the_cli(cli_campaign):
    p = sbmpo.Problem.from_yaml(CL6)
    streamed = []
    c = sbmpo.campaign(p, client=None, jobs=2, chunk=2, seed=7, on_record=streamed.append)
    cli = json.loads((cli_campaign / "cl6.closed_loop.json").read_text())
    assert stable(c.summary) == stable(cli)
    assert c.summary["runs"] == 6 and len(streamed) == 6
    assert c.summary["replan_latency_s"]["max"] > 0
    assert rows_without_latency(c.runs_csv_text()) == rows_without_latency((cli_campaign / "cl6.runs.csv").read_text())


def test_campaign_runs_override_and_shards():
    p = sbmpo.Problem.from_yaml(CL6)
    whole = sbmpo.campaign(p, runs=4, jobs=1, open_loop=True)
    assert whole.summary["runs"] == whole.summary["campaign_runs"] == 4 and whole.summary["mode"] == "open_loop"
    assert p.closed_loop_runs == 6  # campaign() works on a copy
    half = sbmpo.campaign(p, runs=4, jobs=1, open_loop=True, shard=(1, 2))
    assert [r["index"] for r in half.records] == [1, 3] and half.summary["shard"] == "1/2"
    assert [r["row"] for r in half.records] == [whole.records[1]["row"], whole.records[3]["row"]]


def test_closed_loop_errors():
    with pytest.raises(sbmpo.ScenarioError, match="closed_loop: missing"):
        sbmpo.campaign(scenario("paper-cluttered.yaml"))
    with pytest.raises(ValueError, match="beyond the campaign's 6 runs"):
        sbmpo.simulate_run(CL6, 6)
    p = sbmpo.Problem.from_yaml(CL6)
    with pytest.raises(sbmpo.ScenarioError, match="closed_loop.runs"):
        p.closed_loop_runs = 0
    with pytest.raises(ValueError, match="shard"):
        sbmpo.campaign(p, shard=(2, 2))
    nominal = sbmpo.plan(p)
    with pytest.raises(ValueError, match=r"x must have shape \(N, 13\)"):
        sbmpo._core.fly_runs(p._core, nominal.t, nominal.x[:, :12], nominal.u, [0])
