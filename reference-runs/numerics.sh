# What the reference-run scripts share (sourced by ref15.sh, fast15.sh, defaults.sh and
# own-flumes.sh).
# Their numerics: Wendland C2, shifting 2.0, walls Δx/4 below the line, no density filter.
NUMERICS=(--set 'numerics.kernel="wendland-c2"' --set numerics.shifting=2.0
          --set numerics.wall_offset=0.25 --set 'numerics.density_filter="none"')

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
