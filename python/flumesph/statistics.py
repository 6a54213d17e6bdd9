"""Flume statistics gathered during a run (vectorised NumPy on the particle arrays and the
core's Shepard probe; the Python layer never loops over particles).

Every `statistics.interval` of simulated time:
- the depth-averaged velocity: the mean u of the fluid particles above the datum y₀ (each
  particle stands for the same volume Δx², so this is the average over [y₀, surface]);
- the surface elevation: per x-bin of width 2h, the highest fluid particle plus Δy/2 (its
  own half cell, Δy the row spacing of the layout), averaged over the bins (the same estimate the mixing-length closure uses
  for the column depth; the ∇·r gauges of the analysis refine it).
Inside the statistics window (t ≥ statistics.start), also a grid of probe points
(`statistics.profile_columns` x positions × heights every `statistics.dy`): running sums of
u, u², v, v², uv, τ_xy (total) and ν_t at each point, from which the time-averaged fields
(stats.nc), their x-averages (the flow is uniform: profiles.csv) and the turbulence
intensities follow. The variances and the covariance are about each point's linear trend
over the window (sums of t, t², u t and v t too): a flow still speeding up or slowing down
is not turbulence, and a steady one loses only the variance its slowest swings put on a
line (of order σ² τ_c/T for a correlation time τ_c in a window T).
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from . import _core
from .column import min_window, opening_span, statistics_start
from .sampling import FlowState
from .analysis import fit_ks, log_law, mean_confidence_interval, modelled_intensities, msep, relative_drift, stress_at_level


def window_is_steady(u: np.ndarray, window_s: float, drift_pct_per_s: float, tolerance: float, drift_tolerance: float) -> bool | None:
    """The steady test of a statistics window: every sample of the depth-averaged velocity
    within ±tolerance of the window's mean (the paper's rule, over the window), and the
    linear drift changing it by less than drift_tolerance over the window. None without
    samples."""
    u = np.asarray(u, dtype=float)
    if len(u) < 2 or not math.isfinite(drift_pct_per_s):
        return None
    m = u.mean()
    band = bool(np.max(np.abs(u - m)) <= tolerance * abs(m))
    return band and abs(drift_pct_per_s) * window_s / 100.0 < drift_tolerance


def uncertainty95(t: np.ndarray, x: np.ndarray) -> dict[str, float]:
    """The mean of a window's series x(t) and its 95 % uncertainty, combining the interval
    of the autocorrelated mean (analysis.mean_confidence_interval) with the change the
    window's linear drift makes across it: u95 = (ci95² + (drift · span · mean)²)^½. The
    first alone does not cover slow variations longer than the window: condition 1's
    5.7 s window (±0.00034 m/s) missed its 60 s run's U by 0.00085 m/s, condition 8's 16 s
    window (±0.0013) by 0.0026; with the drift term they are ±0.0013 and ±0.0052 and cover
    both (docs/validation.md, "Stop when converged")."""
    t, x = np.asarray(t, dtype=float), np.asarray(x, dtype=float)
    ci = mean_confidence_interval(x)
    drift = relative_drift(t, x)
    span = float(t[-1] - t[0]) if len(t) >= 2 else 0.0
    mean = ci["mean"]
    drift_term = abs(drift) / 100.0 * span * abs(mean) if math.isfinite(drift) else math.nan
    return {"mean": mean, "ci95": ci["half_width"], "drift_pct_per_s": drift, "span_s": span, "u95": math.hypot(ci["half_width"], drift_term)}


def trailing_is_steady(t: np.ndarray, u: np.ndarray, span: float, tolerance: float, drift_tolerance: float) -> bool:
    """statistics.start = "steady": whether the samples of the last `span` seconds (the series
    must reach that far back) pass `window_is_steady`, the test that opens the window."""
    t, u = np.asarray(t, dtype=float), np.asarray(u, dtype=float)
    if len(t) < 2 or t[-1] - t[0] < span * (1 - 1e-9):
        return False
    seg = t >= t[-1] - span * (1 + 1e-9)
    ts, us = t[seg], u[seg]
    if not np.all(np.isfinite(us)):
        return False
    return bool(window_is_steady(us, float(ts[-1] - ts[0]), relative_drift(ts, us), tolerance, drift_tolerance))


def steady_time(t: np.ndarray, u: np.ndarray, window: float, tolerance: float) -> float | None:
    """The paper's steady-state rule: the first time t at which every sample of the
    depth-averaged velocity in [t − window, t] lies within ±tolerance of their mean."""
    if len(t) < 2 or t[-1] - t[0] < window:
        return None
    j0 = 0
    for j in range(len(t)):
        while t[j] - t[j0] > window:
            j0 += 1
        if t[j] - t[0] < window:
            continue
        seg = u[j0 : j + 1]
        m = seg.mean()
        if m != 0 and np.max(np.abs(seg - m)) <= tolerance * abs(m):
            return float(t[j])
    return None


class FlumeStatistics:
    # the running sums over the window, per probe point
    SUMS = ("u", "u2", "v", "v2", "uv", "tau", "nu_t", "tau_sps", "t", "t2", "ut", "vt")

    def __init__(self, case) -> None:
        self.case = case
        self.dx = case["numerics.dx"]
        self.dy = case.row_spacing
        self.datum = case.datum
        self.length = case["domain.length"]
        self.bin_width = 2 * case.h
        self.nbins = max(1, int(math.floor(self.length / self.bin_width)))
        self.start = statistics_start(case)
        # statistics.start = "steady": the window opens at the first sample whose trailing
        # `opening_span` passes the steady test (self.start is inf until then)
        self.opens_when_steady = case["statistics.start"] == "steady"
        H = case["domain.depth"]
        nx = case["statistics.profile_columns"]
        self.px = (np.arange(nx) + 0.5) * self.length / nx
        dy = case["statistics.dy"]
        self.py = np.arange(1, int(math.ceil(1.25 * H / dy)) + 1) * dy
        self.t: list[float] = []
        self.u_da: list[float] = []
        self.surface: list[float] = []
        shape = (len(self.py), len(self.px))
        self.n = np.zeros(shape)
        self.sums = {k: np.zeros(shape) for k in self.SUMS}
        # the closure's part of τ = ρ(ν₀ + ν_t)S is τ ν_t/(ν₀ + ν_t), sample by sample
        self.nu0 = case["fluid.viscosity"] if case["numerics.viscosity"] == "laminar" else 0.0
        self.samples = 0

    def measure(self, p: dict[str, np.ndarray]) -> tuple[float, float]:
        """(depth-averaged velocity above the datum, m/s; mean surface elevation, m)."""
        fluid = ~p["is_wall"].astype(bool)
        x, y, u = p["x"][fluid], p["y"][fluid], p["u"][fluid]
        above = y >= self.datum
        u_da = float(u[above].mean()) if above.any() else float("nan")
        top = _core.column_tops(np.ascontiguousarray(np.mod(x, self.length)), np.ascontiguousarray(y), self.bin_width, 0.0, self.nbins, 0.0)
        top = top[np.isfinite(top)]
        surface = float(top.mean() + 0.5 * self.dy) if top.size else float("nan")
        return u_da, surface

    def sample(self, sim: FlowState) -> dict[str, float]:
        u_da, surface = self.measure(sim.particles())
        t = sim.time
        self.t.append(t)
        self.u_da.append(u_da)
        self.surface.append(surface)
        if self.opens_when_steady and not math.isfinite(self.start):
            case = self.case
            if trailing_is_steady(self.t, self.u_da, opening_span(case), case["statistics.steady_tolerance"], case["statistics.drift_tolerance"]):
                self.start = t
        if t >= self.start:
            X, Y = np.meshgrid(self.px, self.py)
            q = sim.probe(X.ravel(), Y.ravel())
            ok = (q["shepard"] > 0.5) & np.isfinite(q["u"])
            okr = ok.reshape(X.shape)
            self.n += okr
            with np.errstate(invalid="ignore", divide="ignore"):
                sps = np.where(q["nu_t"] > 0, q["tau_xy"] * q["nu_t"] / (self.nu0 + q["nu_t"]), 0.0)
            tw = t - self.start  # time into the window, for the trend sums
            for key, val in (("u", q["u"]), ("u2", q["u"] ** 2), ("v", q["v"]), ("v2", q["v"] ** 2), ("uv", q["u"] * q["v"]), ("tau", q["tau_xy"]), ("nu_t", q["nu_t"]), ("tau_sps", sps),
                             ("t", tw), ("t2", tw * tw), ("ut", q["u"] * tw), ("vt", q["v"] * tw)):
                self.sums[key] += np.where(ok, val, 0.0).reshape(X.shape)
            self.samples += 1
        return {"depth_averaged_velocity_ms": u_da, "surface_elevation_m": surface}

    def state_dict(self) -> dict[str, Any]:
        """The sampled series and the running sums (arrays), everything a resume needs."""
        return {"t": list(self.t), "u_da": list(self.u_da), "surface": list(self.surface), "samples": self.samples,
                "start": self.start, "n": self.n, "sums": dict(self.sums)}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.t, self.u_da, self.surface = list(state["t"]), list(state["u_da"]), list(state["surface"])
        self.samples, self.start = int(state["samples"]), float(state["start"])
        self.n = state["n"]
        self.sums = dict(state["sums"])
        # A checkpoint from before a sum existed: a window already begun does not know it (NaN:
        # the modelled profile unknown, the variances about the mean with no trend removed); one
        # not yet begun starts it from zero like the others.
        missing = np.zeros_like(self.n, dtype=float) if self.samples == 0 else np.full_like(self.n, np.nan, dtype=float)
        for k in self.SUMS:
            self.sums.setdefault(k, missing.copy())

    # results ------------------------------------------------------------------------
    def window(self) -> np.ndarray:
        return np.asarray(self.t) >= self.start

    def fields(self) -> dict[str, np.ndarray] | None:
        """Time-averaged fields on the (y, x) grid: means, variances and the u'v' covariance
        about each point's linear trend in time; NaN where the point was wet in fewer than
        half of the samples."""
        if self.samples == 0:
            return None
        n = self.n
        with np.errstate(invalid="ignore", divide="ignore"):
            m = {k: s / n for k, s in self.sums.items()}
        wet = n >= 0.5 * self.samples
        with np.errstate(invalid="ignore", divide="ignore"):
            var_t = m["t2"] - m["t"] ** 2
            has_trend = np.isfinite(var_t) & (var_t > 0)
            # the covariances with t over √var(t): what the least-squares line takes out
            sd_t = np.sqrt(np.where(has_trend, var_t, 1.0))
            gu = np.where(has_trend, (m["ut"] - m["u"] * m["t"]) / sd_t, 0.0)
            gv = np.where(has_trend, (m["vt"] - m["v"] * m["t"]) / sd_t, 0.0)
        out = {
            "u": m["u"], "v": m["v"],
            "u_var": np.clip(m["u2"] - m["u"] ** 2 - gu**2, 0.0, None), "v_var": np.clip(m["v2"] - m["v"] ** 2 - gv**2, 0.0, None),
            "uv_cov": m["uv"] - m["u"] * m["v"] - gu * gv, "tau": m["tau"], "nu_t": m["nu_t"], "tau_sps": m["tau_sps"],
        }
        modelled = modelled_intensities(m["tau_sps"], self.case["fluid.density"])
        out.update(k_modelled=modelled["k_m2s2"], u_var_modelled=modelled["u_rms_ms"] ** 2, v_var_modelled=modelled["v_rms_ms"] ** 2)
        return {k: np.where(wet, v, np.nan) for k, v in out.items()}

    def dataset(self):
        """stats.nc content: time-averaged fields on (y, x) and their x-averages, as an
        xarray Dataset with units and long names."""
        import xarray as xr

        f = self.fields()
        if f is None:
            return None
        meta = {
            "u": ("m/s", "time-mean streamwise velocity"), "v": ("m/s", "time-mean bed-normal velocity"),
            "u_var": ("m2/s2", "variance of u about its linear trend over the window"), "v_var": ("m2/s2", "variance of v about its linear trend over the window"),
            "uv_cov": ("m2/s2", "covariance u'v' about the linear trends over the window"),
            "tau": ("Pa", "time-mean total shear stress rho (nu + nu_t)(du/dy + dv/dx)"), "nu_t": ("m2/s", "time-mean eddy viscosity"),
            "tau_sps": ("Pa", "time-mean shear stress of the closure rho nu_t (du/dy + dv/dx) (modelled, not resolved)"),
            "k_modelled": ("m2/s2", "MODELLED turbulent kinetic energy the closure stands for: |tau_sps|/(rho a1), Bradshaw a1 = 0.3 (not in the resolved field)"),
            "u_var_modelled": ("m2/s2", "MODELLED variance of u: 2k 2.30^2/(2.30^2 + 1.27^2 + 1.63^2), Nezu & Nakagawa anisotropy (not resolved)"),
            "v_var_modelled": ("m2/s2", "MODELLED variance of v: 2k 1.27^2/(2.30^2 + 1.27^2 + 1.63^2), Nezu & Nakagawa anisotropy (not resolved)"),
        }
        data = {}
        for k, a in f.items():
            unit, name = meta[k]
            data[k] = (("y", "x"), a, {"units": unit, "long_name": name})
            data[f"{k}_profile"] = (("y",), a.mean(axis=1), {"units": unit, "long_name": name + ", averaged over x (NaN where any column is dry)"})
        return xr.Dataset(
            data,
            coords={"y": ("y", self.py, {"units": "m", "long_name": "height above the flume bed"}), "x": ("x", self.px, {"units": "m", "long_name": "streamwise position"})},
            attrs={"case": self.case.name, "window_start_s": self.start, "samples": self.samples, "datum_m": self.datum, "source": "flumesph", "Conventions": "CF-1.8"},
        )

    def profiles(self) -> dict[str, np.ndarray] | None:
        """Time-averaged, x-averaged profiles at heights y_m (m above the flume bed); NaN
        where a height was outside the water in fewer than half of the samples."""
        f = self.fields()
        if f is None:
            return None
        # a row's mean is NaN as soon as one column is dry there
        return {
            "y_m": self.py.copy(),
            "u_ms": f["u"].mean(axis=1),
            "v_ms": f["v"].mean(axis=1),
            "u_rms_ms": np.sqrt(f["u_var"]).mean(axis=1),
            "v_rms_ms": np.sqrt(f["v_var"]).mean(axis=1),
            "tau_pa": f["tau"].mean(axis=1),
            "nu_t_m2s": f["nu_t"].mean(axis=1),
            "u_rms_modelled_ms": np.sqrt(f["u_var_modelled"]).mean(axis=1),
            "v_rms_modelled_ms": np.sqrt(f["v_var_modelled"]).mean(axis=1),
        }

    def _window(self) -> dict[str, Any]:
        """The statistics window so far: its samples, the water depth above the datum (mm),
        U's and the depth's `uncertainty95`, and the steady test: what `convergence` and
        `summary` both read, computed once."""
        case = self.case
        t, u_da, surf = np.asarray(self.t), np.asarray(self.u_da), np.asarray(self.surface)
        w = self.window()
        depth_mm = 1e3 * (surf[w] - self.datum)
        u, h = uncertainty95(t[w], u_da[w]), uncertainty95(t[w], depth_mm)
        steady = window_is_steady(u_da[w], u["span_s"], u["drift_pct_per_s"], case["statistics.steady_tolerance"], case["statistics.drift_tolerance"])
        return {"t": t, "u_da": u_da, "surf": surf, "w": w, "depth_mm": depth_mm, "u": u, "h": h, "steady": steady}

    def convergence(self, window: dict[str, Any] | None = None) -> dict[str, Any]:
        """The stop rule of time.stop = "converged" on the window so far (`_window`, or the
        one given): U's and the water depth's 95 % uncertainty (`uncertainty95`) as fractions
        of them, the steady test, and whether the window is long enough
        (statistics.min_window) and all within statistics.tolerance."""
        case = self.case
        win = window if window is not None else self._window()
        u, h, steady = win["u"], win["h"], win["steady"]
        tol = case["statistics.tolerance"]
        uf = u["u95"] / abs(u["mean"]) if u["mean"] else math.nan
        hf = h["u95"] / abs(h["mean"]) if h["mean"] else math.nan
        converged = bool(u["span_s"] >= min_window(case) and steady and uf <= tol and hf <= tol)
        return {"window_s": u["span_s"], "u95_fraction": uf, "depth_u95_fraction": hf, "steady": steady, "converged": converged}

    def summary(self) -> dict[str, Any]:
        case = self.case
        win = self._window()
        t, u_da, surf, w, depth_mm, u95, h95 = (win[k] for k in ("t", "u_da", "surf", "w", "depth_mm", "u", "h"))
        finite = lambda v: v if v is not None and math.isfinite(v) else None  # noqa: E731
        out: dict[str, Any] = {
            "statistics_start_s": self.start if math.isfinite(self.start) else None,
            "statistics_samples": int(w.sum()),
            "depth_averaged_velocity_ms": float(np.mean(u_da[w])) if w.any() else None,
            "depth_averaged_velocity_ci95_ms": finite(u95["ci95"]),
            "depth_averaged_velocity_u95_ms": finite(u95["u95"]),
            "depth_averaged_velocity_drift_pct_per_s": finite(u95["drift_pct_per_s"]),
            "window_steady": win["steady"],
            # whether the window meets time.stop = "converged"'s rule, whichever stop ran
            "converged": self.convergence(win)["converged"],
            "water_depth_mm": float(np.mean(depth_mm)) if w.any() else None,
            "water_depth_ci95_mm": finite(h95["ci95"]),
            "water_depth_u95_mm": finite(h95["u95"]),
            "water_depth_drift_pct_per_s": finite(h95["drift_pct_per_s"]),
            "bed_shear_stress_pa": None,
            "fitted_ks_mm": None,
            "velocity_msep_pct": None,
            "steady_time_s": steady_time(t, u_da, case["statistics.steady_window"], case["statistics.steady_tolerance"]),
        }
        prof = self.profiles()
        if prof is None:
            return out
        y, u, tau = prof["y_m"], prof["u_ms"], prof["tau_pa"]
        hd = case.roughness_top
        out["bed_shear_stress_pa"] = stress_at_level(y, tau, hd)
        # log law above the roughness tops, below the surface region, y from the datum
        surface = float(np.mean(surf[w]))
        sel = np.isfinite(u) & (y > hd + self.dx) & (y < surface - 2 * self.dx) & (u > 0)
        u_star = case.shear_velocity(surface - self.datum)
        if sel.sum() >= 3 and u_star > 0:
            yd = y[sel] - self.datum
            out["fitted_ks_mm"] = 1e3 * fit_ks(yd, u[sel], u_star)
            ks = case["reference.hydraulic_roughness"]
            if ks > 0:
                ref = log_law(yd, u_star, ks)
                pos = ref > 0
                if pos.sum() >= 3:
                    out["velocity_msep_pct"] = msep(u[sel][pos], ref[pos])
        return out
