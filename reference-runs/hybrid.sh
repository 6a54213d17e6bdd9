#!/usr/bin/env bash
# The hybrid bed (bed.model = "hybrid", physics.md "The hybrid bed": the resolved bed's caps
# above bed.porous_fraction h_d = 5 mm, the drag term in the fluid below them) on condition 1
# at 3 mm, one thread, against the resolved bed's runs in reference-runs/resolved-3mm/
# (docs/research.md, "The hybrid bed"):
#   c1-3mm-smag  the Smagorinsky closure, from the drag model's column U 0.2975 m/s, 20 s,
#                statistics over 10-20 s (as resolved-3mm/condition-1-smag over its first 20 s)
#   c1-3mm-ml    the mixing length from the column start, 20 s, statistics over 10-20 s (as
#                resolved-3mm/condition-1-ml)
#   c1-1.5mm-smag  c1-3mm-smag at 1.5 mm (three particle rows in the layer, one at 3 mm), to
#                12 s, statistics over 6-12 s
#   reference-runs/hybrid.sh start | queue NAME … | stop | keep | status
set -uo pipefail
cd "$(dirname "$0")/.."
source reference-runs/numerics.sh
queue_dirs hybrid
QUEUE_A=(c1-3mm-smag)
QUEUE_B=(c1-3mm-ml)

one() {
  local name=$1 sets=(--set numerics.threads=1 --set bed.model=hybrid --set numerics.dx=0.003 --set time.t_end=20 --set statistics.start=10)
  case $name in
    c1-3mm-smag) sets+=(--set turbulence.model=smagorinsky --set initial.velocity=0.2975) ;;
    c1-3mm-ml) ;;
    c1-1.5mm-smag) sets+=(--set turbulence.model=smagorinsky --set initial.velocity=0.2975 --set numerics.dx=0.0015 --set time.t_end=12 --set statistics.start=6) ;;
  esac
  run_or_resume "$name" condition-1 "${sets[@]}"
}

queue_script "$0" "$@"
