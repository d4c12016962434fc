"""The torus of bench/bench_torus.hpp as a meshcolors.Cage, for the Python benchmarks.

torus_cage(n, n): vertex (x, y) at ((2 + cos b) cos a, (2 + cos b) sin a, sin b),
a = 2 pi x / n, b = 2 pi y / n; face (x, y) with corners (x, y), (x+1, y), (x+1, y+1),
(x, y+1), indices wrapping. n = 1024: the 1M-quad torus of docs/performance.md.
"""

import numpy as np

import meshcolors as mc


def torus(n: int) -> mc.Cage:
    y, x = np.divmod(np.arange(n * n), n)
    a, b = 2 * np.pi * x / n, 2 * np.pi * y / n
    positions = np.stack([(2 + np.cos(b)) * np.cos(a), (2 + np.cos(b)) * np.sin(a), np.sin(b)],
                         axis=1).astype(np.float32)

    def vid(i, j):
        return (j % n) * n + (i % n)
    corners = np.stack([vid(x, y), vid(x + 1, y), vid(x + 1, y + 1), vid(x, y + 1)], axis=1)
    return mc.Cage.from_arrays(positions, np.full(n * n, 4, np.uint32),
                               corners.reshape(-1).astype(np.uint32), name="torus")
