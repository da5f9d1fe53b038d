"""sbmpo.campaign on a 2-worker dask.distributed LocalCluster: the same statistics and rows as the
local campaign."""
import pytest

import sbmpo
from conftest import data

distributed = pytest.importorskip("distributed")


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
    strip = [r["row"].split(",") for r in local.records], [r["row"].split(",") for r in dist.records]
    for a, b in zip(*strip):  # every column but the three latencies (15, 16, 17)
        assert a[:15] + a[18:] == b[:15] + b[18:]

