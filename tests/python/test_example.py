"""examples/python/plan_and_plot.py runs: three verified plans and two PNG files."""
import os
import subprocess
import sys

from conftest import SOURCE_DIR


def test_plan_and_plot(tmp_path):
    script = os.path.join(SOURCE_DIR, "examples", "python", "plan_and_plot.py")
    res = subprocess.run([sys.executable, script, str(tmp_path)], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    lines = [line for line in res.stdout.splitlines() if "verified" in line]
    assert len(lines) == 3 and all(line.endswith("verified True") for line in lines), res.stdout
    for name in ("paths.png", "profiles.png"):
        with open(tmp_path / name, "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n"
