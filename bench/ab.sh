#!/bin/bash
# Side-by-side timing of Google Benchmark binaries on a shared, noisy machine: runs each
# binary in turn, ROUNDS times, on one core (taskset -c ${AB_CPU:-1}), each run
# --benchmark_repetitions=7 of one iteration, and prints per benchmark and binary the
# minimum, 25th percentile and median of the real times (the benchmark's unit).
#
#   bench/ab.sh FILTER ROUNDS BINARY...
#   bench/ab.sh 'BM_Eval/method:2/linear:0/points:0' 8 /tmp/old/eval_bench build/bench/eval_bench
set -euo pipefail
if [ $# -lt 3 ]; then
    echo "usage: bench/ab.sh FILTER ROUNDS BINARY..." >&2
    exit 2
fi
filter=$1 rounds=$2
shift 2
for r in $(seq "$rounds"); do
    for b in "$@"; do
        taskset -c "${AB_CPU:-1}" "$b" --benchmark_filter="$filter" --benchmark_min_time=0.000001 \
            --benchmark_repetitions=7 --benchmark_format=csv 2>/dev/null |
            grep '^"BM' | grep -v '_mean"\|_median"\|_stddev"\|_cv"' |
            awk -F, -v b="$b" '{print b, $1, $3}'
    done
done | python3 -c '
import collections, statistics, sys
times = collections.defaultdict(list)
for line in sys.stdin:
    binary, name, t = line.split()
    times[(name, binary)].append(float(t))
for (name, binary), v in sorted(times.items()):
    v.sort()
    print(f"{name} {binary}: min {v[0]:.1f} p25 {v[len(v) // 4]:.1f} median {statistics.median(v):.1f} n={len(v)}")
'
