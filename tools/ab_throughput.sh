#!/bin/bash
# Alternates builds of the Rust throughput example and prints, per build, the force-stage
# seconds (and ms/step) of each run, sorted: on a VM whose speed drifts from minute to
# minute, only alternated runs compare two builds.
#
#   cargo build --release -p flumesph-core --example throughput && cp target/release/examples/throughput /tmp/tp_a
#   (change, rebuild) && cp target/release/examples/throughput /tmp/tp_b
#   tools/ab_throughput.sh REPS STEPS THREADS "PRECISION WALLS" /tmp/tp_a /tmp/tp_b
#   e.g. tools/ab_throughput.sh 5 300 1 "f64 mdbc" /tmp/tp_a /tmp/tp_b
set -euo pipefail
reps=$1 steps=$2 threads=$3 extra=$4
shift 4
for _ in $(seq "$reps"); do
  for bin in "$@"; do
    # shellcheck disable=SC2086
    line=$("$bin" "$threads" "$steps" $extra)
    echo "$(basename "$bin") $(sed -E 's/.*: ([0-9.]+) ms\/step.*forces ([0-9.]+)s.*/\2 \1/' <<<"$line")"
  done
done | sort -k1,1 -k2,2n | awk '{v[$1] = v[$1] " " $2 "s(" $3 " ms/step)"} END {for (k in v) print k ":" v[k]}'
