"""07: run a batch of assets on Dask.

A pipeline validates and converts a library of assets before a render. A manifest lists
them: each a cage, its inputs and the stages to run (bake or new, crackcheck, pack,
export). meshcolors.batch runs one task per asset on Dask's distributed scheduler (here a
LocalCluster of 2 worker processes on this machine; a scheduler address for a real
cluster), gathers one row per asset into a table, and keeps a ledger so that a rerun only
runs what changed. Without dask.distributed installed the same manifest runs in a plain
loop (workers=0). `meshcolors batch MANIFEST --out DIR` is the same from the shell.

    PYTHONPATH=build/python python3 examples/python/07_batch.py
"""

import json
import os
import pathlib

from meshcolors import batch

DATA = pathlib.Path(os.environ.get("MESHCOLORS_DATA_DIR",
                                   pathlib.Path(__file__).resolve().parents[2] / "data"))
SHAPES = DATA / "opensubdiv-shapes"
OUT = pathlib.Path("batch_example")


def main():
    # The manifest: paths relative to the manifest's own directory (absolute here); the
    # defaults apply to every asset; each stage's options are its Python function's.
    manifest = {
        "version": 1,
        "defaults": {"stages": {"crackcheck": {"scale": 0.02, "views": 1, "size": 64}}},
        "assets": [
            # A texture baked into mesh colors through the cage's UVs, crack-checked as a
            # displacement, packed and exported as glTF.
            {"name": "cow", "cage": str(DATA / "spot" / "cow.obj"),
             "texture": str(DATA / "spot" / "cow_texture.png"),
             "stages": {"bake": {"resolution": 2}, "crackcheck": {"views": 0}, "pack": {},
                        "export": {"format": "glb"}}},
            # Procedural heights on two Catmull-Clark cages (the scheme from the file name).
            {"cage": str(SHAPES / "catmark_torus.obj"),
             "stages": {"new": {"resolution": 8, "fill": "noise", "channels": 1,
                                "dtype": "f32"}}},
            {"cage": str(SHAPES / "catmark_helmet.obj"),
             "stages": {"new": {"resolution": 4, "fill": "noise", "channels": 1,
                                "dtype": "f32"}, "export": {"format": "obj"}}},
            # A file that is not there: its row says so; the other assets are not stopped.
            {"cage": str(SHAPES / "catmark_missing.obj"), "stages": {"crackcheck": None,
                                                                     "new": {"resolution": 2}}},
        ],
    }
    OUT.mkdir(exist_ok=True)
    path = OUT / "assets.json"
    path.write_text(json.dumps(manifest, indent=1))

    try:
        import distributed  # noqa: F401
        workers = 2
    except ImportError:
        workers = 0  # the same manifest, in one process

    def progress(done, total, row):
        print(f"  {done}/{total} {row['name']}: {row['verdict']}")

    print(f"first run, workers={workers}:")
    table = batch.run_batch(path, OUT / "out", workers=workers, progress=progress,
                            force=True)
    print(f"{table['seconds']:.1f} s on {table['scheduler']}")
    for row in table["assets"]:
        figures = (f"{row['faces']} faces, {row['colors']} colors, max gap {row['max_gap']:.2g}"
                   if row["verdict"] == "ok" else row["error"])
        print(f"  {row['name']:14} {row['verdict']:7} {figures}")
    rows = {row["name"]: row for row in table["assets"]}
    assert rows["cow"]["verdict"] == "ok" and rows["cow"]["atlas_width"] > 0
    assert rows["catmark_missing"]["verdict"] == "error"
    assert all(rows[n]["watertight"] for n in ("cow", "catmark_torus", "catmark_helmet"))

    # Nothing changed: every finished asset comes from the ledger (the missing file is
    # tried again: errors are never cached).
    again = batch.run_batch(path, OUT / "out", workers=workers)
    print("second run:", ", ".join(f"{r['name']} {'cached' if r['cached'] else 'ran'}"
                                   for r in again["assets"]))
    assert [r["cached"] for r in again["assets"]] == [True, True, True, False]
    print(f"table: {OUT / 'out' / 'results.csv'}")


if __name__ == "__main__":  # Dask starts its worker processes by importing this file again
    main()
