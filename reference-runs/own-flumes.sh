#!/usr/bin/env bash
# Issue 35: flumes of a user's own, none of Table 1's, with no --set beyond the geometry (the
# validated recipe), for the table of docs/validation.md "Flumes of one's own":
#   my-flume            reference-runs/own-flumes/my-flume.toml with time.t_end = 3 s (the issue's file, 3 mm)
#   gravel-12mm, spheres-25mm-deep, cobbles-40mm
#                       reference-runs/own-flumes/NAME.toml at Δx = 1.5 mm
# Two one-thread queues (the same bits as any thread count); a frozen copy of the package, as
# in defaults.sh.
#   reference-runs/own-flumes.sh start | stop | keep | status
set -uo pipefail
cd "$(dirname "$0")/.."
source reference-runs/numerics.sh
RUNS=runs/own-flumes
KEEP=reference-runs/own-flumes
FROZEN=$RUNS/frozen
FLUMESPH="env PYTHONPATH=$FROZEN .venv/bin/python -m flumesph"
QUEUE_A=(spheres-25mm-deep)
QUEUE_B=(my-flume cobbles-40mm gravel-12mm)

one() {
  local name=$1 dir=$RUNS/$1 spec sets=(--set numerics.threads=1)
  if [ "$name" = my-flume ]; then
    spec=reference-runs/own-flumes/my-flume.toml; sets+=(--set time.t_end=3.0)
  else
    spec=$KEEP/$name.toml; sets+=(--set numerics.dx=0.0015)
  fi
  finished "$dir" || finished "$KEEP/$name" && return 0
  if [ ! -d "$dir/checkpoint" ] && [ -d "$KEEP/$name/checkpoint" ]; then
    mkdir -p "$dir" && cp -r "$KEEP/$name/." "$dir/"
  fi
  local t0=$(date +%s)
  if [ -d "$dir/checkpoint" ]; then
    $FLUMESPH run "$dir" --resume --no-progress
  else
    $FLUMESPH run "$spec" --out "$dir" "${sets[@]}" --no-progress
  fi
  echo "$name: exit $? after $(( $(date +%s) - t0 )) s of wall time" >> "$RUNS/queue.log"
}

queue() { for n in "$@"; do one "$n" || return; done; }

keep() { for dir in "$RUNS"/*/; do dir=${dir%/}; [ "$dir" = "$FROZEN" ] || keep_run "$dir" "$KEEP/$(basename "$dir")"; done; }

case "${1:-status}" in
  start) start_queues "$0" ;;
  queue) shift; queue "$@" ;;
  stop) pkill -TERM -f "bash $0 queue"; pkill -TERM -f "flumesph run.*$RUNS"; sleep 20; keep ;;
  keep) keep ;;
  status)
    for dir in "$RUNS"/*/; do
      python3 -c "import json; s=json.load(open('${dir}summary.json')); print('$dir', s['status'], round(s['t_end_s'],2), 's', s['steps'], 'steps', round(s['wall_time_s']), 's wall')" 2>/dev/null
    done ;;
esac
