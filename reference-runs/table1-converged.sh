#!/usr/bin/env bash
# Issue 37, item 4: the whole Table 1 at 1.5 mm end to end, each run stopped when its U is
# known (examples/sweeps/table1_converged.toml), 2 workers x 1 thread on a local Dask cluster,
# from a frozen copy of the package (so that edits to python/ do not reach the workers).
#   reference-runs/table1-converged.sh start | keep
# start: runs (or resumes) the sweep under runs/table1-converged, its wall time in
#        runs/table1-converged.time; keep: copies each run's small outputs and the sweep's
#        tables here (reference-runs/table1-converged/), with the newest checkpoint of a run
#        that has not finished, so that `start` on a fresh clone continues it.
set -uo pipefail
cd "$(dirname "$0")/.."
RUNS=runs/table1-converged
KEEP=reference-runs/table1-converged
FROZEN=runs/table1-converged-frozen
case "${1:-}" in
  start)
    if [ ! -d "$FROZEN/flumesph" ]; then mkdir -p "$FROZEN" && cp -r python/flumesph "$FROZEN/"; fi
    if [ ! -d "$RUNS" ] && [ -d "$KEEP" ]; then mkdir -p "$RUNS" && cp -r "$KEEP/." "$RUNS/"; fi
    env PYTHONPATH="$FROZEN" /usr/bin/time -f "%e s" -o "$RUNS.time" -a \
      .venv/bin/python -m flumesph sweep examples/sweeps/table1_converged.toml --workers 2 --threads-per-run 1 --out "$RUNS" --no-progress
    ;;
  keep)
    mkdir -p "$KEEP"
    cp "$RUNS"/sweep.* "$KEEP/" 2>/dev/null
    for d in "$RUNS"/condition-*/; do
      n=$(basename "$d"); mkdir -p "$KEEP/$n"
      for f in case.toml summary.json timeseries.csv profiles.csv; do [ -f "$d/$f" ] && cp "$d/$f" "$KEEP/$n/"; done
      if ! grep -q '"status": "completed"' "$d/summary.json" 2>/dev/null && [ -d "$d/checkpoint" ]; then
        mkdir -p "$KEEP/$n/checkpoint" && cp "$(ls "$d"/checkpoint/checkpoint_*.npz | tail -1)" "$KEEP/$n/checkpoint/"
      fi
    done
    [ -f "$RUNS.time" ] && cp "$RUNS.time" "$KEEP/wall_time.txt"
    ;;
  *) echo "usage: $0 start | keep" >&2; exit 2 ;;
esac
