#!/usr/bin/env bash
# The drag bed with the corrected pressure gradient and the transport-velocity shift at A = 3
# ($CORRECTED), against the validated numerics,
# for docs/research.md "Lattice friction over the drag bed" (the short variants of its first
# table: reference-runs/drag-bed-corrected/variants/, each with its case.toml):
#   deep-1.5mm        reference-runs/own-flumes/spheres-25mm-deep.toml at 1.5 mm, corrected
#   deep-3mm          the same flume at 3 mm, corrected
#   deep-3mm-validated  the same flume at 3 mm, validated
#   deep-3mm-a0.3     the same flume at 3 mm, corrected with the transport shift at A = 0.3
#   condition-1       condition 1 at 1.5 mm, corrected
#   condition-8       condition 8 at 1.5 mm, corrected (after the queues: queue condition-8)
# Two one-thread queues; a frozen copy of the package, as in defaults.sh.
#   reference-runs/drag-bed-corrected.sh start | stop | keep | status
set -uo pipefail
cd "$(dirname "$0")/.."
source reference-runs/numerics.sh
queue_dirs drag-bed-corrected
CORRECTED=(--set numerics.pressure_gradient=corrected --set numerics.shifting=3.0 --set numerics.shifting_speed=sound)
QUEUE_A=(deep-1.5mm)
QUEUE_B=(deep-3mm deep-3mm-validated deep-3mm-a0.3 condition-1)

one() {
  local name=$1 spec=reference-runs/own-flumes/spheres-25mm-deep.toml sets=(--set numerics.threads=1)
  case $name in
    deep-1.5mm) sets+=("${CORRECTED[@]}" --set numerics.dx=0.0015) ;;
    deep-3mm) sets+=("${CORRECTED[@]}" --set numerics.dx=0.003) ;;
    deep-3mm-validated) sets+=(--set numerics.dx=0.003) ;;
    deep-3mm-a0.3) sets+=("${CORRECTED[@]}" --set numerics.dx=0.003 --set numerics.shifting=0.3) ;;
    condition-1|condition-8) spec=$name; sets+=("${CORRECTED[@]}") ;;
  esac
  run_or_resume "$name" "$spec" "${sets[@]}"
}

queue_script "$0" "$@"
