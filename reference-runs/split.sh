#!/usr/bin/env bash
# The drag bed with the split pressure term (numerics.pressure_gradient = "split",
# pressure/hydrostatic_split.rs; numerics.split_margin is a depth in m, here named in
# smoothing lengths h = 1.5 Δx: 2 h where not named, 4.5 mm at Δx = 1.5 mm, 9 mm at 3) against
# the validated numerics, for docs/research.md "Lattice friction over the drag bed":
#   deep-1.5mm   reference-runs/own-flumes/spheres-25mm-deep.toml at 1.5 mm, to 2.5 T (40 s)
#   deep-3mm     the same flume at 3 mm
#   condition-1  condition 1 at 1.5 mm, stopped when converged, window from "steady"
#   condition-8  condition 8 the same way (the validated numerics drift to its cap)
#   resolved-3mm condition 1 over the resolved bed at 3 mm, Smagorinsky, from the drag model's
#                column U, 20 s, statistics 10-20 s (research.md, "The flume's own meter")
# and the split with the shift in the continuity and a margin of 22.5 mm (5 h at 3 mm, 10 h at
# 1.5 mm), not in the queues either:
#   deep-3mm-shiftrho-m5      the deep flume at 3 mm, to 2.5 T
#   condition-1-shiftrho-m5   condition 1 at 1.5 mm, stopped when converged (stopped at 5.7 s)
#   condition-1-shiftrho-m10-6.5s  the same with a margin of 10 h, to 6.5 s
#   deep-1.5mm-shiftrho-m10   the deep flume at 1.5 mm with a margin of 10 h, to 2.5 T (stopped at
#                             14 s, after its drag layer went noisy at 12.2 s; no checkpoint)
#   deep-1.5mm-shiftrho-fourtakas  the same with Fourtakas' density diffusion
#   deep-1.5mm-shiftrho-m5    the deep flume at 1.5 mm, to 2.5 T
#   condition-1-shiftrho-m10, condition-8-shiftrho-m10  conditions 1 and 8 at 1.5 mm, margin 10 h,
#                             stopped when converged, window from "steady"
# and, not in the queues (`split.sh queue NAME`), condition 1 at 3 mm to 10 s (statistics from
# 3 s), whose particle rows come apart under the split:
#   c1-3mm-validated          the validated numerics
#   c1-3mm-m0.5, -m2, -m5     split, margin 0.5, 2, 5 h
#   c1-3mm-fourtakas          split, Fourtakas density diffusion
#   c1-3mm-tv3                split, the transport-velocity shift A = 3 (shifting_speed sound)
#   c1-3mm-tv3-fourtakas      both
#   c1-3mm-shiftrho           split, the shift in the continuity (numerics.shifting_continuity)
#   c1-3mm-noshift            split, no shifting
#   c1-3mm-shiftrho-fourtakas the shift in the continuity and Fourtakas' diffusion
#   c1-3mm-shiftrho-m5        the shift in the continuity, margin 5 h
# Two one-thread queues; a frozen copy of the package, as in defaults.sh.
#   reference-runs/split.sh start | stop | keep | status
set -uo pipefail
cd "$(dirname "$0")/.."
source reference-runs/numerics.sh
queue_dirs split
SPLIT=(--set numerics.pressure_gradient=split)
SHIFTRHO=(--set numerics.shifting_continuity=true --set numerics.split_margin=0.0225)
SHIFTRHO_M5=(--set numerics.shifting_continuity=true --set numerics.split_margin=0.01125)  # 5 h at 1.5 mm
CONVERGED=(--set time.stop=converged --set statistics.start=steady)
QUEUE_A=(deep-1.5mm)
QUEUE_B=(deep-3mm condition-1 condition-8)

one() {
  local name=$1 spec=reference-runs/own-flumes/spheres-25mm-deep.toml sets=(--set numerics.threads=1 "${SPLIT[@]}")
  local h15=(--set numerics.split_margin=0.0045) h3=(--set numerics.split_margin=0.009)  # 2 h at 1.5 and 3 mm
  case $name in
    deep-1.5mm) sets+=("${h15[@]}" --set numerics.dx=0.0015) ;;
    deep-3mm) sets+=("${h3[@]}" --set numerics.dx=0.003) ;;
    condition-1|condition-8) spec=$name; sets+=("${h15[@]}" "${CONVERGED[@]}") ;;
    deep-3mm-shiftrho-m5) sets+=("${SHIFTRHO[@]}" --set numerics.dx=0.003) ;;
    deep-1.5mm-shiftrho-m5) sets+=("${SHIFTRHO_M5[@]}" --set numerics.dx=0.0015) ;;
    deep-1.5mm-shiftrho-m10) sets+=("${SHIFTRHO[@]}" --set numerics.dx=0.0015) ;;
    deep-1.5mm-shiftrho-fourtakas) sets+=("${SHIFTRHO[@]}" --set numerics.density_diffusion=fourtakas --set numerics.dx=0.0015) ;;
    condition-1-shiftrho-m10-6.5s) spec=condition-1; sets+=("${SHIFTRHO[@]}" --set time.t_end=6.5 --set statistics.start=1.9) ;;
    condition-1-shiftrho-m10|condition-8-shiftrho-m10) spec=${name%-shiftrho-m10}; sets+=("${SHIFTRHO[@]}" "${CONVERGED[@]}") ;;
    condition-1-shiftrho-m5) spec=condition-1; sets+=("${SHIFTRHO_M5[@]}" "${CONVERGED[@]}") ;;
    c1-3mm-*) spec=condition-1; sets=(--set numerics.threads=1 --set numerics.dx=0.003 --set time.t_end=10 --set statistics.start=3)
      case $name in
        c1-3mm-validated) ;;
        c1-3mm-m*) sets+=("${SPLIT[@]}" --set numerics.split_margin=$(python3 -c "print(${name#c1-3mm-m} * 0.0045)")) ;;
        c1-3mm-fourtakas) sets+=("${SPLIT[@]}" "${h3[@]}" --set numerics.density_diffusion=fourtakas) ;;
        c1-3mm-tv3) sets+=("${SPLIT[@]}" "${h3[@]}" --set numerics.shifting=3 --set numerics.shifting_speed=sound) ;;
        c1-3mm-shiftrho) sets+=("${SPLIT[@]}" "${h3[@]}" --set numerics.shifting_continuity=true) ;;
        c1-3mm-shiftrho-fourtakas) sets+=("${SPLIT[@]}" "${h3[@]}" --set numerics.shifting_continuity=true --set numerics.density_diffusion=fourtakas) ;;
        c1-3mm-shiftrho-m5) sets+=("${SPLIT[@]}" "${SHIFTRHO[@]}") ;;
        c1-3mm-noshift) sets+=("${SPLIT[@]}" "${h3[@]}" --set numerics.shifting=0) ;;
        c1-3mm-tv3-fourtakas) sets+=("${SPLIT[@]}" "${h3[@]}" --set numerics.shifting=3 --set numerics.shifting_speed=sound --set numerics.density_diffusion=fourtakas) ;;
      esac ;;
    resolved-3mm) spec=condition-1; sets+=("${h3[@]}" --set numerics.dx=0.003 --set bed.model=resolved
      --set turbulence.model=smagorinsky --set initial.velocity=0.2975 --set time.t_end=20 --set statistics.start=10) ;;
  esac
  run_or_resume "$name" "$spec" "${sets[@]}"
}

queue_script "$0" "$@"
