#!/usr/bin/env bash
# The 8 laboratory conditions with the defaults (`flumesph run condition-N`, no --set), the
# table of docs/validation.md "The 8 conditions with the defaults". Two queues of one thread
# each (same bits as any thread count), so the two cores hold both; then conditions 1 and 8
# run on to 60 s of flow, for the protocol check of tools/compare_runs.py, and conditions
# 1, 2, 5, 8 run over the resolved bed (issue 28; docs/research.md, "The resolved bed"):
#   N        condition-N as it comes
#   N-60s    the same to 60 s of flow
#   N-resolved        bed.model = resolved with its mixing length, from the column profile,
#                     20 s, statistics from 10 s (U relaxes in ~14 s at 3 mm)
#   N-resolved-smag   the same with the Smagorinsky closure, from rest at the drag model's
#                     column U (uniform), statistics from 8 s (it relaxes in ~4 s at 3 mm)
#   N-...-1mm         the same at Δx = 1 mm
#   N-...-45s         the same to 45 s, statistics from 25 s (where does U settle?)
#   reference-runs/defaults.sh start    start (or continue) both queues in the background
#   reference-runs/defaults.sh stop     SIGTERM the runs (each writes a checkpoint) and copy
#                                       each run's small outputs and newest checkpoint into
#                                       reference-runs/defaults/ to commit
#   reference-runs/defaults.sh status   where each run is
#   THREADS=2 reference-runs/defaults.sh queue NAME   one run on two threads (the same bits)
# A run whose folder is in reference-runs/defaults/ but not under runs/defaults/ is restored
# from there first, so a fresh clone continues it.
set -uo pipefail
cd "$(dirname "$0")/.."
source reference-runs/numerics.sh
# The queues run a frozen copy of the package (python/flumesph with its built extension,
# copied at `start`), so edits made while they run cannot reach a run half-way (a module
# imported late, at the first checkpoint, would otherwise be the edited one).
queue_dirs defaults
QUEUE_A=(1 2 5 8 1-60s 1-resolved-smag 2-resolved-smag 8-resolved-smag 1-resolved)
QUEUE_B=(3 6 4 7 8-60s 5-resolved-smag 1-resolved-smag-1mm 1-resolved-smag-45s 2-resolved-smag-45s)

one() {  # one NAME: a run of the list above to its end (resuming where a checkpoint exists)
  local name=condition-$1 n=${1%%-*} dir=$RUNS/condition-$1 sets=(--set numerics.threads=${THREADS:-1})
  [[ $1 == *-60s ]] && sets+=(--set time.t_end=60)
  if [[ $1 == *-resolved* ]]; then
    sets+=(--set bed.model=resolved --set time.t_end=20)
    if [[ $1 == *-smag* ]]; then
      local u0
      u0=$(PYTHONPATH=$FROZEN .venv/bin/python -c "from flumesph import Case; from flumesph.column import solve_case; print(round(solve_case(Case.preset('condition-$n')).depth_averaged_velocity_ms, 4))")
      sets+=(--set turbulence.model=smagorinsky --set initial.velocity="$u0" --set statistics.start=8)
    else
      sets+=(--set statistics.start=10)
    fi
  fi
  [[ $1 == *-1mm ]] && sets+=(--set numerics.dx=0.001)
  [[ $1 == *-45s ]] && sets+=(--set time.t_end=45 --set statistics.start=25)
  done_() { finished "$1" && { [[ $name != *-60s ]] || grep -Eq '"t_end_s": (59\.9|[6-9][0-9])' "$1/summary.json"; }; }
  done_ "$dir" || done_ "$KEEP/$name" && return 0
  if [ ! -d "$dir/checkpoint" ] && [ -d "$KEEP/$name/checkpoint" ]; then
    mkdir -p "$dir" && cp -r "$KEEP/$name/." "$dir/"
  fi
  # A 60-s run extends the finished default run where its final checkpoint is at hand: the
  # window starts at T either way (statistics.start = min(T, t_end/2)), so it is the same run.
  if [[ $1 == *-60s ]] && [ ! -d "$dir/checkpoint" ] && [ -d "$RUNS/condition-$n/checkpoint" ] && finished "$RUNS/condition-$n"; then
    mkdir -p "$dir" && cp -r "$RUNS/condition-$n/." "$dir/" && rm -rf "$dir/snapshots"
  fi
  local t0=$(date +%s)
  if [ -d "$dir/checkpoint" ]; then
    $FLUMESPH run "$dir" --resume "${sets[@]}" --no-progress
  else
    $FLUMESPH run condition-$n --out "$dir" "${sets[@]}" --no-progress
  fi
  echo "$name: exit $? after $(( $(date +%s) - t0 )) s of wall time" >> "$RUNS/queue.log"
}

queue() { for n in "$@"; do one "$n" || return; done; }

keep() {  # copy what the table needs and what a later `start` resumes from
  for dir in "$RUNS"/condition-*; do
    [ -d "$dir" ] && keep_run "$dir" "$KEEP/$(basename "$dir")"
  done
}

case "${1:-status}" in
  start) start_queues "$0" ;;
  queue) shift; queue "$@" ;;
  stop)
    pkill -TERM -f "bash $0 queue" ; pkill -TERM -f "flumesph run.*$RUNS" ; sleep 20
    keep ;;
  keep) keep ;;
  status)
    for dir in "$RUNS"/condition-*; do
      [ -d "$dir" ] && python3 -c "import json,sys; s=json.load(open('$dir/summary.json')); print('$dir', s['status'], round(s['t_end_s'],2), 's', s['steps'], 'steps', round(s['wall_time_s']), 's wall')" 2>/dev/null
    done ;;
esac
