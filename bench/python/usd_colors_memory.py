"""Peak memory of meshcolors.usd.read_colors: how many copies of the colors a read holds.

`write` makes mesh colors on the torus of bench/python/torus.py (N x N quads, default
N = 512; R = 8 u8 RGB under Catmull-Clark, fill "checker") and writes them to OUT.usdc;
`read` reads them back onto the same cage and prints the resident set (VmRSS) and its
high-water mark (VmHWM) before and after, from /proc/self/status. Figures, never
assertions (docs/performance.md, "Large batches, paint and `new` from Python").

    PYTHONPATH=build/python python3 bench/python/usd_colors_memory.py write OUT.usdc
    PYTHONPATH=build/python python3 bench/python/usd_colors_memory.py read OUT.usdc
"""

import argparse
import time

import meshcolors as mc
from meshcolors import usd
from torus import torus

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("what", choices=["write", "read"])
parser.add_argument("path")
parser.add_argument("--faces-per-side", type=int, default=512)
args = parser.parse_args()


def memory():
    fields = dict(line.split(":", 1) for line in open("/proc/self/status"))
    return f"VmRSS {fields['VmRSS'].strip()}, VmHWM {fields['VmHWM'].strip()}"


cage = torus(args.faces_per_side)
if args.what == "write":
    colors = mc.MeshColors.new(cage, resolution=8, dtype="u8", scheme="catmark", fill="checker")
    usd.write_colors(colors, args.path)
else:
    print(f"cage: {memory()}")
    t = time.perf_counter()
    back = usd.read_colors(args.path, cage)
    print(f"read_colors: {memory()} ({time.perf_counter() - t:.2f} s, "
          f"{back.colors.nbytes} bytes of colors)")
