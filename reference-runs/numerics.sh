# What the reference-run scripts share (sourced by ref15.sh, fast15.sh, defaults.sh,
# own-flumes.sh, drag-bed-corrected.sh, split.sh and hybrid.sh; the last four take their queue
# commands from here, and those and defaults.sh their folders, queue_dirs).
# Their numerics: Wendland C2, shifting 2.0, walls Δx/4 below the line, no density filter.
NUMERICS=(--set 'numerics.kernel="wendland-c2"' --set numerics.shifting=2.0
          --set numerics.wall_offset=0.25 --set 'numerics.density_filter="none"')

# queue_dirs NAME: the folders and command a queue script's runs use: RUNS=runs/NAME (the runs
# and logs), KEEP=reference-runs/NAME (what `keep` copies), FROZEN the frozen package
# (runs/NAME/frozen unless FROZEN is set; start_queues copies python/ there) and FLUMESPH, the
# flumesph command that runs it
queue_dirs() {
  RUNS=runs/$1
  KEEP=reference-runs/$1
  FROZEN=${FROZEN:-$RUNS/frozen}
  FLUMESPH="env PYTHONPATH=$FROZEN .venv/bin/python -m flumesph"
}

# finished DIR: whether the run in DIR has completed (its summary.json says so)
finished() { grep -q '"status": "completed"' "$1/summary.json" 2>/dev/null; }

# keep_run DIR TO: copy what the tables read (case, summary, time series, profiles, stats.nc,
# surface.nc) from run DIR into TO, with the newest checkpoint of a run that has not finished,
# so that a fresh clone continues it
keep_run() {
  local dir=$1 to=$2 newest
  rm -rf "$to" && mkdir -p "$to"
  cp "$dir"/{case.toml,summary.json,timeseries.csv,profiles.csv,stats.nc,surface.nc} "$to/" 2>/dev/null
  newest=$(ls "$dir"/checkpoint/checkpoint_*.npz 2>/dev/null | tail -1)
  if ! finished "$dir" && [ -n "$newest" ]; then
    mkdir -p "$to/checkpoint"
    cp "$newest" "$to/checkpoint/"
  fi
}

# start_queues SCRIPT: a frozen copy of the package (python/flumesph with its built extension)
# in $FROZEN, so that edits made while the runs go cannot reach one half-way (a module imported
# late, at the first checkpoint, would otherwise be the edited one), then SCRIPT's two queues
# ($QUEUE_A, $QUEUE_B) in the background, logs in $RUNS
start_queues() {
  mkdir -p "$RUNS" && rm -rf "$FROZEN" && cp -r python "$FROZEN" && find "$FROZEN" -name __pycache__ -prune -exec rm -rf {} +
  nohup bash "$1" queue "${QUEUE_A[@]}" > "$RUNS/queue_a.log" 2>&1 &
  nohup bash "$1" queue "${QUEUE_B[@]}" > "$RUNS/queue_b.log" 2>&1 &
  echo "started; logs in $RUNS/queue_{a,b}.log"
}

# run_or_resume NAME SPEC [--set …]: run NAME into $RUNS/NAME from SPEC with the settings, or
# resume it from its checkpoint (the kept one in $KEEP/NAME where the run directory has none);
# nothing where it has finished. Logs its exit and wall time to $RUNS/queue.log.
run_or_resume() {
  local name=$1 spec=$2 dir=$RUNS/$1
  shift 2
  finished "$dir" || finished "$KEEP/$name" && return 0
  if [ ! -d "$dir/checkpoint" ] && [ -d "$KEEP/$name/checkpoint" ]; then
    mkdir -p "$dir" && cp -r "$KEEP/$name/." "$dir/"
  fi
  local t0=$(date +%s)
  if [ -d "$dir/checkpoint" ]; then
    $FLUMESPH run "$dir" --resume --no-progress
  else
    $FLUMESPH run "$spec" --out "$dir" "$@" --no-progress
  fi
  echo "$name: exit $? after $(( $(date +%s) - t0 )) s of wall time" >> "$RUNS/queue.log"
}

# queue_script SCRIPT COMMAND [NAME …]: what a queue script (with its `one NAME`) answers:
# start | queue NAME … | stop | keep | status
queue_script() {
  local script=$1
  shift
  case "${1:-status}" in
    start) start_queues "$script" ;;
    queue) shift; for n in "$@"; do one "$n" || return; done ;;
    stop) pkill -TERM -f "bash $script queue"; pkill -TERM -f "flumesph run.*$RUNS"; sleep 20; keep_runs ;;
    keep) keep_runs ;;
    status)
      for dir in "$RUNS"/*/; do
        python3 -c "import json; s=json.load(open('${dir}summary.json')); print('$dir', s['status'], round(s['t_end_s'],2), 's', s['steps'], 'steps', round(s['wall_time_s']), 's wall')" 2>/dev/null
      done ;;
  esac
}

# keep_runs: keep_run for every run directory in $RUNS (not the frozen package) into $KEEP
keep_runs() { for dir in "$RUNS"/*/; do dir=${dir%/}; [ "$dir" = "$FROZEN" ] || keep_run "$dir" "$KEEP/$(basename "$dir")"; done; }
