"""sbmpo.Replanner: plan, adopt, control_at, replan from a state along the plan."""
import numpy as np
import pytest

import sbmpo
from conftest import scenario


def test_replanner_flies_a_plan():
    p = sbmpo.Problem.from_yaml(scenario("paper-cluttered.yaml"))
    rp = sbmpo.Replanner(p)
    first = rp.plan(p.start)
    assert first["solved"] and first["adopted"] and rp.solved
    assert first["x"].shape == (len(first["t"]), 13)
    nominal = sbmpo.plan(p)
    assert np.array_equal(first["x"], nominal.x)  # the same planner step as sbmpo.plan
    assert rp.adopt(nominal) and rp.end_time_s == pytest.approx(nominal.t[-1])
    u, active = rp.control_at(nominal.t[2] + 1e-3)
    assert active and np.array_equal(u, nominal.u[2])
    u, active = rp.control_at(nominal.t[-1] + 1.0)
    assert not active and np.all(u == 0)
    k = len(nominal.t) // 2
    out = rp.replan(nominal.x[k], nominal.t[k], budget_s=2.0)
    assert out["solved"] and out["adopted"]
    assert np.allclose(out["x"][0], nominal.x[k]) and out["t"][0] == 0.0
    assert rp.plan_time_offset_s == pytest.approx(nominal.t[k])
    assert out["t"][-1] <= nominal.t[-1] - nominal.t[k] + 1e-6  # warm-started: no worse than the rest
    with pytest.raises(ValueError, match=r"x_now: expected shape \(13,\)"):
        rp.replan(np.zeros(12), 0.0)
