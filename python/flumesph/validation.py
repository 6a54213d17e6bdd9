"""Comparison of condition runs with the paper's measured data (Tables 1-2) and with the
1D column model: the rows of docs/validation.md and of `flumesph validate`."""
from __future__ import annotations

import csv
import io
import math
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from . import analysis as an
from .case import Case
from .column import solve_case
from .output import write_atomic
from .rundir import read_case, read_csv, read_netcdf, read_summary
from .simulation import Simulation

VELOCITY_TARGET_PCT = 7.0  # U against Table 1 (the data's own floor is 5.78 %: docs/validation.md, "The drag constant")
COLUMN_TARGET_PCT = 3.0  # the SPH's U against its 1D column model
DEPTH_TARGET_PCT = 5.0


def bed_stress(case: Case, surface: float) -> tuple[float, float]:
    """(τ_b, h_d): the uniform-flow bed shear stress τ_b = ρ g S₀ (H − h_d), Pa, for the mean
    surface elevation H = `surface` (m above y = 0), and the roughness height h_d (0 without
    the bed drag)."""
    hd = case.roughness_top
    return an.bed_shear_stress(case["fluid.density"], case["domain.gravity"], math.sin(math.atan(case["domain.slope"])), surface, hd), hd


def start_deceleration(case: Case, t: np.ndarray, u: np.ndarray, span: tuple[float, float]) -> float | None:
    """How fast a flume run leaves its column start over `span` (t0, t1), s: −dU/dt from a
    straight-line fit of the depth-averaged velocity `u` (m/s) at times `t` (s), as a share of
    the forcing g sin θ (docs/research.md, "Lattice friction over the drag bed"). The column
    profile is in balance with the closure and the drag, so a deceleration from it is a stress
    the numerics add: 0 is none, 1 a stress as large as the weight's pull. None where the run
    has not reached t1 or holds fewer than 3 samples in the span."""
    t0, t1 = span
    sel = (t >= t0) & (t <= t1)
    if len(t) == 0 or t[-1] < t1 or sel.sum() < 3:
        return None
    forcing = case["domain.gravity"] * math.sin(math.atan(case["domain.slope"]))
    return float(-np.polyfit(t[sel], u[sel], 1)[0] / forcing)


def run_surface(case: Case, summary: dict[str, Any]) -> float:
    """Mean surface elevation of a run, m above y = 0: summary.json's water depth (measured
    from the case's datum) plus the datum; NaN if the run has no depth."""
    return (summary["water_depth_mm"] or math.nan) * 1e-3 + case.datum


def linear_law_error(case: Case, prof: dict[str, np.ndarray], surface: float) -> float | None:
    """RMS over h_d < y < surface − 2Δx of (τ − τ_lin)/τ_b, %, with the uniform-flow law
    τ_lin = τ_b (H − y)/(H − h_d), τ_b = ρ g S₀ (H − h_d) and H the mean surface."""
    tau_b, hd = bed_stress(case, surface)
    dx = case["numerics.dx"]
    y, tau = prof["y_m"], prof["tau_pa"]
    sel = np.isfinite(tau) & (y > hd) & (y < surface - 2 * dx)
    if sel.sum() < 3 or tau_b <= 0:
        return None
    lin = an.linear_shear_stress(y[sel], tau_b, surface, hd)
    return float(100 * np.sqrt(np.mean(((tau[sel] - lin) / tau_b) ** 2)))


def read_profiles(run: Path) -> dict[str, np.ndarray] | None:
    df = read_csv(run, "profiles.csv", columns=("y_m", "u_ms"))
    if df is None:
        return None
    return {c: df[c].to_numpy(dtype=float) for c in df.columns}


def flow_scales(case: Case, summary: dict[str, Any]) -> tuple[float, float, float]:
    """(h_w, H, u*) of a run, m, m, m/s: the water depth above the datum (the summary's, else
    the laid-out depth), the mean surface above y = 0, and the shear velocity for h_w: the
    scales of the report's profiles (Fig. 14) and of the intensity ratios here."""
    wd = summary.get("water_depth_mm")
    h_w = wd * 1e-3 if wd else case["domain.depth"] - case.datum
    return h_w, h_w + case.datum, case.shear_velocity(h_w)


def _read_run(run: Path) -> tuple[Case, dict[str, Any], dict[str, np.ndarray] | None]:
    return read_case(run), read_summary(run), read_profiles(run)


def condition_row(run: str | Path) -> dict[str, Any]:
    """One validation row from a run directory (case.toml, summary.json, profiles.csv)."""
    run = Path(run)
    return _condition_row(run, *_read_run(run))


def _condition_row(run: Path, case: Case, s: dict[str, Any], prof: dict[str, np.ndarray] | None) -> dict[str, Any]:
    col = solve_case(case)
    ref_u = case["reference.mean_velocity"] or math.nan
    surface = run_surface(case, s)
    u = s["depth_averaged_velocity_ms"]
    last = None
    drift = s.get("depth_averaged_velocity_drift_pct_per_s")
    df = read_csv(run, "timeseries.csv", columns=("time_s", "depth_averaged_velocity_ms"))
    if df is not None and len(df):
        if s.get("statistics_start_s") is not None:
            w = df[df["time_s"] >= s["statistics_start_s"]]
            if len(w) > 2 and drift is None:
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
        "sph_u_ci_ms": s.get("depth_averaged_velocity_ci95_ms"),
        "sph_u_vs_column_pct": 100 * (u / col.depth_averaged_velocity_ms - 1) if u is not None else None,
        "window_steady": s.get("window_steady"),
        "u_drift_pct_per_s": drift,
        "u_last_ms": last,
        "column_u_ms": col.depth_averaged_velocity_ms,
        "column_u_error_pct": 100 * (col.depth_averaged_velocity_ms / ref_u - 1),
        "measured_depth_mm": 1e3 * case["reference.depth"] if case["reference.depth"] else None,
        "sph_depth_mm": s["water_depth_mm"],
        "sph_depth_ci_mm": s.get("water_depth_ci95_mm"),
        "sph_sigma_mm": s.get("surface_sigma_mm"),
        "still_sigma_mm": s.get("surface_sigma_still_tank_mm"),
        "measured_sigma_mm": 1e3 * case["reference.surface_sigma"] if case["reference.surface_sigma"] else None,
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


def defaults_markdown(rows: list[dict[str, Any]]) -> str:
    """The table of docs/validation.md "The 8 conditions with the defaults": U ± its 95 %
    interval against Table 1 and the column model, h_w against Table 2 (or Table 1), MSEP,
    fitted k_s, τ against the linear law, σ against Table 2 (and the still-water floor)."""
    head = ("| case | window s | wall s | U SPH ± 95 %, m/s | vs Table 1 | vs column | drift %/s | steady | h_w SPH, mm | vs measured "
            "| MSEP % | k_s fit (T1), mm | τ vs linear RMS % | σ SPH (still), mm | σ Table 2, mm |")
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in rows:
        ci = f" ± {r['sph_u_ci_ms']:.4f}" if r.get("sph_u_ci_ms") is not None else ""
        hci = f" ± {r['sph_depth_ci_mm']:.2f}" if r.get("sph_depth_ci_mm") is not None else ""
        steady = {True: "yes", False: "no", None: "–"}[r.get("window_steady")]
        lines.append(
            f"| {r['case']} | {r['window_s'][0]:.2f}-{r['window_s'][1]:.2f} | {r['wall_time_s']:.0f} | {_f(r['sph_u_ms'], '.4f')}{ci} "
            f"| {_f(r['sph_u_error_pct'], '+.1f')} % | {_f(r['sph_u_vs_column_pct'], '+.1f')} % | {_f(r['u_drift_pct_per_s'], '+.3f')} | {steady} "
            f"| {_f(r['sph_depth_mm'], '.2f')}{hci} | {_f(r['depth_error_pct'], '+.1f')} % | {_f(r['msep_pct'], '.2f')} "
            f"| {_f(r['fitted_ks_mm'], '.1f')} ({r['table1_ks_mm']:.0f}) | {_f(r['tau_linear_rms_pct'], '.1f')} "
            f"| {_f(r['sph_sigma_mm'], '.3f')} ({_f(r['still_sigma_mm'], '.3f')}) | {_f(r['measured_sigma_mm'], '.2f')} |"
        )
    return "\n".join(lines) + "\n"


# the bed models side by side (issue 28: drag term against the resolved bed) ------------------
def stress_budget(run: str | Path, case: Case | None = None, summary: dict[str, Any] | None = None) -> dict[str, np.ndarray] | None:
    """Who carries the shear stress over the bed, from a run's stats.nc (Pa, per height y_m
    above the flume bed). In uniform flow accelerating at a = dU/dt (the window's drift) the
    stress across the level y is what the water above it needs, ρ (g sin θ − a)(H − y), with
    H the mean surface (`need_pa`). The time-mean fields hold three carriers of it: the
    viscous and closure stress ρ (ν + ν_t) ∂u/∂y (`closure_pa`), the resolved Reynolds stress
    −ρ ⟨u′v′⟩ (`resolved_pa`), and the dispersive stress of the mean flow's variation along
    x, −ρ ⟨ũ ṽ⟩ (`dispersive_pa`). What they leave (`rest_pa`) is carried below the
    fields' kernel scale: the particles' own exchange of momentum, a numerical stress; over
    the mean shear ∂ū/∂y (`shear_rate_s`, of u_profile) it is a numerical viscosity. None
    without stats.nc or a surface. `case` and `summary`, where the caller has them, save
    reading case.toml and summary.json again."""
    run = Path(run)
    ds = read_netcdf(run, "stats.nc")
    if ds is None:
        return None
    case = case if case is not None else read_case(run)
    s = summary if summary is not None else read_summary(run)
    H = run_surface(case, s)
    U, drift = s.get("depth_averaged_velocity_ms"), s.get("depth_averaged_velocity_drift_pct_per_s")
    if not math.isfinite(H) or U is None:
        return None
    accel = U * drift / 100.0 if drift is not None and math.isfinite(drift) else 0.0
    rho = case["fluid.density"]
    with ds:
        y = ds.y.values
        u, v = ds.u.values, ds.v.values
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # rows with no fluid (inside the bed, above the surface)
            dispersive = -rho * np.mean((u - np.nanmean(u, axis=1, keepdims=True)) * (v - np.nanmean(v, axis=1, keepdims=True)), axis=1)
        out = {"y_m": y, "closure_pa": ds.tau_profile.values, "resolved_pa": -rho * ds.uv_cov_profile.values, "dispersive_pa": dispersive,
               "shear_rate_s": np.gradient(ds.u_profile.values, y)}
    out["need_pa"] = rho * (case.gravity_vector()[0] - accel) * (H - y)
    out["rest_pa"] = out["need_pa"] - out["closure_pa"] - out["resolved_pa"] - out["dispersive_pa"]
    out["surface_m"], out["acceleration_ms2"] = H, accel
    return out


def stress_shares(run: str | Path, case: Case | None = None, summary: dict[str, Any] | None = None) -> dict[str, float] | None:
    """`stress_budget` over the flow above the bed (h_d + 2Δx < y < H − 2Δx, clear of the
    roughness tops and of the surface): each carrier's share of the needed stress, %
    (closure, resolved, dispersive, rest), the integrals of the profiles over those heights,
    and the rest's viscosity there, Σ rest / (ρ Σ ∂ū/∂y), m²/s (`numerical_viscosity_m2s`)."""
    case = case if case is not None else read_case(Path(run))
    b = stress_budget(run, case, summary)
    if b is None:
        return None
    dx, y = case["numerics.dx"], b["y_m"]
    sel = (y > case.roughness_top + 2 * dx) & (y < b["surface_m"] - 2 * dx)
    sel &= np.isfinite(b["closure_pa"]) & np.isfinite(b["resolved_pa"]) & np.isfinite(b["dispersive_pa"])
    need = float(np.sum(b["need_pa"][sel]))
    if sel.sum() < 3 or need <= 0:
        return None
    out = {k: 100 * float(np.sum(b[f"{k}_pa"][sel])) / need for k in ("closure", "resolved", "dispersive", "rest")}
    out["numerical_viscosity_m2s"] = float(np.sum(b["rest_pa"][sel]) / (case["fluid.density"] * np.sum(b["shear_rate_s"][sel])))
    return out


# Fig. 17's middle separation: the gauge pairs 30 mm apart (the paper's SPH used 0-60 mm).
FIG17_SEPARATION_M = 0.03


def bed_model_row(run: str | Path) -> dict[str, Any]:
    """condition_row and what the bed comparison adds: the bed model, the resolved and
    modelled intensities against Nezu & Nakagawa over 0.2 < y/H < 0.8 (the mean ratio, 1 is
    agreement; y and H as Fig. 14), the surface PDF's skewness and kurtosis, the celerity of
    the surface patterns with its fit (analysis.celerity_fit, as Fig. 16), and Fig. 17's
    extreme at 30 mm (analysis.correlation_extreme) with its spatial lag U τ over the
    separation (1 is a pattern carried at U)."""
    run = Path(run)
    case, s, prof = _read_run(run)
    row = _condition_row(run, case, s, prof)
    _, H, u_star = flow_scales(case, s)
    row["bed"] = case["bed.model"] + (f" ({case['bed.section']})" if case["bed.model"] in ("resolved", "hybrid") else "")
    row["u_star_ms"] = u_star
    row["stress_shares_pct"] = stress_shares(run, case, s)
    for kind, suffix in (("resolved", ""), ("modelled", "_modelled")):
        for comp in ("u", "v"):
            col = f"{comp}_rms{suffix}_ms"
            row[f"{comp}_rms_{kind}_nn"] = an.outer_intensity_ratio(prof["y_m"], prof[col], u_star, H, comp) if prof is not None and col in prof else None
    row.update(skewness=None, kurtosis=None, celerity_ms=None, celerity_peak_to_baseline=None, celerity_verdict="no gauge samples",
               r30_extreme=None, r30_lag_over_separation=None)
    sf = read_netcdf(run, "surface.nc")
    if sf is not None:
        with sf:
            if sf.sizes["time"] >= 10:
                e, x, t = sf.elevation.values, sf.x.values, sf.time.values
                dt = float(np.median(np.diff(t)))
                st = an.surface_statistics(e)
                fit = an.celerity_fit(e, x, dt)
                row.update(skewness=st["skewness"], kurtosis=st["kurtosis"], celerity_ms=fit["celerity_ms"],
                           celerity_peak_to_baseline=fit["peak_to_baseline"], celerity_verdict=fit["verdict"])
                ext = an.correlation_extreme(e, x, dt, FIG17_SEPARATION_M)
                if ext["r_extreme"] is not None:
                    row["r30_extreme"] = ext["r_extreme"]
                    if row["sph_u_ms"]:
                        row["r30_lag_over_separation"] = row["sph_u_ms"] * ext["lag_s"] / ext["separation_m"]
    return row


def _shares(sh: dict[str, float] | None) -> str:
    if sh is None:
        return "–"
    return f"{sh['closure']:.0f} / {sh['resolved'] + sh['dispersive']:.0f} / {sh['rest']:.0f} ({sh['numerical_viscosity_m2s'] * 1e6:.0f})"


def bed_models_markdown(rows: list[dict[str, Any]]) -> str:
    """The table of docs/research.md "The resolved bed": per run, U against Table 1, the log
    law (MSEP, fitted k_s), the intensities against Nezu & Nakagawa (resolved; modelled), σ
    and the PDF's shape against Table 2, the surface patterns' celerity against U, wall time."""
    head = ("| case | bed | closure | Δx mm | window s | wall s | U ± 95 %, m/s | vs Table 1 | drift %/s | MSEP % | k_s fit (T1), mm "
            "| u_rms / N&N: resolved (modelled) | v_rms / N&N: resolved (modelled) | σ SPH (still), mm | σ Table 2, mm | skew, kurt "
            "| celerity, m/s (peak/baseline) | Fig. 17, 30 mm: R extreme (U τ / 30 mm) | stress above the tops, %: closure / resolved / numerical (its ν, mm²/s) |")
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in rows:
        ci = f" ± {r['sph_u_ci_ms']:.4f}" if r.get("sph_u_ci_ms") is not None else ""
        cel = (f"{r['celerity_ms']:.3f}" if r["celerity_ms"] is not None else "none") + (
            f" ({r['celerity_peak_to_baseline']:.1f}×)" if r["celerity_peak_to_baseline"] is not None else "")
        lines.append(
            f"| {r['case']} | {r['bed']} | {r['turbulence']} | {r['dx_mm']:g} | {r['window_s'][0]:.1f}-{r['window_s'][1]:.1f} | {r['wall_time_s']:.0f} "
            f"| {_f(r['sph_u_ms'], '.4f')}{ci} | {_f(r['sph_u_error_pct'], '+.1f')} % | {_f(r['u_drift_pct_per_s'], '+.2f')} "
            f"| {_f(r['msep_pct'], '.1f')} | {_f(r['fitted_ks_mm'], '.1f')} ({r['table1_ks_mm']:.0f}) "
            f"| {_f(r['u_rms_resolved_nn'], '.3f')} ({_f(r['u_rms_modelled_nn'], '.2f')}) | {_f(r['v_rms_resolved_nn'], '.3f')} ({_f(r['v_rms_modelled_nn'], '.2f')}) "
            f"| {_f(r['sph_sigma_mm'], '.3f')} ({_f(r['still_sigma_mm'], '.3f')}) | {_f(r['measured_sigma_mm'], '.2f')} "
            f"| {_f(r['skewness'], '+.2f')}, {_f(r['kurtosis'], '.2f')} | {cel} "
            f"| {_f(r['r30_extreme'], '+.2f')} ({_f(r['r30_lag_over_separation'], '+.2f')}) | {_shares(r['stress_shares_pct'])} |"
        )
    return "\n".join(lines) + "\n"


# agreement of two runs of one case (issue 5's whole-job target) ----------------------------------
def profile_agreement(ref: dict[str, np.ndarray], other: dict[str, np.ndarray], tau_b: float) -> dict[str, float]:
    """How far `other`'s time-averaged profiles lie from `ref`'s, both on the same y bins
    (columns y_m, u_ms, tau_pa of profiles.csv), over the bins where both have fluid:
    depth-averaged u difference (% of ref's), RMS of the u difference (% of ref's depth
    average) and RMS of the τ difference (% of the bed shear stress τ_b, Pa)."""
    y_r, y_o = np.asarray(ref["y_m"]), np.asarray(other["y_m"])
    if y_r.shape != y_o.shape or not np.allclose(y_r, y_o):
        raise ValueError("the two runs' profiles are on different y bins (same case and numerics.dx needed)")
    u_r, u_o = np.asarray(ref["u_ms"], float), np.asarray(other["u_ms"], float)
    t_r, t_o = np.asarray(ref["tau_pa"], float), np.asarray(other["tau_pa"], float)
    both = np.isfinite(u_r) & np.isfinite(u_o)
    if both.sum() < 3:
        raise ValueError("fewer than 3 y bins hold fluid in both runs")
    ubar = float(u_r[both].mean())
    tau_ok = both & np.isfinite(t_r) & np.isfinite(t_o)
    return {
        "u_mean_diff_pct": 100 * (float(u_o[both].mean()) / ubar - 1),
        "u_profile_rms_pct": 100 * float(np.sqrt(np.mean((u_o[both] - u_r[both]) ** 2))) / ubar,
        "tau_profile_rms_pct": 100 * float(np.sqrt(np.mean((t_o[tau_ok] - t_r[tau_ok]) ** 2))) / tau_b,
    }


def run_agreement(ref_dir: Path, other_dir: Path) -> dict[str, float]:
    """`profile_agreement` of two run folders' profiles.csv, with τ_b (`bed_stress`) at the
    reference run's mean surface (`run_surface`), as the validation rows use it."""
    ref_dir, other_dir = Path(ref_dir), Path(other_dir)
    case = read_case(ref_dir)
    tau_b, _ = bed_stress(case, run_surface(case, read_summary(ref_dir)))
    profiles = [read_profiles(d) for d in (ref_dir, other_dir)]
    for d, prof in zip((ref_dir, other_dir), profiles):
        if prof is None:
            raise ValueError(f"{d} has no profiles.csv")
    return profile_agreement(profiles[0], profiles[1], tau_b)


# errors against the exact solutions (shared by `flumesph validate` and the test suite) ---------
def poiseuille_error(sim) -> float:
    """L2 error / u_max of the fluid's u against the transient Poiseuille series, now."""
    case = sim.case
    p = sim.particles()
    f = ~p["is_wall"]
    ex = an.poiseuille_series(p["y"][f], sim.time, case["body_force.x"], case["domain.height"], case["fluid.viscosity"])
    return float(np.sqrt(np.mean((p["u"][f] - ex) ** 2)) / ex.max())


def incline_error(sim) -> float:
    """L2 error / u_max of the fluid's u against the steady laminar incline profile (the
    depth is laid out exactly)."""
    case = sim.case
    p = sim.particles()
    f = ~p["is_wall"]
    H = case["domain.depth"]
    ex = an.incline_profile(p["y"][f], case.gravity_vector()[0], case["fluid.viscosity"], H)
    return float(np.sqrt(np.mean((p["u"][f] - ex) ** 2)) / ex.max())


STILL_WATER_DEPTH_M = 0.05
STILL_WATER_PROBES_Y_M = np.linspace(0.01, 0.04, 7)  # away from the bed (2h = 7.5 mm) and the surface


def hydrostatic_error(sim) -> np.ndarray:
    """|P − ρ₀g(H − y)| / ρ₀g(H − y) at the still-water probes (x = 0.05 m), now."""
    ys = STILL_WATER_PROBES_Y_M
    q = sim.probe(np.full_like(ys, 0.05), ys)
    exact = sim.case["fluid.density"] * 9.81 * (STILL_WATER_DEPTH_M - ys)
    return np.abs(q["p"] - exact) / exact


# Martin & Moyce (1952, Phil. Trans. R. Soc. A 244, 312-324), the collapse of a column a wide and
# 2a high (n² = 2): the surge front Z = x/a against T = t (2g/a)^½, their Tables 2 and 6 as
# tabulated in the Ocellaris CFD code's dam-break plot script (cross-checked there against
# PySPH's digitisation of their Fig. 3 to |ΔZ| ≤ 0.10).
MARTIN_MOYCE_T = np.array([0.41, 0.84, 1.19, 1.43, 1.63, 1.83, 1.98, 2.20, 2.32, 2.51, 2.65, 2.83, 2.98, 3.11, 3.33])
MARTIN_MOYCE_Z = np.array([1.11, 1.22, 1.44, 1.67, 1.89, 2.11, 2.33, 2.56, 2.78, 3.00, 3.22, 3.44, 3.67, 3.89, 4.11])


def _column_width(case) -> float:
    """a, m: the width of the dam break's water column (its first fluid block)."""
    x0, x1 = case["domain.fluid_blocks"][0]["x"]
    return x1 - x0


def dam_break_front(sim) -> float:
    """The surge front now, Z = x/a: the furthest fluid particle plus Δx/2 (its cell's edge),
    over the column's width a (the first fluid block's). The furthest particle, not the
    furthest on the floor: the nose of the surge rides a few Δx above the floor's wall
    particles."""
    p = sim.particles()
    return float((p["x"][~p["is_wall"]].max() + 0.5 * sim.case["numerics.dx"]) / _column_width(sim.case))


def dam_break_fronts(sim) -> tuple[np.ndarray, np.ndarray]:
    """Runs the dam break `sim` through Martin & Moyce's times; returns (T, Z simulated)."""
    case = sim.case
    scale = math.sqrt(2 * case["domain.gravity"] / _column_width(case))
    z = []
    for T in MARTIN_MOYCE_T:
        sim.advance_to(T / scale)
        z.append(dam_break_front(sim))
    return MARTIN_MOYCE_T, np.array(z)


# the validation set (`flumesph validate`) ------------------------------------------------------
def _exact_rows(quick: bool) -> list[dict[str, Any]]:
    rows = []
    sim = Simulation(Case.preset("poiseuille"))
    errs = []
    for t in ((0.1, 0.5) if quick else (0.05, 0.1, 0.2, 0.5, 1.0)):
        sim.advance_to(t)
        errs.append(poiseuille_error(sim))
    rows.append({"check": "Poiseuille, L2 error / u_max (max over times)", "measured": "series solution", "simulated": 100 * max(errs), "unit": "%", "target": "< 3", "pass": max(errs) < 0.03})
    sim = Simulation(Case.preset("incline"))
    sim.advance_to(0.3)
    e = incline_error(sim)
    rows.append({"check": "Laminar incline, L2 error / u_max at 0.3 s", "measured": "exact profile", "simulated": 100 * e, "unit": "%", "target": "< 5", "pass": e < 0.05})
    sim = Simulation(Case.preset("still-water"))
    sim.advance_to(1.0)
    e = float(hydrostatic_error(sim).max())
    rows.append({"check": "Still water, max relative error of P against ρ₀g(H − y) at 1 s", "measured": "hydrostatic", "simulated": 100 * e, "unit": "%", "target": "< 4", "pass": e < 0.04})
    return rows


def run_validation(out: Path, quick: bool = False, conditions=range(1, 9), progress: bool = True) -> list[dict[str, Any]]:
    """Runs the exact-solution checks and the 8 conditions (quick: Δx = 3 mm with the
    resolution-independent drag, from the column profile, 1 s: a smoke test of the pipeline,
    not a steady result; full: the presets as they are, the validated recipe at 1.5 mm, 10-28 s of flow each), writes out/validation.csv
    and out/validation.md, and returns the rows."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rows = _exact_rows(quick)
    for n in conditions:
        case = Case.preset(f"condition-{n}")
        if quick:
            # resolution-independent drag: at Δx = 3 mm it equals the paper's drag at 1.5 mm
            case = case.with_overrides({"numerics.dx": 0.003, "bed.drag_form": "resolution-independent", "initial.velocity": "column", "time.t_end": 1.0, "statistics.start": 0.5, "output.snapshot_interval": 0.5})
        run_dir = out / case.name
        s = Simulation(case, out=run_dir, force=True).run(progress=progress)
        ref_u = case["reference.mean_velocity"]
        u = s["depth_averaged_velocity_ms"]
        rows.append({"check": f"{case.name}: depth-averaged velocity", "measured": ref_u, "simulated": u, "unit": "m/s", "target": f"within {VELOCITY_TARGET_PCT:g} %",
                     "pass": u is not None and abs(u / ref_u - 1) < VELOCITY_TARGET_PCT / 100, "error_pct": None if u is None else 100 * (u / ref_u - 1)})
        col = solve_case(case).depth_averaged_velocity_ms
        rows.append({"check": f"{case.name}: SPH against its column model", "measured": col, "simulated": u, "unit": "m/s", "target": f"within {COLUMN_TARGET_PCT:g} %",
                     "pass": u is not None and abs(u / col - 1) < COLUMN_TARGET_PCT / 100, "error_pct": None if u is None else 100 * (u / col - 1)})
        rows.append({"check": f"{case.name}: column-model velocity", "measured": ref_u, "simulated": col, "unit": "m/s", "target": f"within {VELOCITY_TARGET_PCT:g} %",
                     "pass": abs(col / ref_u - 1) < VELOCITY_TARGET_PCT / 100, "error_pct": 100 * (col / ref_u - 1)})
        ref_h = case["reference.depth"]
        if ref_h and s.get("water_depth_mm") is not None:
            rows.append({"check": f"{case.name}: water depth (geometric surface)", "measured": 1e3 * ref_h, "simulated": s["water_depth_mm"], "unit": "mm", "target": "within 5 %",
                         "pass": abs(s["water_depth_mm"] / (1e3 * ref_h) - 1) < DEPTH_TARGET_PCT / 100, "error_pct": 100 * (s["water_depth_mm"] / (1e3 * ref_h) - 1)})
        if s.get("velocity_msep_pct") is not None:
            rows.append({"check": f"{case.name}: MSEP of the profile against the log law", "measured": "log law (Table 1 k_s, u*)", "simulated": s["velocity_msep_pct"], "unit": "%",
                         "target": "< 1.7 (paper)", "pass": s["velocity_msep_pct"] < 1.7})
    write_tables(rows, out)
    return rows


def write_tables(rows: list[dict[str, Any]], out: Path) -> None:
    cols = ["check", "measured", "simulated", "unit", "error_pct", "target", "pass"]
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=cols)
    w.writeheader()
    for r in rows:
        w.writerow({c: r.get(c) for c in cols})
    write_atomic(out / "validation.csv", buf.getvalue())
    write_atomic(out / "validation.md", table_markdown(rows))


def table_markdown(rows: list[dict[str, Any]]) -> str:
    def f(v):
        if v is None:
            return "–"
        if isinstance(v, bool):
            return "pass" if v else "**miss**"
        if isinstance(v, float):
            return f"{v:.4g}"
        return str(v)

    lines = ["| check | measured | simulated | unit | error % | target | result |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['check']} | {f(r['measured'])} | {f(r['simulated'])} | {r['unit']} | {f(r.get('error_pct'))} | {r['target']} | {f(r['pass'])} |")
    return "\n".join(lines) + "\n"
