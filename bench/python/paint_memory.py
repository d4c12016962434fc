"""One paint stroke from Python on a large model, for its peak memory (`/usr/bin/time -v`).

The torus of bench/evaluate_torus.py (N x N quads, default N = 1024: 1M faces) at resolution
R (default 4: 16,777,216 u8 RGB colors at N = 1024) under Catmull-Clark, its paint index of
`--kind` ('block': BlockPointIndex, the default of MeshColors.paint_index; 'points':
PointIndex; 'default': whatever the module's paint_index builds without a kind, so that a
build before the kind argument runs too; 'none': no index and no stroke, for the peak of
making the colors alone), one stroke of radius 0.05 along the outer equator.
Prints the index's size where the module reports it, the colors the stroke reached and the
seconds of each step; the peak RSS comes from the command around it:

    /usr/bin/time -v env PYTHONPATH=build/python python3 bench/python/paint_memory.py \
        [--faces-per-side N] [--resolution R] [--kind block|points|default|none]
"""

import argparse
import time

import numpy as np

import meshcolors as mc
from torus import torus

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--faces-per-side", type=int, default=1024)
parser.add_argument("--resolution", type=int, default=4)
parser.add_argument("--kind", default="block", choices=["block", "points", "default", "none"])
args = parser.parse_args()

t = time.perf_counter()
cage = torus(args.faces_per_side)
colors = mc.MeshColors.new(cage, resolution=args.resolution, dtype="u8", scheme="catmark",
                           fill="checker")
print(f"cage and colors: {colors.num_colors} colors, {time.perf_counter() - t:.1f} s")
if args.kind == "none":
    raise SystemExit(0)
t = time.perf_counter()
if args.kind == "default":
    index = colors.paint_index(scheme="catmark")
else:
    index = colors.paint_index(scheme="catmark", kind=args.kind)
size = getattr(index, "memory_bytes", None)
print(f"index ({getattr(index, 'kind', 'points')}): {time.perf_counter() - t:.1f} s"
      + (f", {size / 1e6:.1f} MB" if size is not None else ""))
# The outer equator (radius 3 in the cage; the limit surface lies slightly inside it).
angles = np.linspace(0.0, 0.2, 5)
polyline = np.stack([2.99 * np.cos(angles), 2.99 * np.sin(angles), np.zeros_like(angles)], axis=1)
t = time.perf_counter()
change, undo = colors.stroke(index, polyline, radius=0.05, value=[1.0, 0.0, 0.0])
print(f"stroke: {change['stamps']} stamps, {len(change['colors'])} colors, "
      f"{time.perf_counter() - t:.2f} s")
