"""Manifests over bundled data for the batch tests (test_batch*.py): a handful of quick
assets that between them run every stage, and a few broken ones."""

import json
import shutil

import numpy as np

import meshcolors as mc
from conftest import DATA, SHAPES

TEXTURE = DATA / "spot" / "cow_texture.png"
# The image test small and with one view: enough to see cracks, quick on 2 cores.
CRACKCHECK = {"views": 1, "size": 48}


def handful(directory):
    """The assets as a list of manifest entries, with their inputs copied into `directory`
    (so that a test may change them): a bake through UVs with every later stage, procedural
    f32 heights (crack-free), the same cage displaced through its UV-mapped texture (cracks
    along its seams), and Loop triangles."""
    directory.mkdir(parents=True, exist_ok=True)
    for name in ("catmark_cube.obj", "catmark_torus.obj", "catmark_righthanded.obj",
                 "loop_icosahedron.obj"):
        shutil.copy(SHAPES / name, directory / name)
    shutil.copy(TEXTURE, directory / "texture.png")
    # A smooth 64 x 64 height texture: read through UVs, its two sides of a seam disagree.
    y, x = np.mgrid[0:64, 0:64] / 64.0
    mc.write_image(directory / "heights.png",
                   (0.5 + 0.5 * np.sin(2 * np.pi * x) * np.cos(2 * np.pi * y)).astype(np.float32))
    return [
        {"name": "baked", "cage": "catmark_cube.obj", "texture": "texture.png",
         "stages": {"bake": {"resolution": 4},
                    "crackcheck": dict(CRACKCHECK, scale=0.02),
                    "pack": {}, "export": {"format": "glb"}}},
        {"name": "heights", "cage": "catmark_torus.obj",
         "stages": {"new": {"resolution": 8, "fill": "noise", "channels": 1, "dtype": "f32"},
                    "crackcheck": dict(CRACKCHECK, scale=0.05), "pack": {},
                    "export": {"format": "obj"}}},
        {"name": "seams", "cage": "catmark_righthanded.obj", "displacement": "heights.png",
         "stages": {"crackcheck": dict(CRACKCHECK, scale=0.05)}},
        {"name": "triangles", "cage": "loop_icosahedron.obj",
         "stages": {"new": {"resolution": 4, "fill": "checker"}, "pack": {"max_width": 64},
                    "export": {"format": "glb", "all_levels": True}}},
    ]


def write_manifest(path, assets, **top):
    path.write_text(json.dumps(dict(top, assets=assets), indent=1))
    return path


def without_timings(rows, columns):
    return [{k: v for k, v in row.items() if k not in columns} for row in rows]
