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
queue_dirs own-flumes
QUEUE_A=(spheres-25mm-deep)
QUEUE_B=(my-flume cobbles-40mm gravel-12mm)

one() {
  local name=$1 spec sets=(--set numerics.threads=1)
  if [ "$name" = my-flume ]; then
    spec=reference-runs/own-flumes/my-flume.toml; sets+=(--set time.t_end=3.0)
  else
    spec=$KEEP/$name.toml; sets+=(--set numerics.dx=0.0015)
  fi
  run_or_resume "$name" "$spec" "${sets[@]}"
}

queue_script "$0" "$@"
