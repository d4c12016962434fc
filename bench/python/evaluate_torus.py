"""MeshColors.evaluate on the torus of bench/eval_bench.cpp, beside the C++ call on the same points.

The cage is bench/bench_torus.hpp's torus of N x N quads (default N = 1024: 1M faces;
bench/python/torus.py); R = 8 u8 RGB colors of random bytes (67,108,864 colors at N = 1024, far
beyond the caches, as eval_bench's); 2^18 random face points (face, u, v as numpy makes
them: int64 and float64), in random order and sorted by face. Per point set and filter:
Python `MeshColors.evaluate` end to end, and `meshcolors::evaluate` on the points already
packed as FacePoint (BatchOrder::automatic, timed in C++: meshcolors._meshcolors._timing),
interleaved, medians of `--repeats`. Runs with any build of the module (PYTHONPATH selects
it), so two builds compare side by side. Timings, never assertions (docs/performance.md,
"Python (issue 13)").

    PYTHONPATH=build/python python3 bench/python/evaluate_torus.py [--faces-per-side N]
        [--points P] [--repeats R]
"""

import argparse
import statistics
import time

import numpy as np

import meshcolors as mc
from torus import torus
from meshcolors._meshcolors import _timing

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--faces-per-side", type=int, default=1024)
parser.add_argument("--points", type=int, default=1 << 18)
parser.add_argument("--repeats", type=int, default=7)
args = parser.parse_args()

start = time.perf_counter()
cage = torus(args.faces_per_side)
colors = mc.MeshColors.new(cage, resolution=8, dtype="u8", scheme="catmark")
colors.colors[:] = np.random.default_rng(7).integers(0, 256, colors.colors.shape, np.uint8)
setup = time.perf_counter() - start

rng = np.random.default_rng(1)
n = args.points
face = rng.integers(0, cage.num_faces, n)
u, v = rng.random(n), rng.random(n)
order = np.argsort(face, kind="stable")
sets = {"random": (face, u, v), "sorted": (face[order], u[order], v[order])}

print(f"torus {args.faces_per_side}^2 quads, {colors.num_colors} colors x 3 u8 (setup "
      f"{setup:.1f} s), {n} points, medians of {args.repeats}")
# Wall time and the calling thread's CPU time (the evaluation runs on it, without the
# GIL): on a loaded machine the CPU time is the steadier figure. The C++ call's CPU time
# includes _timing's packing of the points into FacePoint (its wall time, from C++, does not).
for name, (f, uu, vv) in sets.items():
    for filter in ("linear", "nearest"):
        py, py_cpu, cpp, cpp_cpu = [], [], [], []
        for _ in range(args.repeats):
            t, c = time.perf_counter(), time.thread_time()
            values = colors.evaluate(f, uu, vv, filter=filter)
            py.append(time.perf_counter() - t)
            py_cpu.append(time.thread_time() - c)
            c = time.thread_time()
            cpp.extend(_timing.evaluate_seconds(colors, f, uu, vv, filter=filter, repeats=1))
            cpp_cpu.append(time.thread_time() - c)
        assert values.shape == (n, 3)
        m = {k: statistics.median(x) * 1e9 / n
             for k, x in dict(py=py, py_cpu=py_cpu, cpp=cpp, cpp_cpu=cpp_cpu).items()}
        print(f"{name:7s} {filter:8s} wall: Python {m['py']:7.1f} C++ {m['cpp']:7.1f} ns/point "
              f"({m['py'] / m['cpp']:4.2f}x)   CPU: Python {m['py_cpu']:7.1f} C++ "
              f"{m['cpp_cpu']:7.1f} ns/point ({m['py_cpu'] / m['cpp_cpu']:4.2f}x)")
