"""`flumesph report DIR`: DIR/report/index.html with one PNG per paper figure that the run
supports (7, 8, 9, 10, 11, 14, 15, 16, 17) and a table of the run's numbers beside the
measured ones. Self-contained: the page and its images open offline."""
from __future__ import annotations

import html
import json
import math
from pathlib import Path

import numpy as np

from . import analysis as an, measured as ms
from .column import solve_case
from .errors import OutputError
from .figures import html_page, matplotlib_pyplot, save_figure
from .output import write_atomic
from .rundir import read_case, read_csv, read_netcdf, read_snapshot, read_summary
from .simulation import still_tank_sigma
from .surface import LATTICE_NOISE_FACTOR
from .validation import bed_stress, flow_scales, run_agreement, stress_budget, stress_shares



class Run:
    """The files of a run directory, loaded on demand."""

    def __init__(self, directory: Path):
        self.dir = Path(directory)
        self.case = read_case(self.dir)
        self.summary = read_summary(self.dir)

    def csv(self, name):
        return read_csv(self.dir, name)

    def nc(self, name):
        return read_netcdf(self.dir, name)

    def gauges(self, min_samples: int = 10):
        """surface.nc if it holds enough samples for statistics, else None."""
        sf = self.nc("surface.nc")
        return sf if sf is not None and sf.sizes["time"] >= min_samples else None

    def last_snapshot(self):
        snaps = sorted((self.dir / "snapshots").glob("particles_*.vtp"))
        return read_snapshot(snaps[-1]) if snaps else None


def _u_star(run: Run) -> float:
    return flow_scales(run.case, run.summary)[2]


def _surface(run: Run) -> float:
    return flow_scales(run.case, run.summary)[1]


def fig07(run, plt, path):
    ts = run.csv("timeseries.csv")
    if ts is None or len(ts) < 2:
        return None
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(ts["time_s"], ts["depth_averaged_velocity_ms"], label="SPH, depth-averaged")
    other = getattr(run, "other", None)
    if other is not None and other.csv("timeseries.csv") is not None:
        ots = other.csv("timeseries.csv")
        ax.plot(ots["time_s"], ots["depth_averaged_velocity_ms"], color="0.4", lw=0.9, label=f"compared: {other.dir.name}")
    s = run.summary
    if s.get("statistics_start_s") is not None:
        ax.axvspan(s["statistics_start_s"], s["t_end_s"], color="0.9", label="statistics window")
    if s.get("steady_time_s"):
        ax.axvline(s["steady_time_s"], color="k", ls=":", label=f"steady (±{100 * run.case['statistics.steady_tolerance']:g} % over {run.case['statistics.steady_window']:g} s)")
    ref = run.case["reference.mean_velocity"]
    if ref > 0:
        ax.axhline(ref, color="C3", ls="--", label="measured U (Table 1)")
    try:
        ax.axhline(solve_case(run.case).depth_averaged_velocity_ms, color="C1", ls=":", label="1D column model")
    except (ValueError, RuntimeError):
        pass
    U, ci = s.get("depth_averaged_velocity_ms"), s.get("depth_averaged_velocity_ci95_ms")
    if U is not None and ci is not None and s.get("statistics_start_s") is not None:
        ax.fill_between([s["statistics_start_s"], s["t_end_s"]], U - ci, U + ci, color="C0", alpha=0.3, label=f"window mean ± 95 % ({U:.4f} ± {ci:.4f} m/s)")
    ax.set(xlabel="t (s)", ylabel="U (m/s)", title="Fig. 7: depth-averaged velocity")
    ax.legend(fontsize=8)
    return save_figure(fig, path)


def fig08(run, plt, path):
    prof = run.csv("profiles.csv")
    if prof is None:
        return None
    c = run.case
    y0 = c.datum
    fig, ax = plt.subplots(figsize=(4.5, 5))
    ax.plot(prof["u_ms"], (prof["y_m"] - y0) * 1e3, "o", ms=3, label="SPH, time-averaged")
    other = getattr(run, "other", None)
    if other is not None and other.csv("profiles.csv") is not None:
        op = other.csv("profiles.csv")
        ax.plot(op["u_ms"], (op["y_m"] - other.case.datum) * 1e3, "x", ms=3, color="0.4", label=f"compared: {other.dir.name}")
    if "column_u_ms" in prof:
        ax.plot(prof["column_u_ms"], (prof["y_m"] - y0) * 1e3, "-", label="1D column model")
    ks = c["reference.hydraulic_roughness"]
    us = _u_star(run)
    if ks > 0 and us > 0:
        y = np.linspace(max(1e-3, c["bed.roughness_height"] - y0), _surface(run) - y0, 50)
        ax.plot(an.log_law(y, us, ks), y * 1e3, "--", label=f"log law (k_s = {ks * 1e3:g} mm, u* = {us:.3f} m/s)")
    if c.sphere_bed:
        ax.axhline((c["bed.roughness_height"] - y0) * 1e3, color="0.6", lw=0.8, label="sphere tops")
    ax.set(xlabel="u (m/s)", ylabel="y above the datum (mm)", title="Fig. 8: velocity profile")
    ax.legend(fontsize=7)
    return save_figure(fig, path)


def _draw_bed(ax, case) -> None:
    """The resolved bed's circles (bed.model = "resolved"), or the hybrid bed's caps over its
    porous layer (shaded), on an x-y figure in mm."""
    if case["bed.model"] not in ("resolved", "hybrid"):
        return
    L, D, hd = case["domain.length"], case["bed.sphere_diameter"], case["bed.roughness_height"]
    n = max(1, round(L / D))
    r = 0.5 * D if case["bed.section"] == "centreline" else math.sqrt(0.25 * D * D - (0.25 * D) ** 2)
    t = np.linspace(0.0, 2 * math.pi, 120)
    floor = -math.inf  # the circles whole; a hybrid bed's caps stop at its porous layer
    if case["bed.model"] == "hybrid":
        floor = case["bed.porous_fraction"] * hd
        ax.axhspan(0.0, 1e3 * floor, color="0.85", lw=0, label="porous layer (drag)")
    for k in range(n):
        ax.fill(1e3 * ((k + 0.5) * L / n + r * np.cos(t)), 1e3 * np.maximum(hd - 0.5 * D + r * np.sin(t), floor), color="0.55", lw=0)
    ax.set_ylim(bottom=0.0)


def fig09(run, plt, path):
    st = run.nc("stats.nc")
    snap = run.last_snapshot()
    if st is None and snap is None:
        return None
    fig, axes = plt.subplots(2, 1, figsize=(7, 5.5))
    if st is not None:
        cs = axes[0].contourf(st.x * 1e3, st.y * 1e3, st.u, levels=20)
        fig.colorbar(cs, ax=axes[0], label="mean u (m/s)")
        axes[0].set(ylabel="y (mm)", title="Fig. 9: time-mean u")
        _draw_bed(axes[0], run.case)
    if snap is not None:
        fl = snap["is_wall"] == 0
        sc = axes[1].scatter(snap["points"][fl, 0] * 1e3, snap["points"][fl, 1] * 1e3, c=snap["p"][fl], s=2, cmap="viridis")
        fig.colorbar(sc, ax=axes[1], label="p (Pa)")
        axes[1].set(xlabel="x (mm)", ylabel="y (mm)", title=f"instantaneous pressure, t = {snap['time']:.2f} s")
        _draw_bed(axes[1], run.case)
    return save_figure(fig, path)


def fig10(run, plt, path):
    prof = run.csv("profiles.csv")
    if prof is None:
        return None
    c = run.case
    H = _surface(run)
    tau_b, hd = bed_stress(c, H)
    if tau_b <= 0:
        return None
    fig, ax = plt.subplots(figsize=(4.5, 5))
    ax.plot(prof["tau_pa"] / tau_b, prof["y_m"] / H, "o", ms=3, label="SPH, laminar + SPS, time-averaged")
    other = getattr(run, "other", None)
    if other is not None and other.csv("profiles.csv") is not None:
        op = other.csv("profiles.csv")
        ax.plot(op["tau_pa"] / tau_b, op["y_m"] / H, "x", ms=3, color="0.4", label=f"compared: {other.dir.name}")
    b = stress_budget(run.dir, run.case, run.summary)
    if b is not None:  # the carriers the closure's τ leaves out (validation.stress_budget)
        ax.plot((b["resolved_pa"] + b["dispersive_pa"]) / tau_b, b["y_m"] / H, "-", lw=1, label="resolved −ρ⟨u′v′⟩ + dispersive")
        ax.plot(b["rest_pa"] / tau_b, b["y_m"] / H, "--", lw=1, label="rest: numerical (pressure term, sub-kernel)")
        if abs(b["acceleration_ms2"]) > 0.01 * c.gravity_vector()[0]:
            above = b["y_m"] >= hd
            ax.plot(b["need_pa"][above] / tau_b, b["y_m"][above] / H, ":", color="k", lw=1, label=f"needed while U changes at {b['acceleration_ms2']:+.4f} m/s²")
    y = np.linspace(hd, H, 20)
    ax.plot(an.linear_shear_stress(y, tau_b, H, hd) / tau_b, y / H, "-", label="τ_b (H − y)/(H − h_d)")
    ax.set(xlabel="τ / τ_b", ylabel="y / H", title=f"Fig. 10: shear stress (τ_b = {tau_b:.2f} Pa)")
    ax.legend(fontsize=7)
    return save_figure(fig, path)


def fig11(run, plt, path):
    st = run.nc("stats.nc")
    if st is None:
        return None
    fig, ax = plt.subplots(figsize=(7, 3))
    cs = ax.contourf(st.x * 1e3, st.y * 1e3, st.tau, levels=20, cmap="magma")
    fig.colorbar(cs, ax=ax, label="mean τ (Pa)")
    ax.set(xlabel="x (mm)", ylabel="y (mm)", title="Fig. 11: time-mean shear stress")
    _draw_bed(ax, run.case)
    return save_figure(fig, path)


def fig14(run, plt, path):
    prof = run.csv("profiles.csv")
    us = _u_star(run)
    if prof is None or us <= 0:
        return None
    H = _surface(run)
    fig, ax = plt.subplots(figsize=(4.5, 5))
    ax.plot(prof["u_rms_ms"] / us, prof["y_m"] / H, "o", ms=3, label="U_rms/u*, SPH")
    ax.plot(prof["v_rms_ms"] / us, prof["y_m"] / H, "s", ms=3, label="V_rms/u*, SPH")
    if "u_rms_modelled_ms" in prof and np.isfinite(prof["u_rms_modelled_ms"]).any():
        # what the closure's stress stands for (Bradshaw a₁ = 0.3, N&N anisotropy), apart
        ax.plot(prof["u_rms_modelled_ms"] / us, prof["y_m"] / H, "^", ms=3, mfc="none", color="C3", label="U_rms/u*, MODELLED (closure)")
        ax.plot(prof["v_rms_modelled_ms"] / us, prof["y_m"] / H, "v", ms=3, mfc="none", color="C4", label="V_rms/u*, MODELLED (closure)")
    y = np.linspace(0, H, 50)
    nu, nv = an.nezu_nakagawa(y, H)
    ax.plot(nu, y / H, "-", label="2.30 exp(−y/H)")
    ax.plot(nv, y / H, "--", label="1.27 exp(−y/H)")
    ax.set(xlabel="turbulence intensity / u*", ylabel="y / H", title="Fig. 14: turbulence intensities")
    ax.legend(fontsize=7)
    return save_figure(fig, path)


def fig15(run, plt, path):
    sf = run.gauges()
    if sf is None:
        return None
    s = an.surface_statistics(sf.elevation.values)
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.bar(s["pdf_x_m"] * 1e3, s["pdf"] * 1e-3, width=(s["pdf_x_m"][1] - s["pdf_x_m"][0]) * 1e3, alpha=0.6, label="SPH")
    ax.plot(s["pdf_x_m"] * 1e3, s["gauss_pdf"] * 1e-3, "k-", label=f"Gaussian, σ = {s['gauss_sigma_m'] * 1e3:.3f} mm")
    ax.set(xlabel="h' (mm)", ylabel="PDF (1/mm)", title="Fig. 15: water-surface fluctuation")
    ax.legend(fontsize=8)
    return save_figure(fig, path)


def fig16(run, plt, path):
    sf = run.gauges()
    if sf is None:
        return None
    h = an.fluctuations(sf.elevation.values)  # less each gauge's line in time
    t, x = sf.time.values, sf.x.values
    fig, ax = plt.subplots(figsize=(6, 4))
    m = ax.pcolormesh(x * 1e3, t, h * 1e3, shading="auto", cmap="RdBu_r")
    fig.colorbar(m, ax=ax, label="h' (mm)")
    U = run.summary.get("depth_averaged_velocity_ms")
    if U:
        ax.plot(x * 1e3, t[0] + (x - x[0]) / U, "k--", label=f"slope of U = {U:.3f} m/s")
        ax.set_ylim(t[0], t[-1])
        ax.legend(fontsize=8, loc="upper left")
    fit = celerity_of(run)
    if fit["celerity_ms"] is not None:
        label = f"celerity {fit['celerity_ms']:.3f} m/s (peak {fit['peak_to_baseline']:.1f}× baseline, r² {fit['r2']:.2f})"
    else:
        label = "no travelling pattern"
    ax.set(xlabel="x (mm)", ylabel="t (s)", title=f"Fig. 16: space-time h' ({label})")
    ax.title.set_fontsize(9)
    return save_figure(fig, path)


def celerity_of(run) -> dict:
    """analysis.celerity_fit on the run's gauges (separations up to 60 mm, as Fig. 17)."""
    sf = run.gauges()
    if sf is None:
        return {"celerity_ms": None, "verdict": "no gauge samples"}
    t = sf.time.values
    return an.celerity_fit(sf.elevation.values, sf.x.values, float(np.median(np.diff(t))), max_separation=0.06)


def fig17(run, plt, path):
    sf = run.gauges()
    U = run.summary.get("depth_averaged_velocity_ms")
    if sf is None or not U:
        return None
    e, x = an.fluctuations(sf.elevation.values), sf.x.values
    dt = float(np.median(np.diff(sf.time.values)))
    fig, ax = plt.subplots(figsize=(6, 3.8))
    for sep in (0.0, 0.0075, 0.015, 0.03, 0.045, 0.06):
        j = int(np.argmin(np.abs(x - (x[0] + sep))))
        if abs(x[j] - x[0] - sep) > 1e-9 + 0.5 * (x[1] - x[0]):
            continue
        tau, r = an.cross_correlation(e[:, 0], e[:, j], dt, max_lag=min(len(e) // 2, int(1.0 / dt)))
        ax.plot(U * tau * 1e3, r, label=f"Δx = {sep * 1e3:g} mm")
    ax.set(xlabel="spatial lag x_l = U τ (mm)", ylabel="R(τ)", title="Fig. 17: cross-correlation of surface gauges (detrended)")
    ax.legend(fontsize=7)
    return save_figure(fig, path)



FIGURES = [
    ("fig07_velocity_time.png", fig07), ("fig08_velocity_profile.png", fig08), ("fig09_contours.png", fig09),
    ("fig10_shear_stress.png", fig10), ("fig11_shear_contours.png", fig11), ("fig14_turbulence.png", fig14),
    ("fig15_surface_pdf.png", fig15), ("fig16_space_time.png", fig16), ("fig17_cross_correlation.png", fig17),
]

# The outputs a report draws on beyond case.toml and summary.json: each may be absent.
OPTIONAL_FILES = ("timeseries.csv", "profiles.csv", "stats.nc", "surface.nc")

ROWS = [
    ("depth_averaged_velocity_ms", "Depth-averaged velocity U", "m/s", "reference.mean_velocity", 1.0),
    ("depth_averaged_velocity_ci95_ms", "± half-width of U's 95 % interval (autocorrelation-corrected)", "m/s", None, 1.0),
    ("depth_averaged_velocity_drift_pct_per_s", "Drift of U over the window", "%/s", None, 1.0),
    ("water_depth_mm", "Water depth h_w above the datum (geometric: highest particle + Δy/2)", "mm", "reference.depth", 1e3),
    ("water_depth_ci95_mm", "± half-width of h_w's 95 % interval", "mm", None, 1.0),
    ("water_depth_drift_pct_per_s", "Drift of h_w over the window", "%/s", None, 1.0),
    ("water_depth_divr_mm", "Water depth h_w by the paper's ∇·r = 1.4 gauges (reads ≈ 0.75 Δx low)", "mm", "reference.depth", 1e3),
    ("surface_sigma_mm", "σ of the surface fluctuation (detrended, ∇·r gauges)", "mm", "reference.surface_sigma", 1e3),
    ("surface_sigma_still_tank_mm", "σ the same gauges read on still water at this Δx", "mm", None, 1.0),
    ("bed_shear_stress_pa", "Bed shear stress at the sphere tops (laminar + SPS)", "Pa", None, 1.0),
    ("fitted_ks_mm", "Fitted k_s (log law)", "mm", "reference.hydraulic_roughness", 1e3),
    ("velocity_msep_pct", "MSEP against the reference log law", "%", None, 1.0),
    ("steady_time_s", "Steady state reached at", "s", None, 1.0),
]


def _mean_line(label: str, value: float, ci: float | None, digits: int, unit: str, comparisons: list[tuple[float, str]], drift: float | None) -> str:
    """"label = value ± ci unit; ±x % from each reference; drift": a headline line."""
    text = f"{label} = {value:.{digits}f} ± {ci:.{digits}f} {unit} (95 % interval)" if ci is not None else f"{label} = {value:.{digits}f} {unit} (no interval: window too short)"
    parts = [text] + [f"{100 * (value / ref - 1):+.1f} % from {what}" for ref, what in comparisons if ref > 0]
    if drift is not None:
        parts.append(f"drift {drift:+.3f} %/s")
    return "; ".join(parts)


def headline(run: Run) -> list[str]:
    """The report's first lines: U and the depth with their 95 % intervals and drifts, beside
    Table 1 and the column model; the steady test; σ with its noise floor; the celerity."""
    s, c = run.summary, run.case
    lines = []
    U = s.get("depth_averaged_velocity_ms")
    if U is not None:
        refs = [(c["reference.mean_velocity"], f"Table 1's {c['reference.mean_velocity']:g} m/s")]
        try:
            col = solve_case(c).depth_averaged_velocity_ms
            refs.append((col, f"the column model's {col:.4f} m/s"))
        except (ValueError, RuntimeError):
            pass
        line = _mean_line("U", U, s.get("depth_averaged_velocity_ci95_ms"), 4, "m/s", refs, s.get("depth_averaged_velocity_drift_pct_per_s"))
        lines.append(f"{line} over the window {s.get('statistics_start_s') or 0:.2f}-{s['t_end_s']:.2f} s")
    steady = s.get("window_steady")
    if steady is not None:
        lines.append(
            f"Steady test of the window ({'passed' if steady else 'failed'}): every U sample within ±{100 * c['statistics.steady_tolerance']:g} % "
            f"of the mean and the drift below {100 * c['statistics.drift_tolerance']:g} % over the window"
        )
    h = s.get("water_depth_mm")
    if h is not None:
        ref_h = 1e3 * c["reference.depth"]
        lines.append(_mean_line("water depth h_w above the datum", h, s.get("water_depth_ci95_mm"), 2, "mm", [(ref_h, f"the measured {ref_h:g} mm")], s.get("water_depth_drift_pct_per_s")))
    sigma = s.get("surface_sigma_mm")
    if sigma is not None:
        text = f"surface σ = {sigma:.3f} mm"
        still = s.get("surface_sigma_still_tank_mm")
        if still is not None:
            text += f" (still water at this Δx reads {still:.3f} mm: " + ("above that noise floor)" if s.get("surface_sigma_above_lattice_noise") else "at the level of the lattice noise, not a measurement of the flow)")
        ref = c["reference.surface_sigma"]
        if ref > 0:
            text += f"; measured {1e3 * ref:g} mm (Table 2)"
        lines.append(text)
        fit = celerity_of(run)
        if fit["celerity_ms"] is not None:
            lines.append(f"surface patterns travel at {fit['celerity_ms']:.3f} m/s (correlation peak {fit['peak_to_baseline']:.1f}× its baseline, r² {fit['r2']:.2f} over {fit['separations_used']} separations)")
        else:
            lines.append(f"surface celerity: {fit['verdict']}")
    sh = stress_shares(run.dir, run.case, run.summary)
    if sh is not None:
        lines.append(
            f"the stress above the bed is carried {sh['closure']:.0f} % by the closure (ν + ν_t), {sh['resolved']:.0f} % by the resolved "
            f"−ρ⟨u′v′⟩, {sh['dispersive']:.0f} % by the dispersive stress and {sh['rest']:.0f} % below the kernel scale "
            "(numerical: the pressure term between particles; validation.stress_budget)"
        )
    return lines


def with_still_sigma(run: Run) -> None:
    """A summary that has the gauges' σ but not its still-tank floor gets the floor here."""
    s = run.summary
    if s.get("surface_sigma_mm") is not None and s.get("surface_sigma_still_tank_mm") is None and run.gauges() is not None:
        still = still_tank_sigma(run.case)
        if still is not None:
            s["surface_sigma_still_tank_mm"] = 1e3 * still
            s["surface_sigma_above_lattice_noise"] = bool(s["surface_sigma_mm"] > LATTICE_NOISE_FACTOR * 1e3 * still)



def write_report(directory: str | Path, measured: str | Path | None = None, compare: str | Path | None = None) -> Path:
    """DIR/report/index.html; with `measured` (a CSV, measured.py) the run's profile is
    drawn against it and its MSEP against it reported (also in report/measured.json); with
    `compare` (another run directory, e.g. the drag model's run of the same condition) that
    run's U(t), u and τ profiles are drawn beside this one's, and their agreement (U, u and τ
    profile RMS, validation.run_agreement) reported (also in report/compare.json)."""
    run = Run(Path(directory))
    agreement = None
    if compare is not None:
        run.other = Run(Path(compare))
        try:
            agreement = run_agreement(run.other.dir, run.dir)
        except ValueError:
            agreement = None
    against = None
    if measured is not None:
        data = ms.read_measured(measured)
        profiles = run.csv("profiles.csv")
        if profiles is None:
            raise OutputError(f"{run.dir} has no profiles.csv to set against {measured}: the run ended before its statistics window (statistics.start)")
        against = (data, profiles, ms.compare(profiles, run.case.datum, data))
    with_still_sigma(run)
    out = run.dir / "report"
    out.mkdir(exist_ok=True)
    plt = matplotlib_pyplot()
    made = []
    if against is not None:
        data, profiles, numbers = against
        made.append(ms.figure(profiles, run.case.datum, data, plt, out / "measured_profile.png", label=run.case.name).name)
        write_atomic(out / "measured.json", json.dumps({"measured": str(measured), "velocity_msep_pct": numbers["msep_pct"], "points": numbers["points"], "points_outside": numbers["outside"]}, indent=1))
    for name, fn in FIGURES:
        try:
            p = fn(run, plt, out / name)
        except (ValueError, KeyError, IndexError) as e:  # a figure the data cannot support
            p, name = None, f"{name} ({e})"
        if p is not None:
            made.append(p.name)
    rows = []
    for key, label, unit, ref_key, scale in ROWS:
        v = run.summary.get(key)
        ref = run.case[ref_key] * scale if ref_key and run.case[ref_key] else None
        err = f"{100 * (v / ref - 1):+.1f} %" if v is not None and ref else ""
        fmt = lambda z: "–" if z is None else (f"{z:.4g}" if isinstance(z, float) else str(z))  # noqa: E731
        rows.append(f"<tr><td>{html.escape(label)}</td><td>{unit}</td><td>{fmt(v)}</td><td>{fmt(ref)}</td><td>{err}</td></tr>")
    if agreement is not None:
        write_atomic(out / "compare.json", json.dumps({"compared": str(compare), **agreement}, indent=1))
        name = html.escape(Path(compare).name)
        rows.append(f"<tr><td>U against {name}</td><td>%</td><td>{agreement['u_mean_diff_pct']:+.3g}</td><td></td><td></td></tr>")
        rows.append(f"<tr><td>u profile against {name}, RMS of U</td><td>%</td><td>{agreement['u_profile_rms_pct']:.3g}</td><td></td><td></td></tr>")
        rows.append(f"<tr><td>τ profile against {name}, RMS of τ_b</td><td>%</td><td>{agreement['tau_profile_rms_pct']:.3g}</td><td></td><td></td></tr>")
    if against is not None:
        n = against[2]
        rows.append(f"<tr><td>MSEP against the measured profile {html.escape(Path(measured).name)} ({n['points']} heights; {n['outside']} outside the run's profile)</td><td>%</td><td>{n['msep_pct']:.4g}</td><td></td><td></td></tr>")
    s = run.summary
    info = f"{html.escape(run.case.name)}: {s['n_fluid']} fluid + {s['n_wall']} wall particles, Δx = {run.case['numerics.dx'] * 1e3:g} mm, numerics.scheme = {run.case['numerics.scheme']}, t = 0-{s['t_end_s']:.3g} s, {s['steps']} steps, {s['wall_time_s']:.0f} s wall, status {s['status']}"
    imgs = "\n".join(f'<figure><img src="{m}" alt="{m}"><figcaption>{m}</figcaption></figure>' for m in made)
    absent = [n for n in OPTIONAL_FILES if not (run.dir / n).exists()]
    left_out = (f'<p class="warning">Not in {html.escape(str(run.dir))}: {", ".join(absent)}. The figures and numbers that need '
                f'{"it" if len(absent) == 1 else "them"} are left out (a run writes profiles.csv and stats.nc once its statistics window has begun).</p>') if absent else ""
    page = html_page(f"flumesph report: {run.case.name}", f"""{left_out}
<ul class="headline">{''.join(f"<li>{html.escape(line)}</li>" for line in headline(run))}</ul>
<p>{info}</p>
<h2>Numbers</h2>
<table><tr><th>quantity</th><th>unit</th><th>this run</th><th>measured (paper tables)</th><th>difference</th></tr>
{''.join(rows)}
</table>
<h2>Figures</h2>
{imgs}
""")
    path = out / "index.html"
    write_atomic(path, page)
    return path
