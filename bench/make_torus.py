#!/usr/bin/env python3
"""Writes a closed torus of N x N quads as OBJ (bench/bench_torus.hpp's torus_cage: vertex
(x, y) at ((2 + cos b) cos a, (2 + cos b) sin a, sin b), a = 2 pi x / N, b = 2 pi y / N;
face (x, y) has corners (x, y), (x+1, y), (x+1, y+1), (x, y+1), indices wrapping).
With --uvs, face-varying UVs cover the square once: corner (x, y) at (x / N, y / N), the
seams on the square's border (as `bake --texture` needs).
Usage: bench/make_torus.py N OUT.obj [--uvs]   (N = 1024: the 1M-quad torus of
docs/performance.md)
"""
import math
import sys

args = sys.argv[1:]
if len(args) == 1 and args[0] in ("-h", "--help"):
    print(__doc__.strip())
    sys.exit(0)
uvs = "--uvs" in args
args = [a for a in args if a != "--uvs"]
if len(args) != 2 or not args[0].isdigit() or int(args[0]) < 3:
    sys.exit("usage: make_torus.py N OUT.obj [--uvs] (N >= 3)")
n = int(args[0])
with open(args[1], "w") as out:
    out.write(f"# closed torus of {n} x {n} quads (bench/make_torus.py)\n")
    for y in range(n):
        b = 2 * math.pi * y / n
        for x in range(n):
            a = 2 * math.pi * x / n
            r = 2 + math.cos(b)
            out.write(f"v {r * math.cos(a):.7g} {r * math.sin(a):.7g} {math.sin(b):.7g}\n")
    idx = lambda x, y: (y % n) * n + (x % n) + 1
    if not uvs:
        for y in range(n):
            out.write("".join(f"f {idx(x, y)} {idx(x + 1, y)} {idx(x + 1, y + 1)} {idx(x, y + 1)}\n"
                              for x in range(n)))
    else:
        for y in range(n + 1):
            out.write("".join(f"vt {x / n:.9g} {y / n:.9g}\n" for x in range(n + 1)))
        t = lambda x, y: y * (n + 1) + x + 1
        for y in range(n):
            out.write("".join(
                f"f {idx(x, y)}/{t(x, y)} {idx(x + 1, y)}/{t(x + 1, y)} "
                f"{idx(x + 1, y + 1)}/{t(x + 1, y + 1)} {idx(x, y + 1)}/{t(x, y + 1)}\n"
                for x in range(n)))
