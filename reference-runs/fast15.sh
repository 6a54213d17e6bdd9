#!/usr/bin/env bash
# Target 2's whole job at the paper's Δx = 1.5 mm, timed, and then its agreement with the
# reference run ref15 (reference-runs/README.md).
#
#   reference-runs/fast15.sh [NAME [C0 [T_END [START]]]] [--set KEY=VALUE ...]
#
# Defaults: runs/fast15, c0 = 15 m/s, t_end = 9 s, window from 3 s. The job is condition 1
# from the column profile with Verlet and the reference's numerics (Wendland C2, shifting
# 2.0, wall offset 0.25, no density filter), f64, all threads; the whole job is
# `flumesph run` plus `flumesph report`, and its wall seconds are printed. Run it with
# nothing else on the machine (`reference-runs/ref15.sh paused reference-runs/fast15.sh`).
set -euo pipefail
cd "$(dirname "$0")/.."
source reference-runs/numerics.sh
NAME=runs/fast15; C0=15.0; T_END=9.0; START=3.0
for v in NAME C0 T_END START; do
    if [ $# -gt 0 ] && [ "${1#--}" = "$1" ]; then printf -v "$v" %s "$1"; shift; fi
done
t0=$(date +%s.%N)
.venv/bin/flumesph run condition-1 --out "$NAME" --force --no-progress \
    --set 'initial.velocity="column"' --set 'numerics.integrator="verlet"' --set fluid.sound_speed="$C0" \
    "${NUMERICS[@]}" --set time.t_end="$T_END" --set statistics.start="$START" "$@"
t1=$(date +%s.%N)
.venv/bin/flumesph report "$NAME" > /dev/null
t2=$(date +%s.%N)
python3 -c "import sys; a, b, c = map(float, sys.argv[1:]); print(f'whole job {c - a:.0f} s (run {b - a:.0f} s, report {c - b:.0f} s)')" "$t0" "$t1" "$t2"
# the reference: runs/ref15 where it has finished on this machine, else the committed one
REF=
for d in runs/ref15 reference-runs/ref15; do
    if finished "$d"; then REF=$d; break; fi
done
if [ -n "$REF" ]; then
    .venv/bin/python tools/compare_runs.py "$REF" "$NAME"
else
    echo "no finished reference (runs/ref15 or reference-runs/ref15): no comparison"
fi
