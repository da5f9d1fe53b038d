"""Shared fixtures of the sbmpo Python tests: the source tree, the CLI, scenario paths."""
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get("SBMPO_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
SCENARIOS = os.path.join(SOURCE_DIR, "examples", "scenarios")
DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")


def scenario(name):
    return os.path.join(SCENARIOS, name)


def data(name):
    return os.path.join(DATA, name)


@pytest.fixture
def cli():
    """Run sbmpo-plan (the build's, from SBMPO_PLAN) and return the CompletedProcess."""
    exe = os.environ.get("SBMPO_PLAN")
    if not exe or not os.path.exists(exe):
        pytest.skip("SBMPO_PLAN (the sbmpo-plan executable) not set")

    def run(*args):
        return subprocess.run([exe, *args], capture_output=True, text=True, timeout=120)
    return run
