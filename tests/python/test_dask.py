"""sbmpo.campaign on a 2-worker dask.distributed LocalCluster: the same statistics and rows as the
local campaign."""
import pytest

import sbmpo
from conftest import data

distributed = pytest.importorskip("distributed")


# runs.csv's columns, in the CLI's order (include/sbmpo/io/campaign_csv.hpp, kRunsHeader).
RUNS_HEADER = sbmpo._core.RUNS_CSV_HEADER.strip().split(",")


def test_local_cluster_equals_local():
    from dask.distributed import Client, LocalCluster
    p = sbmpo.Problem.from_yaml(data("cl6.yaml"))
    local = sbmpo.campaign(p, jobs=1, seed=3)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        got = []
        dist = sbmpo.campaign(p, client=client, chunk=2, seed=3, on_record=got.append)
    assert dist.summary["jobs"] == 2 and len(got) == 6
    for k in ("successes", "collisions", "delta_v_mps", "final_error", "replans_total", "duration_s",
              "worst_obstacle_clearance_m", "success_rate"):
        assert dist.summary[k] == local.summary[k], k
    clock = {"replan_latency_median_s", "replan_latency_max_s", "initial_plan_latency_s"}

    def keep(row):  # every column but the clock's (by name, from the CLI's runs.csv header)
        cells = row.split(",")
        return [c for n, c in zip(RUNS_HEADER, cells) if n not in clock]

    for a, b in zip(local.records, dist.records):
        assert keep(a["row"]) == keep(b["row"])

