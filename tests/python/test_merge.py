"""sbmpo-plan merge: --shard K/N outputs merged into one campaign equal to the unsharded one (to
the rows' 10 significant digits; counts exactly), and the refusals (mixed campaigns, a shard
twice, missing runs, an edited file, an output that is an input)."""
import json
import os
import shutil

import pytest

from conftest import data

CL6 = data("cl6.yaml")
# Measured (wall clock) or not recomputable from the rows (merge.cpp's file comment).
NOT_COMPARED = {"wall_time_s", "jobs", "nominal_plan_latency_s", "replan_latency_s", "initial_plan_latency_s",
                "replan_expansions",
                "replan_cycle_cpu_s", "cycle_cpu_s", "runs_csv_fnv1a64", "merged_from", "merge_notes", "scenario"}


def close(a, b):
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(close(a[k], b[k]) for k in a)
    if isinstance(a, float) or isinstance(b, float):
        return a == pytest.approx(b, rel=1e-9, abs=1e-12)
    return a == b


def no_latency(path):
    """runs.csv's cells without the clock's columns (chosen by the header's names)."""
    lines = open(path).read().splitlines()
    names = lines[0].split(",")
    clock = {"replan_latency_median_s", "replan_latency_max_s", "initial_plan_latency_s"}
    return [[c for n, c in zip(names, line.split(",")) if n not in clock] for line in lines]


@pytest.fixture(scope="module")
def shards(tmp_path_factory):
    exe = os.environ.get("SBMPO_PLAN")
    if not exe:
        pytest.skip("SBMPO_PLAN not set")
    import subprocess
    root = tmp_path_factory.mktemp("merge")

    def run(*args):
        return subprocess.run([exe, *map(str, args)], capture_output=True, text=True, timeout=120)
    # Each CLI campaign also draws its plot (a matplotlib process): as few campaigns as will do.
    for name, args in (("all", ["--seed", "5"]), ("s0", ["--seed", "5", "--shard", "0/2"]),
                       ("s1", ["--seed", "5", "--shard", "1/2"]),
                       ("other", ["--seed", "9", "--shard", "5/6"])):  # another seed, one run
        res = run(CL6, "--closed-loop", "--out", root / name, "--quiet", *args)
        assert res.returncode in (0, 1), res.stderr
    return root, run


def test_merge_equals_unsharded(shards):
    root, run = shards
    res = run("merge", root / "s0", root / "s1", "--out", root / "merged")
    assert res.returncode in (0, 1), res.stderr
    whole = json.loads((root / "all" / "cl6.closed_loop.json").read_text())
    merged = json.loads((root / "merged" / "cl6.closed_loop.json").read_text())
    assert list(merged)[:len(whole)] == list(whole)  # the same keys, in the same order
    for k in whole:
        if k not in NOT_COMPARED:
            assert close(merged[k], whole[k]), k
    # Per-replan figures: the shards' largest survives, the median / p99 of all replans do not.
    assert merged["replan_latency_s"]["max"] > 0 and merged["replan_latency_s"]["median"] is None
    assert merged["replan_expansions"]["max"] == whole["replan_expansions"]["max"]  # work, not time: exact
    assert merged["merged_from"] == [str(root / "s0"), str(root / "s1")]
    assert no_latency(root / "merged" / "cl6.runs.csv") == no_latency(root / "all" / "cl6.runs.csv")
    for f in sorted(os.listdir(root / "all" / "cl6")):
        assert (root / "merged" / "cl6" / f).read_bytes() == (root / "all" / "cl6" / f).read_bytes()


def test_merge_refusals(shards, tmp_path):
    root, run = shards
    res = run("merge", root / "s0", root / "s1", root / "other", "--out", tmp_path / "a")
    assert res.returncode == 2 and "another campaign" in res.stderr and "seed" in res.stderr
    assert not (tmp_path / "a").exists()
    res = run("merge", root / "s0", root / "s0", "--out", tmp_path / "b")
    assert res.returncode == 2 and "give each shard once" in res.stderr
    res = run("merge", root / "s0", "--out", tmp_path / "c")
    assert res.returncode == 2 and "3 of the campaign's 6 runs are missing (run 1 first)" in res.stderr
    res = run("merge", root / "s0", "--partial", "--out", tmp_path / "c")
    assert res.returncode in (0, 1) and json.loads((tmp_path / "c" / "cl6.closed_loop.json").read_text())["runs"] == 3
    before = (root / "s0" / "cl6.closed_loop.json").read_bytes()
    res = run("merge", root / "s0", root / "s1", "--out", root / "s0")
    assert res.returncode == 2 and "would overwrite the shard file" in res.stderr, res.stderr
    assert (root / "s0" / "cl6.closed_loop.json").read_bytes() == before
    edited = tmp_path / "edited"
    shutil.copytree(root / "s1", edited)
    with open(edited / "cl6" / "run-001.csv", "a") as f:
        f.write("0\n")
    res = run("merge", root / "s0", edited, "--out", tmp_path / "d")
    assert res.returncode == 2 and "run-001.csv: its FNV-1a digest" in res.stderr
    res = run("merge", tmp_path, "--out", tmp_path / "e")
    assert res.returncode == 2 and "holds no NAME.closed_loop.json" in res.stderr
    res = run("merge", "--out", tmp_path / "e")
    assert res.returncode == 2 and "no shard folder" in res.stderr
