"""sbmpo.campaign (this file, sbmpo/_campaign.py): closed-loop Monte Carlo campaigns, on this machine or on Dask distributed.

    c = sbmpo.campaign(problem, runs=1000)                        # local threads
    c = sbmpo.campaign(problem, runs=1000, client=Client(addr))   # a Dask cluster
    c.summary["success_rate"], c.summary["delta_v_mps"]["p95"]

The runs are mapped to workers in chunks; each chunk returns its runs' records as they finish
(streamed back), and the records are reduced by the library's own summary code into the same
statistics as sbmpo-plan's NAME.closed_loop.json. A run depends only on its seed, so the
statistics do not depend on the chunking, the workers or their number (latencies, measured in
wall time, and anything a wall-clock replan budget cuts short excepted, as for the CLI).

Command line (the CLI's NAME.closed_loop.json and NAME.runs.csv):

    python3 -m sbmpo.campaign SCENARIO.yaml --out DIR [--scheduler tcp://HOST:PORT] [--workers N]
                              [--runs N] [--seed S] [--chunk K] [--open-loop]

Without --scheduler it starts a LocalCluster of --workers processes (default: the cores).
"""
import argparse
import concurrent.futures
import json
import os
import sys
import tempfile
import time

import sbmpo
from . import _core

__all__ = ["campaign", "Campaign", "main"]


class Campaign:
    """A finished campaign: `summary` (the campaign JSON as a dict, the CLI's keys), `records`
    (one dict per run, in run order), `nominal` (the nominal Result)."""

    __slots__ = ("summary", "records", "nominal", "problem")

    def __init__(self, summary, records, nominal, problem):
        self.summary, self.records, self.nominal, self.problem = summary, records, nominal, problem

    def runs_csv_text(self):
        """NAME.runs.csv as sbmpo-plan writes it (header, then one row per run in run order)."""
        return _core.RUNS_CSV_HEADER + "".join(r["row"] for r in self.records)

    def __repr__(self):
        s = self.summary
        return "sbmpo.Campaign(%s: %d/%d runs succeeded)" % (s["name"], s["successes"], s["runs"])


def _fly_chunk(problem, nominal_arrays, indices, open_loop, seed):
    """One chunk of runs (a Dask task): records without trajectories."""
    t, x, u = nominal_arrays
    return _core.fly_runs(problem._core, t, x, u, list(indices), open_loop, seed, False)


def _chunks(indices, size):
    return [indices[i:i + size] for i in range(0, len(indices), size)]


def campaign(problem, runs=None, client=None, chunk=None, seed=None, open_loop=False, jobs=None,
             shard=None, on_record=None):
    """Run the scenario's closed_loop campaign and reduce it into the CLI's statistics.

    problem: an sbmpo.Problem (or a path / dict) with a closed_loop block. runs: override
    closed_loop.runs. client: None (local threads, `jobs` of them, default the cores) or a
    dask.distributed.Client. chunk: runs per task (default: about four tasks per worker).
    seed: the campaign's and the planner's seed (the CLI's --seed). open_loop: fly the nominal
    plan without replanning. shard: (K, N) to take runs K, K+N, ... (the CLI's --shard K/N).
    on_record: called with each run's record as its chunk comes back (streaming).
    Returns a Campaign."""
    p = sbmpo._as_problem(problem).copy()
    if not p.has_closed_loop:
        raise sbmpo.ScenarioError("%s: closed_loop: missing: a campaign needs a closed_loop block in the scenario "
                                  "(runs, seed, replan_every_s, dispersions)" % p.file)
    if runs is not None:
        p.closed_loop_runs = int(runs)
    start = time.monotonic()
    nominal = sbmpo._nominal(p, seed, None)
    k, n = (0, 1) if shard is None else (int(shard[0]), int(shard[1]))
    if not (n >= 1 and 0 <= k < n):
        raise ValueError("shard expects (K, N) with 0 <= K < N, got %r" % (shard,))
    indices = list(range(k, p.closed_loop_runs, n))
    if not indices:
        raise ValueError("shard %d/%d holds no run of the %d" % (k, n, p.closed_loop_runs))
    if client is None:
        workers = int(jobs) if jobs else (os.cpu_count() or 1)
    else:
        workers = max(1, len(client.scheduler_info().get("workers", {})))
    size = int(chunk) if chunk else max(1, -(-len(indices) // (4 * workers)))
    if size < 1:
        raise ValueError("chunk must be >= 1, got %r" % chunk)
    arrays = (nominal.t, nominal.x, nominal.u)
    records = []

    def take(recs):
        for r in recs:
            records.append(r)
            if on_record is not None:
                on_record(r)

    if client is None:
        with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as pool:
            futures = [pool.submit(_fly_chunk, p, arrays, c, bool(open_loop), seed) for c in _chunks(indices, size)]
            for f in concurrent.futures.as_completed(futures):
                take(f.result())
    else:
        from dask.distributed import as_completed
        shared = client.scatter([p, arrays], broadcast=True)
        futures = [client.submit(_fly_chunk, shared[0], shared[1], c, bool(open_loop), seed, pure=False)
                   for c in _chunks(indices, size)]
        for f in as_completed(futures):
            take(f.result())
    records.sort(key=lambda r: r["index"])
    wall = time.monotonic() - start
    summary = _core.summarize(p._core, records, bool(open_loop), seed, nominal.metrics["delta_v_mps"],
                              nominal.planning_time_s, wall, workers, -1, k, n)
    return Campaign(summary, records, nominal, p)


def _write_atomic(path, text):
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".sbmpo-", dir=d)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _stem(name):
    s = "".join(c if (c.isascii() and (c.isalnum() or c in "._-")) else "_" for c in name)[:100]
    return "scenario" + s if (not s or s[0] == ".") else s


def main(argv=None):
    """python3 -m sbmpo.campaign: see the module's docstring. Exit 0 all runs succeeded, 1 some
    failed, 2 invalid input or usage."""
    ap = argparse.ArgumentParser(prog="python3 -m sbmpo.campaign", description=__doc__.split("\n")[0])
    ap.add_argument("scenario")
    ap.add_argument("--out", required=True, help="folder: NAME.closed_loop.json, NAME.runs.csv")
    ap.add_argument("--scheduler", help="tcp://HOST:PORT of a Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=None, help="LocalCluster workers (default: the cores)")
    ap.add_argument("--runs", type=int, default=None)
    ap.add_argument("--seed", type=int, default=None)
    ap.add_argument("--chunk", type=int, default=None)
    ap.add_argument("--open-loop", action="store_true")
    a = ap.parse_args(argv)
    try:
        problem = sbmpo.Problem.from_yaml(a.scenario)
        if not os.path.isdir(a.out):
            os.makedirs(a.out)
        from dask.distributed import Client, LocalCluster
        if a.scheduler:
            client, cluster = Client(a.scheduler), None
        else:
            cluster = LocalCluster(n_workers=a.workers or os.cpu_count() or 1, threads_per_worker=1,
                                   processes=True, dashboard_address=None)
            client = Client(cluster)
        try:
            # The package's function (not this __main__ copy): the workers import its task by name.
            c = sbmpo.campaign(problem, runs=a.runs, client=client, chunk=a.chunk, seed=a.seed, open_loop=a.open_loop)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    except (sbmpo.ScenarioError, ValueError, RuntimeError, OSError) as e:
        print("python3 -m sbmpo.campaign: %s" % e, file=sys.stderr)
        return 2
    base = os.path.join(a.out, _stem(problem.name))
    _write_atomic(base + ".runs.csv", c.runs_csv_text())
    _write_atomic(base + ".closed_loop.json", json.dumps(c.summary, indent=2) + "\n")
    s = c.summary
    print("%s: %d/%d runs succeeded; outputs in %s" % (s["name"], s["successes"], s["runs"], a.out))
    return 0 if s["successes"] == s["runs"] else 1
