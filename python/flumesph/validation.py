"""Comparison of condition runs with the paper's measured data (Tables 1-2) and with the
1D column model: the rows of docs/validation.md and of `flumesph validate`."""
from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from .case import Case
from .column import solve_case

VELOCITY_TARGET_PCT = 5.0
DEPTH_TARGET_PCT = 5.0


def linear_law_error(case: Case, prof: dict[str, np.ndarray], surface: float) -> float | None:
    """RMS over h_d < y < surface − 2Δx of (τ − τ_lin)/τ_b, %, with the uniform-flow law
    τ_lin = τ_b (H − y)/(H − h_d), τ_b = ρ g S₀ (H − h_d) and H the mean surface."""
    hd = case["bed.roughness_height"] if case["bed.drag"] else 0.0
    dx = case["numerics.dx"]
    y, tau = prof["y_m"], prof["tau_pa"]
    rho, gx = case["fluid.density"], case.gravity_vector()[0]
    tau_b = rho * gx * (surface - hd)
    sel = np.isfinite(tau) & (y > hd) & (y < surface - 2 * dx)
    if sel.sum() < 3 or tau_b <= 0:
        return None
    lin = tau_b * (surface - y[sel]) / (surface - hd)
    return float(100 * np.sqrt(np.mean(((tau[sel] - lin) / tau_b) ** 2)))


def read_profiles(run: Path) -> dict[str, np.ndarray] | None:
    path = run / "profiles.csv"
    if not path.exists():
        return None
    import pandas as pd

    df = pd.read_csv(path)
    return {c: df[c].to_numpy(dtype=float) for c in df.columns}


def condition_row(run: str | Path) -> dict[str, Any]:
    """One validation row from a run directory (case.toml, summary.json, profiles.csv)."""
    run = Path(run)
    case = Case.from_toml(run / "case.toml")
    s = json.loads((run / "summary.json").read_text())
    col = solve_case(case)
    ref_u = case["reference.mean_velocity"] or math.nan
    prof = read_profiles(run)
    surface = (s["water_depth_mm"] or math.nan) * 1e-3 + case.datum
    u = s["depth_averaged_velocity_ms"]
    last = None
    ts = run / "timeseries.csv"
    drift = None
    if ts.exists():
        import pandas as pd

        df = pd.read_csv(ts)
        w = df[df["time_s"] >= s["statistics_start_s"]]
        if len(w) > 2:
            slope = np.polyfit(w["time_s"], w["depth_averaged_velocity_ms"], 1)[0]
            drift = float(100 * slope / w["depth_averaged_velocity_ms"].mean())
        last = float(df["depth_averaged_velocity_ms"].iloc[-1])
    return {
        "case": case.name,
        "dx_mm": 1e3 * case["numerics.dx"],
        "drag_form": case["bed.drag_form"],
        "turbulence": case["turbulence.model"],
        "t_end_s": s["t_end_s"],
        "window_s": [s["statistics_start_s"], s["t_end_s"]],
        "wall_time_s": s["wall_time_s"],
        "table1_u_ms": ref_u,
        "sph_u_ms": u,
        "sph_u_error_pct": 100 * (u / ref_u - 1) if u is not None else None,
        "u_drift_pct_per_s": drift,
        "u_last_ms": last,
        "column_u_ms": col.depth_averaged_velocity_ms,
        "column_u_error_pct": 100 * (col.depth_averaged_velocity_ms / ref_u - 1),
        "measured_depth_mm": 1e3 * case["reference.depth"] if case["reference.depth"] else None,
        "sph_depth_mm": s["water_depth_mm"],
        "depth_error_pct": s.get("depth_error_pct"),
        "msep_pct": s["velocity_msep_pct"],
        "fitted_ks_mm": s["fitted_ks_mm"],
        "table1_ks_mm": 1e3 * case["reference.hydraulic_roughness"],
        "tau_linear_rms_pct": linear_law_error(case, prof, surface) if prof is not None and math.isfinite(surface) else None,
        "bed_shear_stress_pa": s["bed_shear_stress_pa"],
        "steady_time_s": s["steady_time_s"],
    }


def _f(v: Any, fmt: str) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "–"
    return format(v, fmt)


def markdown(rows: list[dict[str, Any]]) -> str:
    head = ("| case | Δx mm | window s | wall s | U Table 1 | U SPH | err % | drift %/s | U column | err % | h_w meas. mm | h_w SPH mm | err % "
            "| MSEP % | k_s fit mm | k_s T1 mm | τ vs linear RMS % |")
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in rows:
        lines.append(
            f"| {r['case']} | {r['dx_mm']:g} | {r['window_s'][0]:.1f}-{r['window_s'][1]:.1f} | {r['wall_time_s']:.0f} | {r['table1_u_ms']:.2f} | {_f(r['sph_u_ms'], '.3f')} "
            f"| {_f(r['sph_u_error_pct'], '+.1f')} | {_f(r['u_drift_pct_per_s'], '+.2f')} | {r['column_u_ms']:.3f} | {r['column_u_error_pct']:+.1f} "
            f"| {_f(r['measured_depth_mm'], '.1f')} | {_f(r['sph_depth_mm'], '.1f')} | {_f(r['depth_error_pct'], '+.1f')} | {_f(r['msep_pct'], '.2f')} "
            f"| {_f(r['fitted_ks_mm'], '.1f')} | {r['table1_ks_mm']:.0f} | {_f(r['tau_linear_rms_pct'], '.1f')} |"
        )
    return "\n".join(lines) + "\n"
