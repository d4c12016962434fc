#!/usr/bin/env python3
"""The batch over the bundled shapes: a Dask LocalCluster against the plain loop.

Builds a manifest of every bundled cage (data/opensubdiv-shapes, data/nurbs: 128 cages; with
--repeat K each again at further resolutions, as separate assets), each asset running
`new` (procedural noise heights, f32), `crackcheck` (the geometric test on every edge, and
--views ray-traced views), `pack` and `export` (glTF). Then runs it, all assets every time
(force), in the plain loop (workers=0) and on a LocalCluster of --workers processes,
alternating --rounds times, and prints the wall times side by side; the tables are checked
to agree (timings aside). A cage the library refuses (a non-manifold or degenerate OpenSubdiv
regression shape) is an asset with the verdict 'error' in both, as it would be in a pipeline.

    PYTHONPATH=build/python python3 bench/python/batch_bench.py --workers 2 --rounds 2
"""

import argparse
import json
import os
import pathlib
import shutil
import statistics
import sys
import tempfile
import time

from meshcolors import batch

ROOT = pathlib.Path(__file__).resolve().parents[2]


def manifest_assets(repeat, views):
    cages = sorted((ROOT / "data" / "opensubdiv-shapes").glob("*.obj"))
    cages += sorted((ROOT / "data" / "nurbs").glob("*.obj"))
    assets = []
    for k in range(repeat):
        resolution = 4 << k
        for cage in cages:
            stages = {"new": {"resolution": resolution, "fill": "noise", "channels": 1,
                              "dtype": "f32"},
                      "crackcheck": {"scale": 0.02, "views": views, "size": 64},
                      "pack": {}, "export": {"format": "glb"}}
            assets.append({"name": f"{cage.stem}-r{resolution}", "cage": str(cage),
                           "stages": stages})
    return assets


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes")
    p.add_argument("--rounds", type=int, default=1, help="alternations of the two runs")
    p.add_argument("--repeat", type=int, default=1,
                   help="resolutions per cage (4, 8, ...): 128 assets each")
    p.add_argument("--views", type=int, default=0,
                   help="ray-traced views of each crack test (0: the geometric test only)")
    p.add_argument("--keep", metavar="DIR", help="write the runs under DIR and keep them")
    args = p.parse_args()

    work = pathlib.Path(args.keep or tempfile.mkdtemp(prefix="meshcolors-batch-bench-"))
    work.mkdir(parents=True, exist_ok=True)
    manifest = work / "assets.json"
    assets = manifest_assets(args.repeat, args.views)
    manifest.write_text(json.dumps({"version": 1, "assets": assets}, indent=1))
    print(f"{len(assets)} assets (new R={', '.join(str(4 << k) for k in range(args.repeat))}, "
          f"crackcheck views={args.views}, pack, export glb); {os.cpu_count()} cores")

    times = {"loop": [], "cluster": []}
    tables = {}
    for _ in range(args.rounds):
        for mode, workers in (("loop", 0), ("cluster", args.workers)):
            start = time.perf_counter()
            table = batch.run_batch(manifest, work / mode, workers=workers, force=True)
            times[mode].append(time.perf_counter() - start)
            tables[mode] = table
            busy = sum(r["seconds"] or 0 for r in table["assets"])
            print(f"  {mode:8} {times[mode][-1]:8.2f} s  (start {table['seconds_start']:.2f} s, "
                  f"tasks {busy:.2f} s; {table['scheduler']})", flush=True)

    loop, cluster = tables["loop"], tables["cluster"]
    same = batch_rows(loop) == batch_rows(cluster)
    s = loop["summary"]
    print()
    print(f"| run | wall (median of {args.rounds}) | of which cluster start | tasks' own time "
          f"(sum) | per asset |")
    print("| --- | ---: | ---: | ---: | ---: |")
    for mode, label in (("loop", "plain loop (workers=0)"),
                        ("cluster", f"LocalCluster, {args.workers} workers")):
        wall = statistics.median(times[mode])
        table = tables[mode]
        busy = sum(r["seconds"] or 0 for r in table["assets"])
        print(f"| {label} | {wall:.2f} s | {table['seconds_start']:.2f} s | {busy:.2f} s | "
              f"{1000 * wall / len(assets):.1f} ms |")
    print()
    print(f"speed-up: {statistics.median(times['loop']) / statistics.median(times['cluster']):.2f}x;"
          f" verdicts: {s['ok']} ok, {s['cracks']} cracks, {s['error']} error, "
          f"{s['crashed']} crashed; tables agree (timings aside): {same}")
    if not args.keep:
        shutil.rmtree(work)
    return 0 if same else 1


def batch_rows(table):
    return [{k: v for k, v in r.items() if k not in batch.TIMING_COLUMNS}
            for r in table["assets"]]


if __name__ == "__main__":  # Dask starts its worker processes by importing this file again
    sys.exit(main())
