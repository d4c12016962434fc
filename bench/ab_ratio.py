#!/usr/bin/env python3
"""Ratios of two benchmarks measured in the same process, round after round.

On a shared machine whose speed changes from minute to minute, the time of one benchmark
says little, but the ratio of two benchmarks that ran a second apart in the same process
still means something. Each round runs every binary once (one core, 7 repetitions of one
iteration each, the benchmarks matching FILTER); per round and binary, the ratio of the
medians of A and B for each pair A/B; printed: each pair's and binary's ratios over the
rounds (min, 25th percentile, median). A binary lacking a benchmark skips its pairs.

    bench/ab_ratio.py ROUNDS FILTER A/B [A/B ...] -- BINARY...
    bench/ab_ratio.py 8 'BM_Eval/method:2/linear:./points:0' \\
        BM_Eval/method:2/linear:0/points:0/BM_Eval/method:2/linear:1/points:0 -- build/bench/eval_bench

(A pair is the two benchmark names joined by "/" where the second begins with "BM_".)
"""
import csv
import io
import os
import statistics
import subprocess
import sys


def medians(binary, pattern):
    out = subprocess.run(
        ["taskset", "-c", os.environ.get("AB_CPU", "1"), binary, "--benchmark_filter=" + pattern,
         "--benchmark_min_time=0.000001", "--benchmark_repetitions=7",
         "--benchmark_report_aggregates_only=true", "--benchmark_format=csv"],
        check=True, capture_output=True, text=True).stdout
    rows = csv.reader(io.StringIO(out[out.index('name,'):]))
    next(rows)
    return {r[0][:-len("_median")]: float(r[2]) for r in rows if r[0].endswith("_median")}


def main():
    if "--" not in sys.argv or len(sys.argv) < 6:
        sys.exit(__doc__)
    cut = sys.argv.index("--")
    rounds, pattern = int(sys.argv[1]), sys.argv[2]
    pairs = [tuple(p.split("/BM_", 1)) for p in sys.argv[3:cut]]
    pairs = [(a, "BM_" + b) for a, b in pairs]
    binaries = sys.argv[cut + 1:]
    ratios = {(pair, binary): [] for pair in pairs for binary in binaries}
    for _ in range(rounds):
        for binary in binaries:
            m = medians(binary, pattern)
            for a, b in pairs:
                if a in m and b in m:
                    ratios[((a, b), binary)].append(m[a] / m[b])
    for ((a, b), binary), v in ratios.items():
        if not v:
            continue
        v.sort()
        print(f"{a} / {b}, {binary}: min {v[0]:.3f} p25 {v[len(v) // 4]:.3f} "
              f"median {statistics.median(v):.3f} n={len(v)}")


main()
