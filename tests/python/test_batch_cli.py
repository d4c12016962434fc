"""`meshcolors batch` end to end: the command runs the package's batch tool with its
arguments (a line per finished asset on stderr, the summary on stdout, the tool's exit
status), refuses bad arguments itself before starting Python, says what to install when the
interpreter lacks the package, and runs the manifest in one process when Dask is missing."""

import json
import os
import subprocess
import sys

import pytest

from batch_support import handful, write_manifest
from conftest import CLI


def batch_cli(*args, env=None):
    return subprocess.run([str(CLI), "batch", *map(str, args)], capture_output=True, text=True,
                          env=env)


def python_env(**extra):
    env = dict(os.environ, MESHCOLORS_PYTHON=sys.executable)
    env.update(extra)
    return env


@pytest.fixture
def manifest(tmp_path):
    # Two of the handful, crack-checked by the geometric test alone (the command's plumbing
    # is under test here; test_batch.py checks the stages): one sound, one with cracks.
    assets = handful(tmp_path / "in")[1:3]
    for asset in assets:
        asset["stages"] = {"new": asset["stages"].get("new"),
                           "crackcheck": dict(asset["stages"]["crackcheck"], views=0)}
    assets[1]["stages"]["new"] = None
    return write_manifest(tmp_path / "in" / "assets.json", assets)


def test_batch_runs_the_manifest_and_reports_each_asset(manifest, tmp_path):
    out = tmp_path / "out"
    done = batch_cli(manifest, "--out", out, "--workers", 0, env=python_env())
    assert done.returncode == 1, done.stderr  # 'seams' has cracks
    lines = done.stderr.splitlines()
    assert [line.split(":")[0:2] for line in lines] == [["batch", " 1/2 heights"],
                                                         ["batch", " 2/2 seams"]]
    assert lines[1].startswith("batch: 2/2 seams: cracks (max gap ")
    summary = done.stdout.splitlines()
    assert summary[0].startswith("2 assets: 1 ok, 1 cracks, 0 error, 0 crashed")
    assert summary[1] == f"wrote {out}/results.json and {out}/results.csv"
    table = json.loads((out / "results.json").read_text())
    assert [r["verdict"] for r in table["assets"]] == ["ok", "cracks"]

    again = batch_cli(manifest, "--out", out, "--workers", 0, "--quiet", env=python_env())
    assert (again.returncode, again.stdout, again.stderr) == (1, "", "")
    assert all(r["cached"] for r in json.loads((out / "results.json").read_text())["assets"])
    forced = batch_cli(manifest, "--out", out, "--workers", 0, "--force", env=python_env())
    assert "(0 unchanged, not run again)" in forced.stdout


@pytest.mark.parametrize("args, status, message", [
    (["--workers", 2, "--scheduler", "tcp://127.0.0.1:1"], 2,
     "--scheduler and --workers exclude each other"),
    (["--workers", "two"], 2, "--workers"),
    (["--scheduler", "tcp://127.0.0.1:1", "--memory-limit", "1GiB"], 2,
     "--memory-limit applies to the LocalCluster"),
    (["--colour"], 2, "unknown option --colour"),
])
def test_batch_refuses_bad_arguments_before_python_starts(manifest, tmp_path, args, status,
                                                          message):
    done = batch_cli(manifest, "--out", tmp_path / "out", *args,
                     env=python_env(MESHCOLORS_PYTHON="/no/such/python"))
    assert done.returncode == status
    assert message in done.stderr and done.stderr.startswith("meshcolors: ")
    assert not (tmp_path / "out").exists()


def test_batch_input_and_output_errors(manifest, tmp_path):
    done = batch_cli(tmp_path / "none.json", "--out", tmp_path / "out", env=python_env())
    assert done.returncode == 4 and "none.json: cannot read the manifest" in done.stderr
    (tmp_path / "file").write_text("")
    done = batch_cli(manifest, "--out", tmp_path / "file", env=python_env())
    assert done.returncode == 4 and "--out" in done.stderr
    (tmp_path / "bad.json").write_text('{"assets": [{"cage": "a.obj", "stages": {"nwe": {}}}]}')
    done = batch_cli(tmp_path / "bad.json", "--out", tmp_path / "out", env=python_env())
    assert done.returncode == 2
    assert done.stderr.strip().endswith("unknown stage key 'nwe' (expected one of: new, bake, "
                                        "crackcheck, pack, export)")
    assert len(done.stderr.splitlines()) == 1


def test_batch_says_what_to_install(manifest, tmp_path):
    done = batch_cli(manifest, "--out", tmp_path / "out",
                     env=python_env(MESHCOLORS_PYTHON="/no/such/python"))
    assert done.returncode == 2
    assert "batch needs Python 3 with the meshcolors package" in done.stderr
    assert "MESHCOLORS_PYTHON" in done.stderr
    # The same interpreter without its site and PYTHONPATH: no meshcolors package.
    bare = tmp_path / "bare-python"
    bare.write_text(f'#!/bin/sh\nexec "{sys.executable}" -S -I "$@"\n')
    bare.chmod(0o755)
    done = batch_cli(manifest, "--out", tmp_path / "out", env=python_env(MESHCOLORS_PYTHON=str(bare)))
    assert done.returncode == 2
    assert "batch needs the meshcolors package in" in done.stderr
    assert "No module named 'meshcolors'" in done.stderr


def test_without_dask_the_manifest_runs_in_one_process(manifest, tmp_path):
    # A `distributed` that cannot be imported, ahead of the real one on the path.
    blocker = tmp_path / "blocker"
    blocker.mkdir()
    (blocker / "distributed.py").write_text("raise ImportError('blocked by the test')\n")
    env = python_env(PYTHONPATH=f"{blocker}{os.pathsep}{os.environ.get('PYTHONPATH', '')}")
    done = batch_cli(manifest, "--out", tmp_path / "out", env=env)
    assert done.returncode == 1
    assert done.stderr.splitlines()[0] == (
        "batch: dask.distributed is not installed: running the assets in one process")
    assert "on a plain loop in one process" in done.stdout
    done = batch_cli(manifest, "--out", tmp_path / "out2", "--workers", 2, env=env)
    assert done.returncode == 2
    assert "--workers 2 needs dask.distributed (python3 -m pip install dask distributed" in \
        done.stderr
