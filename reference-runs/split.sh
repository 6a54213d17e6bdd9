#!/usr/bin/env bash
# The drag bed with the split pressure term (numerics.pressure_gradient = "split", margin 2 h,
# pressure/hydrostatic_split.rs) against the validated numerics, for docs/research.md
# "Lattice friction over the drag bed":
#   deep-1.5mm   reference-runs/own-flumes/spheres-25mm-deep.toml at 1.5 mm, to 2.5 T (40 s)
#   deep-3mm     the same flume at 3 mm
#   condition-1  condition 1 at 1.5 mm, stopped when converged, window from "steady"
#   condition-8  condition 8 the same way (the validated numerics drift to its cap)
# Two one-thread queues; a frozen copy of the package, as in defaults.sh.
#   reference-runs/split.sh start | stop | keep | status
set -uo pipefail
cd "$(dirname "$0")/.."
source reference-runs/numerics.sh
RUNS=runs/split
KEEP=reference-runs/split
FROZEN=$RUNS/frozen
FLUMESPH="env PYTHONPATH=$FROZEN .venv/bin/python -m flumesph"
SPLIT=(--set numerics.pressure_gradient=split)
CONVERGED=(--set time.stop=converged --set statistics.start=steady)
QUEUE_A=(deep-1.5mm)
QUEUE_B=(deep-3mm condition-1 condition-8)

one() {
  local name=$1 spec=reference-runs/own-flumes/spheres-25mm-deep.toml sets=(--set numerics.threads=1 "${SPLIT[@]}")
  case $name in
    deep-1.5mm) sets+=(--set numerics.dx=0.0015) ;;
    deep-3mm) sets+=(--set numerics.dx=0.003) ;;
    condition-1|condition-8) spec=$name; sets+=("${CONVERGED[@]}") ;;
  esac
  run_or_resume "$name" "$spec" "${sets[@]}"
}

queue_script "$0" "$@"
