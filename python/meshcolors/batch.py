"""Batches over asset libraries (docs/batch.md): a manifest of assets, one task per asset,
on Dask's distributed scheduler or in a plain loop, gathered into one table.

A manifest (JSON) lists assets: a cage, the inputs of its stages (a texture to bake, mesh
colors, a displacement map) and which stages run with which options:

- ``new`` or ``bake`` makes the asset's mesh colors (``MeshColors.new``, ``meshcolors.bake``);
  an asset may instead name a ``colors`` file (.mcol) on its cage;
- ``crackcheck`` runs the displacement crack test (``meshcolors.crackcheck``) with the
  asset's ``displacement`` (a .mcol on the cage, or an image read through the UVs) or its
  colors;
- ``pack`` packs the colors into a mesh color texture (``meshcolors.pack``) and ``export``
  writes them as a textured asset (``meshcolors.export``: .glb, .obj, .usda, ...).

Each stage's options are the keyword arguments of its Python function. Each asset is one
task (``run_asset``); the results, one row per asset (verdict, figures, timings, error),
are written as DIR/results.json and DIR/results.csv. An asset that fails (a bad file, an
exception, cracks, a worker that dies under it) is reported in its row; the others go on.
A ledger (DIR/ledger.jsonl) keeps each finished asset's key: the content hashes of its
input files, its stage options and the package version. A rerun takes an unchanged asset's
row from the ledger instead of running it again.

Schedulers: ``workers=N`` starts a ``dask.distributed.LocalCluster`` of N worker processes,
``scheduler="tcp://host:8786"`` uses a running cluster, ``workers=0`` runs a plain loop in
this process (no Dask needed). ``python3 -m meshcolors.batch --help`` is the command line
that ``meshcolors batch`` runs.
"""

from __future__ import annotations

import argparse
import csv
import fcntl
import hashlib
import importlib
import io
import json
import logging
import os
import re
import socket
import sys
import time
import uuid
from typing import Any, Callable, Dict, Iterator, List, Optional, Sequence, Tuple

from . import Cage, MeshColors, __version__, set_max_threads
from . import _meshcolors as _native
from . import bake as _bake
from . import crackcheck as _crackcheck
from . import export as _export
from . import pack as _pack
from . import read_image as _read_image
from ._files import write_set

__all__ = ["ManifestError", "load_manifest", "asset_key", "run_asset", "run_batch",
           "COLUMNS", "TIMING_COLUMNS", "main"]

MANIFEST_VERSION = 1
#: The stages in the order they run. new and bake make the colors; the others use them.
STAGES = ("new", "bake", "crackcheck", "pack", "export")
#: Input files of an asset (their contents are part of its key).
INPUTS = ("cage", "texture", "colors", "displacement")
ASSET_KEYS = ("name", "cage", "cage_options", "scheme") + INPUTS[1:] + ("stages",)
EXPORT_FORMATS = ("glb", "obj", "usda", "usdc", "usd")
#: A verdict per asset: every stage ran and found nothing (ok), the crack test found cracks
#: (cracks), a stage raised (error), the worker running it died (crashed).
VERDICTS = ("ok", "cracks", "error", "crashed")
#: Verdicts of an asset that ran to its end: their rows are kept in the ledger for reruns.
FINISHED = ("ok", "cracks")

#: The table's columns, in order (results.csv's header; every row of results.json has them).
COLUMNS = (
    "name", "verdict", "cached", "error", "cage",
    "vertices", "edges", "faces", "colors", "channels", "dtype",
    "edges_checked", "max_gap", "max_displacement_mismatch", "crack_pixels", "watertight",
    "self_intersections",
    "atlas_width", "atlas_height", "atlas_levels", "atlas_waste",
    "export_format", "export_vertices", "outputs",
    "seconds", "seconds_load", "seconds_new", "seconds_bake", "seconds_crackcheck",
    "seconds_pack", "seconds_export", "worker", "version", "key",
)
#: Columns that say how and where a row was made rather than what it found: they differ
#: between runs (and schedulers) of the same asset.
TIMING_COLUMNS = tuple(c for c in COLUMNS if c.startswith("seconds")) + ("worker", "cached")

_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]*\Z")


class ManifestError(ValueError):
    """A manifest that cannot be run: not JSON, a missing or unknown key, a value of the
    wrong kind. The message names the file, the asset and the key."""


# --- the manifest --------------------------------------------------------------------------

def _keywords(function) -> List[str]:
    """The parameter names of a native function, from the signature nanobind gives it (so
    that the options a manifest may use are the functions' own, never a copy of them)."""
    text = function.__nb_signature__[0][0]
    inner = text[text.index("(") + 1:text.rindex(") ->")]
    names, depth, token = [], 0, ""
    for ch in inner + ",":
        if ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        if ch == "," and depth == 0:
            name = token.split(":")[0].split("=")[0].strip()
            if name and name not in ("*", "/", "self"):
                names.append(name)
            token = ""
        else:
            token += ch
    return names


def _stage_options() -> Dict[str, List[str]]:
    """The options each stage accepts: its function's keyword arguments less what the batch
    passes itself (the cage, the inputs, the colors, the atlas, progress)."""
    supplied = {"cage", "texture", "colors", "displacement", "path", "atlas", "progress",
                "overlays"}  # overlays are images, not figures for a table
    functions = {"new": _native.MeshColors.new, "bake": _native.bake,
                 "crackcheck": _native.crackcheck, "pack": _native.pack,
                 "export": _native.export}
    options = {stage: [n for n in _keywords(f) if n not in supplied]
               for stage, f in functions.items()}
    options["export"].append("format")
    return options


def _fail(where: str, message: str):
    raise ManifestError(f"{where}: {message}")


def _check_keys(where: str, value: Any, allowed: Sequence[str], what: str) -> Dict[str, Any]:
    if not isinstance(value, dict):
        _fail(where, f"{what} must be a JSON object, not {json.dumps(value)}")
    for key in value:
        if key not in allowed:
            _fail(where, f"unknown {what} key '{key}' (expected one of: {', '.join(allowed)})")
    return value


def _merged_stages(where: str, defaults: Dict[str, Any], own: Any,
                   allowed: Dict[str, List[str]]) -> Dict[str, Dict[str, Any]]:
    """The asset's stages: those of the defaults and its own (null drops a default stage),
    each stage's options the defaults' updated by the asset's."""
    own = {} if own is None else own
    for source, stages in (("defaults", defaults), ("asset", own)):
        _check_keys(f"{where}: {source} stages" if source == "defaults" else where, stages,
                    STAGES, "stage")
    merged: Dict[str, Dict[str, Any]] = {}
    for stage in STAGES:
        if stage in own and own[stage] is None:
            continue
        parts = [d for d in (defaults.get(stage), own.get(stage)) if d is not None]
        if stage not in own and stage not in defaults:
            continue
        options: Dict[str, Any] = {}
        for part in parts:
            options.update(_check_keys(f"{where}: stage '{stage}'", part, allowed[stage],
                                       "option"))
        merged[stage] = options
    return merged


def load_manifest(path: str | os.PathLike) -> List[Dict[str, Any]]:
    """Reads a manifest (docs/batch.md) and returns its assets in order, each a plain dict
    (it travels to the workers): name, cage, cage_options, scheme, texture, colors,
    displacement (absolute paths or None) and stages ({stage: options}, in STAGES order).
    Raises OSError when the file cannot be read and ManifestError for anything it holds
    that cannot run, before any asset runs. Input files are not opened here: a missing one
    fails its own asset only."""
    path = os.fspath(path)
    with open(path, encoding="utf-8") as f:
        text = f.read()
    try:
        data = json.loads(text)
    except json.JSONDecodeError as e:
        raise ManifestError(f"{path}:{e.lineno}:{e.colno}: not valid JSON: {e.msg}") from None
    _check_keys(path, data, ("version", "defaults", "assets"), "top-level")
    if data.get("version", MANIFEST_VERSION) != MANIFEST_VERSION:
        _fail(path, f"version {json.dumps(data['version'])} is not {MANIFEST_VERSION}")
    if not isinstance(data.get("assets"), list) or not data["assets"]:
        _fail(path, "'assets' must be a non-empty list")
    defaults = _check_keys(f"{path}: defaults", data.get("defaults", {}),
                           [k for k in ASSET_KEYS if k != "name"], "defaults")
    default_stages = defaults.get("stages") or {}
    allowed = _stage_options()
    cage_options = [n for n in _keywords(_native.Cage.load) if n != "path"]
    base = os.path.dirname(os.path.abspath(path))
    assets: List[Dict[str, Any]] = []
    names: Dict[str, int] = {}
    for i, entry in enumerate(data["assets"]):
        where = f"{path}: assets[{i}]"
        _check_keys(where, entry, ASSET_KEYS, "asset")
        spec = {k: v for k, v in defaults.items() if k != "stages"}
        spec.update({k: v for k, v in entry.items() if k != "stages"})
        if not isinstance(spec.get("cage"), str) or not spec["cage"]:
            _fail(where, "'cage' (a file name) is missing")
        name = spec.get("name")
        if name is None:
            name = os.path.splitext(os.path.basename(spec["cage"]))[0]
        if not isinstance(name, str) or not _NAME.match(name):
            _fail(where, f"name {json.dumps(name)} must be letters, digits, '.', '_' or '-' "
                         f"(it names the asset's output directory)")
        where = f"{path}: assets[{i}] ({name})"
        if name in names:
            _fail(where, f"the name '{name}' is taken by assets[{names[name]}]: give each "
                         f"asset its own \"name\"")
        names[name] = i
        asset: Dict[str, Any] = {"name": name}
        for key in INPUTS:
            value = spec.get(key)
            if value is not None and (not isinstance(value, str) or not value):
                _fail(where, f"'{key}' must be a file name, not {json.dumps(value)}")
            asset[key] = os.path.normpath(os.path.join(base, value)) if value else None
        asset["cage_options"] = dict(_check_keys(where, spec.get("cage_options") or {},
                                                 cage_options, "cage_options"))
        scheme = spec.get("scheme", "auto")
        if scheme is not None and not isinstance(scheme, str):
            _fail(where, f"'scheme' must be a string or null, not {json.dumps(scheme)}")
        asset["scheme"] = scheme
        stages = _merged_stages(where, default_stages, entry.get("stages"), allowed)
        asset["stages"] = stages
        _check_asset(where, asset)
        assets.append(asset)
    return assets


def _check_asset(where: str, asset: Dict[str, Any]) -> None:
    stages = asset["stages"]
    makers = [s for s in ("new", "bake") if s in stages] + (["colors"] if asset["colors"] else [])
    if len(makers) > 1:
        _fail(where, f"{' and '.join(makers)} both make the asset's colors: keep one")
    if "bake" in stages and not asset["texture"]:
        _fail(where, "stage 'bake' needs a 'texture'")
    if asset["texture"] and "bake" not in stages:
        _fail(where, "'texture' is given but there is no stage 'bake'")
    for stage in ("pack", "export"):
        if stage in stages and not makers:
            _fail(where, f"stage '{stage}' needs colors: a stage 'new' or 'bake', or a "
                         f"'colors' file")
    if "crackcheck" in stages:
        if not asset["displacement"] and not makers:
            _fail(where, "stage 'crackcheck' needs a 'displacement' file or the asset's "
                         "colors (a stage 'new' or 'bake', or a 'colors' file)")
        if "scale" not in stages["crackcheck"]:
            _fail(where, "stage 'crackcheck' needs the option 'scale'")
    elif asset["displacement"]:
        _fail(where, "'displacement' is given but there is no stage 'crackcheck'")
    fmt = stages.get("export", {}).get("format", "glb")
    if fmt not in EXPORT_FORMATS:
        _fail(where, f"stage 'export': format '{fmt}' is not one of {', '.join(EXPORT_FORMATS)}")


# --- keys: what a result depends on --------------------------------------------------------

def _file_hash(path: str) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def asset_key(asset: Dict[str, Any]) -> Optional[str]:
    """The asset's key: SHA-256 over the content hashes of its input files, the cage's file
    name (its extension picks the reader, its prefix the scheme 'auto'), the asset's name,
    stage options, scheme and cage options, the manifest format and the package version.
    Not the files' directories or dates: a file moved with the same bytes keeps its key.
    None when an input cannot be read (the asset then runs and reports the error itself)."""
    try:
        files = {role: _file_hash(asset[role]) for role in INPUTS if asset[role]}
    except OSError:
        return None
    spec = {k: v for k, v in asset.items() if k not in INPUTS}
    spec["cage_file_name"] = os.path.basename(asset["cage"])
    blob = json.dumps({"manifest": MANIFEST_VERSION, "meshcolors": __version__, "asset": spec,
                       "files": files}, sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()


# --- one asset -------------------------------------------------------------------------------

def _row(asset: Dict[str, Any], key: Optional[str]) -> Dict[str, Any]:
    row: Dict[str, Any] = {c: None for c in COLUMNS}
    row.update(name=asset["name"], cage=asset["cage"], cached=False, outputs=[], key=key,
               version=__version__, worker=f"{socket.gethostname()}:{os.getpid()}")
    return row


def run_asset(asset: Dict[str, Any], out: str, key: Optional[str] = None,
              threads: int = 0) -> Dict[str, Any]:
    """Runs one asset's stages (a task: it runs on a worker) and returns its row. Outputs go
    to OUT/assets/NAME/: NAME.mcol (the colors a stage made), crackcheck.json (the crack
    test's report) and the exported asset (NAME.glb, ...); the row's 'outputs' lists them
    relative to `out`. Never raises for the asset's own failures: an exception of a stage is
    the row's verdict 'error', with 'error' saying which stage and why (KeyboardInterrupt
    still stops it). `threads` > 0 limits the library's threads in this process
    (set_max_threads): a LocalCluster's workers share the machine's cores."""
    if threads > 0:
        set_max_threads(threads)
    row = _row(asset, key)
    start = time.perf_counter()
    stage = "cage"
    stages = asset["stages"]
    scheme = asset["scheme"]
    directory = os.path.join(out, "assets", asset["name"])
    outputs: List[str] = []

    def timed(name: str, call: Callable[[], Any]) -> Any:
        t = time.perf_counter()
        result = call()
        row[f"seconds_{name}"] = round(time.perf_counter() - t, 6)
        return result

    try:
        os.makedirs(directory, exist_ok=True)
        cage = timed("load", lambda: Cage.load(asset["cage"], **asset["cage_options"]))
        row.update(vertices=cage.num_vertices, edges=cage.num_edges, faces=cage.num_faces)
        colors = None
        if asset["colors"]:
            stage = "colors"
            colors = MeshColors.load(asset["colors"], cage)
        for stage in stages:
            options = dict(stages[stage])
            if stage in ("new", "bake"):
                options.setdefault("scheme", scheme)
                if stage == "new":
                    colors = timed(stage, lambda: MeshColors.new(cage, **options))
                else:
                    colors = timed(stage, lambda: _bake(cage, asset["texture"], **options))
                path = os.path.join(directory, asset["name"] + ".mcol")
                colors.save(path)
                outputs.append(path)
            elif stage == "crackcheck":
                options.setdefault("scheme", scheme)
                displacement = _displacement(asset, cage, colors)
                report = timed(stage, lambda: _crackcheck(cage, displacement, **options))
                row.update({k: report.get(k) for k in (
                    "edges_checked", "max_gap", "max_displacement_mismatch", "crack_pixels",
                    "watertight", "self_intersections")})
                path = os.path.join(directory, "crackcheck.json")
                _write_text(path, json.dumps(report, indent=1) + "\n")
                outputs.append(path)
            elif stage == "pack":
                atlas = timed(stage, lambda: _pack(colors, **options))
                level0 = atlas.stats[0]
                row.update(atlas_width=level0["width"], atlas_height=level0["height"],
                           atlas_levels=atlas.num_levels, atlas_waste=level0["waste"])
            elif stage == "export":
                fmt = options.pop("format", "glb")
                options.setdefault("scheme", scheme)
                # The pack stage's atlas where it is the one export would make itself
                # (8-bit textures: texels kept in [0, 1]); else export packs its own.
                packed_range = stages.get("pack", {}).get("range", "automatic")
                if "pack" in stages and fmt not in ("usda", "usdc", "usd") and (
                        packed_range == "unit" or
                        (packed_range == "automatic" and _dtype_name(colors) == "u8")):
                    options["atlas"] = atlas
                path = os.path.join(directory, f"{asset['name']}.{fmt}")
                result = timed(stage, lambda: _export(colors, path, **options))
                row.update(export_format=fmt, export_vertices=result.get("vertices"))
                outputs.extend(result.get("files", [path]))
        if colors is not None:
            row.update(colors=colors.num_colors, channels=colors.channels,
                       dtype=_dtype_name(colors))
        row["verdict"] = "cracks" if row["watertight"] is False else "ok"
    except Exception as e:  # the asset's failure, reported in its row
        row["verdict"] = "error"
        row["error"] = f"{stage}: {_message(e)}"
    row["outputs"] = [os.path.relpath(p, out) for p in outputs]
    row["seconds"] = round(time.perf_counter() - start, 6)
    return row


def _displacement(asset: Dict[str, Any], cage: Cage, colors: Optional[MeshColors]):
    path = asset["displacement"]
    if not path:
        return colors
    if path.lower().endswith(".mcol"):
        return MeshColors.load(path, cage)
    return _read_image(path)


def _dtype_name(colors: MeshColors) -> str:
    return {"uint8": "u8", "float16": "f16", "float32": "f32"}.get(str(colors.dtype),
                                                                  str(colors.dtype))


def _message(e: BaseException) -> str:
    text = str(e) or type(e).__name__
    if isinstance(e, (TypeError, MemoryError)) or type(e).__module__ != "builtins":
        text = f"{type(e).__name__}: {text}"
    return " ".join(text.split())  # one line


def _write_text(path: str, text: str) -> None:
    def write(tmp: str) -> None:
        with open(tmp, "w", encoding="utf-8", newline="") as f:
            f.write(text)
    write_set([(path, write)])


def _crashed_row(asset: Dict[str, Any], key: Optional[str], deaths: int) -> Dict[str, Any]:
    row = _row(asset, key)
    times = {1: "", 2: " twice"}.get(deaths, f" {deaths} times")
    row.update(verdict="crashed", worker=None,
               error=f"the worker process running it died{times} (a crash in native code, or "
                     f"above the worker's memory limit)")
    return row


# --- the ledger: finished assets, for reruns ----------------------------------------------

class _Ledger:
    """DIR/ledger.jsonl: one JSON line {"key", "row"} per finished asset, appended as each
    finishes (so an interrupted batch keeps what it did), the last line of a name winning.
    Rewritten compactly at the end of a run. A torn last line is ignored."""

    def __init__(self, out: str):
        self.path = os.path.join(out, "ledger.jsonl")
        self.entries: Dict[str, Dict[str, Any]] = {}
        if os.path.exists(self.path):
            with open(self.path, encoding="utf-8") as f:
                for line in f:
                    try:
                        entry = json.loads(line)
                        self.entries[entry["row"]["name"]] = entry
                    except (ValueError, KeyError, TypeError):
                        continue
        self.file = open(self.path, "a", encoding="utf-8")

    def unchanged(self, out: str, asset: Dict[str, Any], key: Optional[str]):
        """The ledger's row for the asset when its key is the same and every output it
        wrote is still there; else None."""
        entry = self.entries.get(asset["name"])
        if key is None or entry is None or entry.get("key") != key:
            return None
        row = entry["row"]
        if row.get("verdict") not in FINISHED:
            return None
        if not all(os.path.exists(os.path.join(out, p)) for p in row.get("outputs") or []):
            return None
        return dict(row, cached=True)

    def record(self, row: Dict[str, Any]) -> None:
        if row["verdict"] not in FINISHED or row["key"] is None:
            self.entries.pop(row["name"], None)
            return
        entry = {"key": row["key"], "row": dict(row, cached=False)}
        self.entries[row["name"]] = entry
        self.file.write(json.dumps(entry) + "\n")
        self.file.flush()

    def close(self) -> None:
        self.file.close()
        text = "".join(json.dumps(e) + "\n" for e in self.entries.values())
        _write_text(self.path, text)


# --- schedulers ------------------------------------------------------------------------------

def _dask():
    """dask.distributed, or None when it is not installed."""
    try:
        import distributed
        return distributed
    except ImportError:
        return None


def _needs_dask(what: str) -> ManifestError:
    return ManifestError(f"{what} needs dask.distributed (python3 -m pip install dask "
                         f"distributed; scripts/setup.sh does), or --workers 0 for a plain "
                         f"loop in one process")


def _run_sequential(todo, out: str, finished: Callable[[Dict[str, Any]], None]) -> None:
    for asset, key in todo:
        finished(run_asset(asset, out, key))


class _Cluster:
    """A dask.distributed client: on a LocalCluster of `workers` processes (one thread
    each) started here, or connected to `scheduler`. Tasks are submitted as workers free
    up (never more at once than the cluster has threads), so that a worker holds one asset
    at a time: a worker that dies (a crash in native code, its memory limit exceeded) takes
    down only the asset it was running. On the LocalCluster a task whose worker died is not
    retried by Dask (allowed-failures 0) but submitted once more by the batch, to a fresh
    worker: an asset that kills its worker twice is reported as crashed. A running
    scheduler keeps its own settings (Dask's default retries a task on three more workers
    before it gives up)."""

    def __init__(self, workers: int, scheduler: Optional[str], memory_limit: Optional[str]):
        distributed = _dask()
        if distributed is None:
            raise _needs_dask(f"--scheduler {scheduler}" if scheduler else f"--workers {workers}")
        import dask
        self.distributed = distributed
        self.cluster = None
        self.retries = 0
        self.threads = 0  # a running scheduler's workers keep their own thread counts
        if scheduler:
            try:
                self.client = distributed.Client(scheduler, timeout="20s")
            except (OSError, TimeoutError) as e:
                raise OSError(f"cannot reach the Dask scheduler at {scheduler}: "
                              f"{_message(e)}") from None
            self.description = f"the Dask scheduler at {scheduler}"
            return
        self.retries = 1
        # The workers share this machine's cores: each asset's TBB loops get its share, so
        # that N workers do not run N times as many threads as there are cores.
        self.threads = max(1, (os.cpu_count() or 1) // workers)
        # The scheduler's HTTP server on a free port: other batches, or the user's own
        # cluster on Dask's 8787, may run beside this one.
        with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
            self.cluster = distributed.LocalCluster(
                n_workers=workers, threads_per_worker=1, processes=True,
                dashboard_address=":0", silence_logs=logging.CRITICAL,
                memory_limit=memory_limit if memory_limit else "auto")
            self.client = distributed.Client(self.cluster)
            self.client.wait_for_workers(workers)
        self.description = f"a Dask LocalCluster of {workers} worker process" + \
            ("es" if workers != 1 else "")

    def run(self, todo, out: str, finished: Callable[[Dict[str, Any]], None]) -> None:
        distributed = self.distributed
        batch = uuid.uuid4().hex[:8]
        # The task by its module's name, which workers import (under `python3 -m
        # meshcolors.batch` this module is __main__, which Dask would pickle by value).
        task = importlib.import_module("meshcolors.batch").run_asset
        pending = list(reversed(todo))
        running: Dict[Any, Tuple[Dict[str, Any], Optional[str], int]] = {}
        completed = distributed.as_completed()

        def submit(asset: Dict[str, Any], key: Optional[str], attempt: int) -> None:
            future = self.client.submit(task, asset, out, key, self.threads, pure=False,
                                        key=f"meshcolors-batch-{asset['name']}-{batch}-{attempt}")
            running[future] = (asset, key, attempt)
            completed.add(future)

        # The cluster's threads, asked again now and then: a running cluster may grow.
        threads, asked = 1, float("-inf")

        def fill() -> None:
            nonlocal threads, asked
            if time.monotonic() - asked > 5.0:
                threads, asked = max(1, sum(self.client.nthreads().values())), time.monotonic()
            while pending and len(running) < threads:
                submit(*pending.pop(), 0)

        try:
            fill()
            for future in completed:
                asset, key, attempt = running.pop(future)
                try:
                    row = future.result()
                except distributed.KilledWorker:
                    if attempt < self.retries:
                        submit(asset, key, attempt + 1)
                        continue
                    row = _crashed_row(asset, key, attempt + 1)
                except Exception as e:  # the task could not run or come back
                    row = _row(asset, key)
                    row.update(verdict="error", worker=None, error=f"dask: {_message(e)}")
                finished(row)
                fill()
        finally:
            for future in running:
                future.cancel()

    def close(self) -> None:
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()


# --- the batch -----------------------------------------------------------------------------

def run_batch(manifest: str | os.PathLike, out: str | os.PathLike, *, workers: int = 0,
              scheduler: Optional[str] = None, memory_limit: Optional[str] = None,
              force: bool = False,
              progress: Optional[Callable[[int, int, Dict[str, Any]], None]] = None,
              ) -> Dict[str, Any]:
    """Runs every asset of the manifest and writes OUT/results.json and OUT/results.csv (as
    one set), OUT/assets/NAME/ and the ledger. workers 0: a plain loop in this process;
    N > 0: a LocalCluster of N worker processes (memory_limit per worker, e.g. "2GiB";
    default Dask's share of the machine); scheduler: a running Dask scheduler's address
    (workers ignored). Assets whose key is in the ledger with their outputs still there are
    not run again (unless force). progress(done, total, row) is called as each asset
    finishes, in finishing order. Returns the table: {"manifest", "meshcolors", "scheduler",
    "seconds" (the whole run), "seconds_start" (starting or reaching the cluster),
    "summary", "assets": rows in manifest order}. Raises ManifestError for a bad
    manifest and OSError when OUT cannot be written, before any asset runs."""
    assets = load_manifest(manifest)  # its messages name the file as given
    manifest = os.path.abspath(os.fspath(manifest))
    out = os.path.abspath(os.fspath(out))
    if workers < 0:
        raise ManifestError(f"--workers {workers}: expected 0 or more")
    if scheduler is None and workers > 0:
        if _dask() is None:
            raise _needs_dask(f"--workers {workers}")
        if memory_limit is not None:
            from dask.utils import parse_bytes
            try:
                parse_bytes(memory_limit)
            except (ValueError, TypeError):
                raise ManifestError(f"--memory-limit {memory_limit}: not a size (such as 2GiB "
                                    f"or 500MB)") from None
    os.makedirs(out, exist_ok=True)
    start = time.perf_counter()
    with _locked(out):
        ledger = _Ledger(out)
        rows: Dict[str, Dict[str, Any]] = {}
        done = [0]

        def finished(row: Dict[str, Any]) -> None:
            rows[row["name"]] = row
            ledger.record(row)
            done[0] += 1
            if progress:
                progress(done[0], len(assets), row)

        todo: List[Tuple[Dict[str, Any], Optional[str]]] = []
        for asset in assets:
            key = asset_key(asset)
            row = None if force else ledger.unchanged(out, asset, key)
            if row is not None:
                finished(row)
            else:
                todo.append((asset, key))
        description = "a plain loop in one process"
        started = 0.0
        try:
            if todo and (scheduler or workers > 0):
                t = time.perf_counter()
                cluster = _Cluster(workers, scheduler, memory_limit)
                started = time.perf_counter() - t
                description = cluster.description
                try:
                    cluster.run(todo, out, finished)
                finally:
                    cluster.close()
            else:
                _run_sequential(todo, out, finished)
        finally:
            ledger.close()
        table = _table(manifest, assets, rows, description, time.perf_counter() - start,
                       started)
        _write_table(out, table)
    return table


class _locked:
    """An exclusive lock on OUT/.lock for the run: two batches never share a ledger."""

    def __init__(self, out: str):
        self.path = os.path.join(out, ".lock")

    def __enter__(self):
        self.file = open(self.path, "w")
        try:
            fcntl.flock(self.file, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            self.file.close()
            raise OSError(f"{os.path.dirname(self.path)}: another batch is running in this "
                          f"directory") from None
        return self

    def __exit__(self, *exc):
        self.file.close()


def _table(manifest: str, assets, rows, description: str, seconds: float,
           started: float) -> Dict[str, Any]:
    ordered = [rows[a["name"]] for a in assets if a["name"] in rows]
    summary: Dict[str, Any] = {"assets": len(assets)}
    summary.update({v: sum(r["verdict"] == v for r in ordered) for v in VERDICTS})
    summary["cached"] = sum(bool(r["cached"]) for r in ordered)
    summary["not_run"] = len(assets) - len(ordered)
    return {"manifest": manifest, "meshcolors": __version__, "scheduler": description,
            "seconds": round(seconds, 3), "seconds_start": round(started, 3),
            "summary": summary, "assets": ordered}


def _csv_text(rows: Sequence[Dict[str, Any]]) -> str:
    text = io.StringIO()
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow(COLUMNS)
    for row in rows:
        cells = []
        for column in COLUMNS:
            value = row.get(column)
            if value is None:
                value = ""
            elif isinstance(value, list):
                value = ";".join(value)
            elif isinstance(value, bool):
                value = "true" if value else "false"
            cells.append(value)
        writer.writerow(cells)
    return text.getvalue()


def _write_table(out: str, table: Dict[str, Any]) -> List[str]:
    json_text = json.dumps(table, indent=1) + "\n"
    csv_text = _csv_text(table["assets"])

    def writer(text: str):
        def write(tmp: str) -> None:
            with open(tmp, "w", encoding="utf-8", newline="") as f:
                f.write(text)
        return write

    return write_set([(os.path.join(out, "results.json"), writer(json_text)),
                      (os.path.join(out, "results.csv"), writer(csv_text))])


# --- the command line --------------------------------------------------------------------

def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python3 -m meshcolors.batch",
        description="Runs a manifest of assets (docs/batch.md) and writes DIR/results.json "
                    "and DIR/results.csv. Exit 0 when every asset is ok, 1 when one has "
                    "cracks, an error or crashed, 2 for a bad manifest, 4 when DIR cannot "
                    "be written.")
    p.add_argument("manifest", help="the manifest (JSON)")
    p.add_argument("--out", required=True, metavar="DIR",
                   help="directory for the table, the ledger and each asset's outputs")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="a running Dask scheduler (tcp://host:8786) instead of a LocalCluster")
    p.add_argument("--workers", type=int, metavar="N",
                   help="worker processes of the LocalCluster; 0: a plain loop in one "
                        "process (default: one per core with dask.distributed installed, "
                        "else 0)")
    p.add_argument("--memory-limit", metavar="BYTES",
                   help="memory limit of each LocalCluster worker (e.g. 2GiB): a worker "
                        "above it is restarted and its asset reported as crashed")
    p.add_argument("--force", action="store_true",
                   help="run every asset again, even those the ledger has unchanged")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")
    return p


def _progress_line(done: int, total: int, row: Dict[str, Any]) -> str:
    head = f"batch: {done}/{total} {row['name']}: {row['verdict']}"
    if row["cached"]:
        return head + " (unchanged: from the ledger)"
    if row["error"]:
        return f"{head}: {row['error']}"
    detail = f"{row['seconds']:.2f} s"
    if row["verdict"] == "cracks":
        detail = f"max gap {row['max_gap']:.3g}, {row['crack_pixels']} crack pixels, " + detail
    return f"{head} ({detail})"


def main(argv: Optional[List[str]] = None) -> int:
    """The command line; exit statuses as run_batch's outcome: 0, 1, 2, 4 (or 130)."""
    args = _parser().parse_args(argv)
    workers = args.workers
    say = (lambda text: None) if args.quiet else (lambda text: print(text, file=sys.stderr,
                                                                       flush=True))
    if args.scheduler and workers is not None:
        print("meshcolors.batch: --scheduler and --workers exclude each other (a running "
              "cluster has its own workers)", file=sys.stderr)
        return 2
    if workers is None and not args.scheduler:
        if _dask() is not None:
            workers = os.cpu_count() or 1
        else:
            workers = 0
            say("batch: dask.distributed is not installed: running the assets in one process")
    try:
        table = run_batch(args.manifest, args.out, workers=workers or 0,
                          scheduler=args.scheduler, memory_limit=args.memory_limit,
                          force=args.force,
                          progress=lambda d, t, row: say(_progress_line(d, t, row)))
    except ManifestError as e:
        print(f"meshcolors.batch: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"meshcolors.batch: {_os_message(e)}", file=sys.stderr)
        return 4
    except KeyboardInterrupt:
        print("meshcolors.batch: interrupted (finished assets are in the ledger)",
              file=sys.stderr)
        return 130
    s = table["summary"]
    if not args.quiet:
        counts = ", ".join(f"{s[v]} {v}" for v in VERDICTS)
        print(f"{s['assets']} assets: {counts} ({s['cached']} unchanged, not run again); "
              f"{table['seconds']:.2f} s on {table['scheduler']}")
        print(f"wrote {os.path.join(args.out, 'results.json')} and "
              f"{os.path.join(args.out, 'results.csv')}")
    return 0 if s["ok"] == s["assets"] else 1


def _os_message(e: OSError) -> str:
    if e.filename and e.strerror:
        return f"{e.filename}: {e.strerror}"
    return str(e)


if __name__ == "__main__":
    sys.exit(main())
