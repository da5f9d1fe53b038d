"""python3 -m sbmpo.campaign (a 2-worker LocalCluster) writes the CLI's NAME.runs.csv and
NAME.closed_loop.json for the same scenario and seed (open loop here: the closed-loop equality of
Dask and local campaigns is test_dask.py's)."""
import pytest

from conftest import data

distributed = pytest.importorskip("distributed")


def test_module_command_writes_the_cli_files(tmp_path):
    import json
    import os
    import subprocess
    import sys
    exe = os.environ.get("SBMPO_PLAN")
    if not exe:
        pytest.skip("SBMPO_PLAN not set")
    res = subprocess.run([sys.executable, "-m", "sbmpo.campaign", data("cl6.yaml"), "--out", str(tmp_path / "py"),
                          "--workers", "2", "--seed", "7", "--chunk", "2", "--open-loop"], capture_output=True, text=True, timeout=120)
    assert res.returncode in (0, 1), res.stderr
    res = subprocess.run([exe, data("cl6.yaml"), "--closed-loop", "--out", str(tmp_path / "cli"), "--quiet", "--seed",
                          "7", "--open-loop"], capture_output=True, text=True, timeout=120)
    assert res.returncode in (0, 1), res.stderr

    def rows(d):
        return [r.split(",")[:15] + r.split(",")[18:] for r in (tmp_path / d / "cl6.runs.csv").read_text().splitlines()]
    assert rows("py") == rows("cli")
    a = json.loads((tmp_path / "py" / "cl6.closed_loop.json").read_text())
    b = json.loads((tmp_path / "cli" / "cl6.closed_loop.json").read_text())
    assert list(a) == list(b)
    for k in ("successes", "delta_v_mps", "final_error", "dispersions", "seed", "planner_seed", "campaign_runs"):
        assert a[k] == b[k], k
    res = subprocess.run([sys.executable, "-m", "sbmpo.campaign", "/nonexistent.yaml", "--out", str(tmp_path / "x")],
                         capture_output=True, text=True, timeout=60)
    assert res.returncode == 2 and "cannot open scenario file" in res.stderr
    assert "RuntimeWarning" not in res.stderr
