#!/usr/bin/env bash
# The 1.5 mm paper-protocol reference of issue 5, target 2: a run of many hours, stopped and
# resumed from committed checkpoints.
#
# Condition 1 at the paper's Δx = 1.5 mm with the paper's protocol (uniform start at Table 1's
# 0.28 m/s, predictor-corrector, c0 = 60 m/s, f64, 120 s, statistics over 90-120 s) and the
# numerics of the fast job (Wendland C2, shifting 2.0, walls Δx/4 below the line, no density
# filter): see reference-runs/README.md for why these.
#
#   reference-runs/ref15.sh start    start afresh in runs/ref15 (refuses if it exists)
#   reference-runs/ref15.sh resume   continue runs/ref15; if it is absent, first restore it
#                                    from the committed checkpoint in reference-runs/ref15/
#   reference-runs/ref15.sh stop     SIGTERM the run, wait for its checkpoint, and copy the
#                                    newest checkpoint and the snapshots (every 5 s, ParaView)
#                                    into reference-runs/ref15/ to commit
#   reference-runs/ref15.sh keep     the same copy without stopping the run (its newest
#                                    checkpoint, at most checkpoint_interval = 300 s old)
#   reference-runs/ref15.sh status   simulated time and step of the newest checkpoint
#   reference-runs/ref15.sh paused CMD ...   run CMD with the reference stopped (SIGSTOP), for timings
#
# The run goes on in the background (setsid) and logs to runs/ref15.log; it outlasts the
# time one machine is held, so each stretch of it ends with `stop` and a commit of
# reference-runs/ref15, from which `resume` continues.
set -euo pipefail
cd "$(dirname "$0")/.."
RUN=runs/ref15
KEEP=reference-runs/ref15
# The run imports a frozen copy of the package (runs/refpkg, made at `start` and at a `resume`
# that restores the run), so that rebuilding the tree's extension cannot touch a running
# reference; a checkpoint resumes on any build whose solver configuration is the same.
PKG=runs/refpkg
flumesph() { PYTHONPATH="$PKG" setsid nohup .venv/bin/python -m flumesph "$@" --no-progress >> runs/ref15.log 2>&1 & }
freeze() {
    ls python/flumesph/_core*.so >/dev/null 2>&1 || { echo "no built extension in python/flumesph: run make build first"; exit 2; }
    rm -rf "$PKG"; mkdir -p "$PKG"; cp -r python/flumesph "$PKG/"
}
source reference-runs/numerics.sh
SETS=("${NUMERICS[@]}" --set time.t_end=120.0 --set statistics.start=90.0 --set output.snapshot_interval=5.0)

# the reference's process, as started (`run condition-1 --out runs/ref15`) or resumed (`run runs/ref15`)
MATCH="flumesph run (condition-1 --out )?$RUN"
running() { pgrep -f "$MATCH" >/dev/null; }

newest() { ls "$1"/checkpoint_*.npz 2>/dev/null | sort | tail -n 1 || true; }

keep() {
    mkdir -p "$KEEP"
    cp "$RUN/case.toml" "$KEEP/case.toml"
    rm -f "$KEEP"/checkpoint_*.npz
    cp "$(newest "$RUN/checkpoint")" "$KEEP/"
    cp "$RUN/timeseries.csv" "$KEEP/timeseries.csv" 2>/dev/null || true
    # a finished run's small outputs, so that compare_runs.py can use this folder as the reference
    if finished "$RUN"; then
        cp "$RUN/summary.json" "$RUN/profiles.csv" "$RUN/stats.nc" "$KEEP/"
    fi
    mkdir -p "$KEEP/snapshots"
    cp "$RUN"/snapshots/*.vtp "$RUN"/snapshots/*.pvd "$KEEP/snapshots/" 2>/dev/null || true
    echo "kept $(newest "$KEEP"); commit $KEEP"
}

case "${1:-}" in
start)
    [ -e "$RUN" ] && { echo "$RUN exists: use resume (or remove it)"; exit 2; }
    mkdir -p runs
    freeze
    flumesph run condition-1 --out "$RUN" "${SETS[@]}"
    echo "started, log runs/ref15.log" ;;
resume)
    running && { echo "already running"; exit 0; }
    if [ ! -e "$RUN/case.toml" ]; then
        [ -n "$(newest "$KEEP")" ] || { echo "no $RUN and no checkpoint in $KEEP"; exit 2; }
        mkdir -p "$RUN/checkpoint" "$RUN/snapshots"
        cp "$KEEP/case.toml" "$RUN/case.toml"
        cp "$(newest "$KEEP")" "$RUN/checkpoint/"
        cp "$KEEP"/snapshots/* "$RUN/snapshots/" 2>/dev/null || true
        echo "restored $RUN from $(newest "$KEEP")"
    fi
    [ -d "$PKG/flumesph" ] || freeze
    flumesph run "$RUN" --resume
    echo "resumed, log runs/ref15.log" ;;
stop)
    if running; then
        pkill -TERM -f "$MATCH"
        while running; do sleep 2; done
    fi
    keep ;;
keep)
    keep ;;
status)
    f=$(newest "$RUN/checkpoint"); [ -n "$f" ] || f=$(newest "$KEEP")
    [ -n "$f" ] || { echo "no checkpoint"; exit 2; }
    .venv/bin/python -c "
import json, sys, numpy as np
z = np.load(sys.argv[1]); m = json.loads(z['meta'].tobytes().decode())
r = m['timeseries'][-1]  # time_s, steps, dt_s, depth_averaged_velocity_ms, surface_elevation_m, ...
print(f'{sys.argv[1]}: t = {r[0]:.2f} s of 120, step {m[\"steps\"]}, U = {r[3]:.4f} m/s, surface {1e3 * r[4]:.2f} mm')" "$f"
    running && echo running || echo "not running" ;;
paused)
    shift
    pids=$(pgrep -f "$MATCH" || true)
    [ -n "$pids" ] && kill -STOP $pids
    trap '[ -n "$pids" ] && kill -CONT $pids' EXIT
    "$@" ;;
*)
    sed -n 2,21p "$0"; exit 2 ;;
esac
