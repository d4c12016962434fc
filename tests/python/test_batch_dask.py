"""meshcolors.batch on Dask's distributed scheduler: a LocalCluster of 2 worker processes
gives the table and the files of the plain loop (timings and workers aside), and a worker
that dies under an asset (here: killed by its nanny above its memory limit) fails that
asset alone."""

import os

import pytest

from meshcolors import batch
from batch_support import handful, without_timings, write_manifest

distributed = pytest.importorskip("distributed")


def files_under(directory):
    return {str(p.relative_to(directory)): p.read_bytes()
            for p in sorted(directory.rglob("*")) if p.is_file()
            and p.name not in ("results.json", "results.csv", "ledger.jsonl", ".lock")}


def test_local_cluster_gives_the_table_of_the_plain_loop(tmp_path):
    manifest = write_manifest(tmp_path / "in" / "assets.json", handful(tmp_path / "in"))
    loop = batch.run_batch(manifest, tmp_path / "loop", workers=0)
    finished = []
    cluster = batch.run_batch(manifest, tmp_path / "cluster", workers=2,
                              progress=lambda done, total, row: finished.append(row["name"]))
    assert cluster["scheduler"] == "a Dask LocalCluster of 2 worker processes"
    assert loop["scheduler"] == "a plain loop in one process"
    assert without_timings(cluster["assets"], batch.TIMING_COLUMNS) == \
        without_timings(loop["assets"], batch.TIMING_COLUMNS)
    assert sorted(finished) == sorted(r["name"] for r in loop["assets"])
    # The tasks ran in other processes than this one, on both workers' shares of them.
    pids = {r["worker"].split(":")[1] for r in cluster["assets"]}
    assert str(os.getpid()) not in pids
    assert files_under(tmp_path / "cluster") == files_under(tmp_path / "loop")
    # A rerun on the cluster takes every row from the ledger and starts no cluster.
    again = batch.run_batch(manifest, tmp_path / "cluster", workers=2)
    assert all(r["cached"] for r in again["assets"])
    assert again["scheduler"] == "a plain loop in one process"


def test_a_worker_dying_under_an_asset_fails_that_asset_alone(tmp_path):
    src = tmp_path / "in"
    assets = handful(src)
    # 20 triangles at R = 2048, 4 float channels: 42M colors, 671 MB, far above a 400 MB
    # worker limit (the nanny restarts a worker at 95% of it), well within this machine.
    assets.insert(1, {"name": "too-big", "cage": "loop_icosahedron.obj",
                      "stages": {"new": {"resolution": 2048, "channels": 4, "dtype": "f32",
                                         "fill": "checker"}}})
    manifest = write_manifest(src / "assets.json", assets)
    table = batch.run_batch(manifest, tmp_path / "out", workers=2, memory_limit="400MB")
    rows = {r["name"]: r for r in table["assets"]}
    assert {n: r["verdict"] for n, r in rows.items()} == {
        "baked": "ok", "too-big": "crashed", "heights": "ok", "seams": "cracks",
        "triangles": "ok"}
    assert "died twice" in rows["too-big"]["error"]
    assert table["summary"]["crashed"] == 1
    # A crashed asset is not in the ledger: the next run tries it again.
    ledger = (tmp_path / "out" / "ledger.jsonl").read_text()
    assert "too-big" not in ledger and "triangles" in ledger


def test_a_running_scheduler_given_by_its_address(tmp_path):
    # A cluster started apart from the batch, as `dask scheduler` and `dask worker` would be.
    src = tmp_path / "in"
    manifest = write_manifest(src / "assets.json", handful(src)[1:])
    loop = batch.run_batch(manifest, tmp_path / "loop", workers=0)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=True,
                                  dashboard_address=":0") as cluster:
        table = batch.run_batch(manifest, tmp_path / "remote",
                                scheduler=cluster.scheduler_address)
        assert table["scheduler"] == f"the Dask scheduler at {cluster.scheduler_address}"
        assert without_timings(table["assets"], batch.TIMING_COLUMNS) == \
            without_timings(loop["assets"], batch.TIMING_COLUMNS)
    with pytest.raises(OSError, match="cannot reach the Dask scheduler at tcp://127.0.0.1:9"):
        batch.run_batch(manifest, tmp_path / "none", scheduler="tcp://127.0.0.1:9", force=True)
