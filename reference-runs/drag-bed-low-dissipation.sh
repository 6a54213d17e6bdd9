#!/usr/bin/env bash
# The drag bed under numerics.scheme = "low-dissipation" (schema.DRAG_BED_LOW_DISSIPATION: the
# corrected pressure gradient with the transport-velocity shift), against the validated numerics,
# for docs/research.md "Lattice friction over the drag bed":
#   deep-1.5mm        reference-runs/own-flumes/spheres-25mm-deep.toml at 1.5 mm, low-dissipation
#   deep-3mm          the same flume at 3 mm, low-dissipation
#   deep-3mm-validated  the same flume at 3 mm, validated
#   condition-1       condition 1 at 1.5 mm, low-dissipation
# Two one-thread queues; a frozen copy of the package, as in defaults.sh.
#   reference-runs/drag-bed-low-dissipation.sh start | stop | keep | status
set -uo pipefail
cd "$(dirname "$0")/.."
source reference-runs/numerics.sh
RUNS=runs/drag-bed-ld
KEEP=reference-runs/drag-bed-ld
FROZEN=$RUNS/frozen
FLUMESPH="env PYTHONPATH=$FROZEN .venv/bin/python -m flumesph"
QUEUE_A=(deep-1.5mm)
QUEUE_B=(deep-3mm deep-3mm-validated condition-1)

one() {
  local name=$1 dir=$RUNS/$1 spec=reference-runs/own-flumes/spheres-25mm-deep.toml sets=(--set numerics.threads=1)
  case $name in
    deep-1.5mm) sets+=(--set numerics.scheme=low-dissipation --set numerics.dx=0.0015) ;;
    deep-3mm) sets+=(--set numerics.scheme=low-dissipation --set numerics.dx=0.003) ;;
    deep-3mm-validated) sets+=(--set numerics.dx=0.003) ;;
    condition-1) spec=condition-1; sets+=(--set numerics.scheme=low-dissipation) ;;
  esac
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
