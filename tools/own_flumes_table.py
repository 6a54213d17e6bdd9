"""The table of docs/validation.md "Flumes of one's own": rough-bed flumes none of Table 1's,
run with the validated recipe and nothing but their geometry (reference-runs/own-flumes.sh):

    python tools/own_flumes_table.py reference-runs/own-flumes/*/

For each run: the bed and depth, U of the SPH against its column model, the steady test, and
k_s fitted to the log law (y from the datum, u* = (g h_w S₀)^½) on the SPH's profile and on the
column model's, each against D."""
import sys
from pathlib import Path

import numpy as np

from flumesph.analysis import fit_ks
from flumesph.column import solve_case
from flumesph.rundir import read_case, read_summary
from flumesph.validation import condition_row


def column_ks(case, surface: float) -> float:
    """k_s of the column model's profile, over the heights the summary's fit uses."""
    col = solve_case(case)
    y, u, dx = col.y_m, col.u_ms, case["numerics.dx"]
    sel = (y > case.roughness_top + dx) & (y < surface - 2 * dx) & (u > 0)
    return fit_ks(y[sel] - case.datum, u[sel], case.shear_velocity(surface - case.datum))


print("| case | D mm | h_d/D | S₀ | h_w mm | h_w/D | Δx mm | window s | wall s | U SPH ± 95 %, m/s | U column | vs column | drift %/s | steady | k_s SPH, mm (/D) | k_s column, mm (/D) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for d in map(Path, sys.argv[1:]):
    s = read_summary(d)
    if s.get("status") != "completed":
        print(f"{d}: not finished ({s.get('status')}, t = {s.get('t_end_s', 0):.2f} s), left out", file=sys.stderr)
        continue
    case, row = read_case(d), condition_row(d)
    D, hw = case["bed.sphere_diameter"], 1e-3 * s["water_depth_mm"]
    ks_col = column_ks(case, hw + case.datum)
    ks = row["fitted_ks_mm"]
    print(
        f"| {case.name} | {1e3 * D:g} | {case['bed.roughness_height'] / D:.2f} | {case['domain.slope']:g} | {1e3 * hw:.1f} | {hw / D:.1f} "
        f"| {row['dx_mm']:g} | {row['window_s'][0]:.2f}-{row['window_s'][1]:.2f} | {row['wall_time_s']:.0f} "
        f"| {row['sph_u_ms']:.4f} ± {row['sph_u_ci_ms']:.4f} | {row['column_u_ms']:.4f} | {row['sph_u_vs_column_pct']:+.1f} % "
        f"| {row['u_drift_pct_per_s']:+.3f} | {'yes' if row['window_steady'] else 'no'} "
        f"| {ks:.1f} ({1e-3 * ks / D:.2f}) | {1e3 * ks_col:.1f} ({ks_col / D:.2f}) |"
        if ks is not None and np.isfinite(ks) else f"| {case.name} | … | k_s not fitted |"
    )
