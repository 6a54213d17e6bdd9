"""The paper's analysis (sections 4.2-4.6, physics.md section 3) as pure NumPy/SciPy
functions on arrays, so they work on any run's outputs (profiles.csv, stats.nc,
surface.nc, timeseries.csv) or on synthetic data. SI units throughout."""
from __future__ import annotations

import math

import numpy as np

KAPPA = 0.41
LOG_LAW_CONSTANT = 8.5
NEZU_NAKAGAWA_U = 2.30  # U_rms/u* = 2.30 exp(−y/H)
NEZU_NAKAGAWA_V = 1.27  # V_rms/u* = 1.27 exp(−y/H)
NEZU_NAKAGAWA_W = 1.63  # W_rms/u* = 1.63 exp(−y/H), the spanwise component
BRADSHAW_A1 = 0.3  # −u'v' = a₁ k in a shear layer (Bradshaw, Ferriss & Atwell 1967)


# velocity -------------------------------------------------------------------------------
def log_law(y: np.ndarray, u_star: float, ks: float) -> np.ndarray:
    """Rough-bed log law U = u* (ln(y/k_s)/κ + 8.5) (paper Eq. 11), y above the datum, m."""
    return u_star * (np.log(np.asarray(y) / ks) / KAPPA + LOG_LAW_CONSTANT)


def fit_ks(y: np.ndarray, u: np.ndarray, u_star: float) -> float:
    """k_s (m) of the log law that fits u(y) in least squares on ln k_s (closed form)."""
    return float(np.exp(np.mean(np.log(y) - KAPPA * (np.asarray(u) / u_star - LOG_LAW_CONSTANT))))


def fit_log_law(y: np.ndarray, u: np.ndarray) -> tuple[float, float]:
    """(u*, k_s) fitted together: U is linear in ln y with slope u*/κ."""
    slope, intercept = np.polyfit(np.log(y), u, 1)
    u_star = KAPPA * slope
    ks = math.exp((LOG_LAW_CONSTANT * u_star - intercept) / slope)
    return float(u_star), float(ks)


def msep(u: np.ndarray, u_ref: np.ndarray) -> float:
    """Mean square error percentage 100·mean(((u − u_ref)/u_ref)²)."""
    u, u_ref = np.asarray(u), np.asarray(u_ref)
    return float(100.0 * np.mean(((u - u_ref) / u_ref) ** 2))


def velocity_gradient(y: np.ndarray, u: np.ndarray) -> np.ndarray:
    """du/dy, 1/s (second-order differences)."""
    return np.gradient(u, y)


def depth_average(y: np.ndarray, u: np.ndarray, y0: float, surface: float) -> float:
    """Mean of a profile over [y0, surface] (trapezoidal, NaN points dropped)."""
    ok = np.isfinite(u) & (y >= y0) & (y <= surface)
    return float(np.trapezoid(u[ok], y[ok]) / (y[ok][-1] - y[ok][0]))


# uncertainty of a time mean ----------------------------------------------------------------
def integrated_autocorrelation_time(x: np.ndarray, window_factor: float = 5.0) -> float:
    """τ_int = 1 + 2 Σ_{k=1}^{M} ρ(k), in samples, with Sokal's automatic window: the
    smallest M with M ≥ window_factor · τ_int(M) (Sokal 1997, "Monte Carlo methods in
    statistical mechanics", NATO ASI Series B 361, 131-192). 1 for white noise; an AR(1)
    series with coefficient φ has (1 + φ)/(1 − φ)."""
    x = np.asarray(x, dtype=float)
    n = len(x)
    d = x - x.mean()
    var = float(np.dot(d, d)) / n
    if n < 4 or var == 0.0:
        return 1.0
    f = np.fft.rfft(d, 2 * n)
    acf = np.fft.irfft(f * np.conj(f))[:n] / (n * var)  # ρ(k), biased estimator
    tau = 1.0
    for m in range(1, n):
        tau += 2.0 * acf[m]
        if m >= window_factor * tau:
            break
    return max(1.0, float(tau))


def mean_confidence_interval(x: np.ndarray, confidence: float = 0.95) -> dict:
    """Mean of a correlated series and the half-width of its confidence interval:
    t_{n_eff − 1} · σ (τ_int/n)^½, with n_eff = n/τ_int the number of independent samples
    (integrated_autocorrelation_time). NaN half-width below 4 samples or 2 effective ones."""
    from scipy import stats

    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    n = len(x)
    if n == 0:
        return {"mean": math.nan, "half_width": math.nan, "tau_int": math.nan, "n_eff": 0.0}
    mean = float(x.mean())
    if n < 4:
        return {"mean": mean, "half_width": math.nan, "tau_int": math.nan, "n_eff": float(n)}
    tau = integrated_autocorrelation_time(x)
    n_eff = n / tau
    if n_eff < 2:
        return {"mean": mean, "half_width": math.nan, "tau_int": tau, "n_eff": n_eff}
    se = float(x.std(ddof=1)) * math.sqrt(tau / n)
    return {"mean": mean, "half_width": float(stats.t.ppf(0.5 + confidence / 2, n_eff - 1) * se), "tau_int": tau, "n_eff": n_eff}


def relative_drift(t: np.ndarray, x: np.ndarray) -> float:
    """Least-squares slope of x(t) relative to the mean of x, in %/s."""
    t, x = np.asarray(t, dtype=float), np.asarray(x, dtype=float)
    ok = np.isfinite(x)
    if ok.sum() < 2 or np.ptp(t[ok]) == 0 or x[ok].mean() == 0:
        return math.nan
    slope = np.polyfit(t[ok], x[ok], 1)[0]
    return float(100.0 * slope / x[ok].mean())


# shear stress and turbulence ------------------------------------------------------------------
def bed_shear_stress(rho: float, g: float, slope: float, depth: float, roughness_height: float) -> float:
    """τ_b = ρ g S₀ (H − h_d), Pa (uniform flow, at the roughness tops)."""
    return rho * g * slope * (depth - roughness_height)


def stress_at_level(y: np.ndarray, tau: np.ndarray, level: float) -> float | None:
    """τ (Pa) of a profile read at height `level` (m), linear between the finite points;
    None with fewer than two. The bed shear stress of a run or of the column model is this
    at `Case.roughness_top`."""
    y, tau = np.asarray(y, dtype=float), np.asarray(tau, dtype=float)
    good = np.isfinite(tau)
    if good.sum() < 2:
        return None
    return float(np.interp(level, y[good], tau[good]))


def linear_shear_stress(y: np.ndarray, tau_b: float, depth: float, roughness_height: float) -> np.ndarray:
    """τ(y) = τ_b (H − y)/(H − h_d) (paper Eq. 19), Pa."""
    return tau_b * (depth - np.asarray(y)) / (depth - roughness_height)


def nezu_nakagawa(y: np.ndarray, depth: float) -> tuple[np.ndarray, np.ndarray]:
    """(U_rms/u*, V_rms/u*) of Nezu & Nakagawa (1993) at heights y/H."""
    e = np.exp(-np.asarray(y) / depth)
    return NEZU_NAKAGAWA_U * e, NEZU_NAKAGAWA_V * e


def outer_intensity_ratio(y: np.ndarray, rms: np.ndarray, u_star: float, depth: float, component: str = "u", band: tuple[float, float] = (0.2, 0.8)) -> float:
    """Mean over band[0] < y/H < band[1] of rms/u* divided by Nezu & Nakagawa's value there
    (component "u" or "v"); 1 is agreement. NaN without finite values in the band."""
    y, rms = np.asarray(y, dtype=float), np.asarray(rms, dtype=float)
    nu, nv = nezu_nakagawa(y, depth)
    sel = (y / depth > band[0]) & (y / depth < band[1]) & np.isfinite(rms)
    if u_star <= 0 or not sel.any():
        return math.nan
    return float(np.mean(rms[sel] / u_star / {"u": nu, "v": nv}[component][sel]))


def modelled_intensities(tau_sps_pa: np.ndarray, rho: float = 1000.0) -> dict[str, np.ndarray]:
    """The turbulence a closure's shear stress stands for, not in the resolved field: k from
    Bradshaw's structural relation −u'v' = a₁ k (a₁ = 0.3, −u'v' = τ_sps/ρ), split into the
    intensities by Nezu & Nakagawa's anisotropy (u'² : v'² : w'² = 2.30² : 1.27² : 1.63²).
    Returns k (m²/s²) and the r.m.s. u and v (m/s); NaN where τ_sps is."""
    k = np.abs(np.asarray(tau_sps_pa, dtype=float)) / rho / BRADSHAW_A1
    total = NEZU_NAKAGAWA_U**2 + NEZU_NAKAGAWA_V**2 + NEZU_NAKAGAWA_W**2
    return {
        "k_m2s2": k,
        "u_rms_ms": np.sqrt(2.0 * k * NEZU_NAKAGAWA_U**2 / total),
        "v_rms_ms": np.sqrt(2.0 * k * NEZU_NAKAGAWA_V**2 / total),
    }


# water surface ------------------------------------------------------------------------
def surface_statistics(elevation: np.ndarray, bins: int = 40) -> dict:
    """Mean, σ of the fluctuation h' (`fluctuations`: per gauge, less its line in time;
    pooled), and its PDF with a Gaussian fit. `elevation`: (time, gauge) or (time,), m."""
    from scipy import stats

    e = np.asarray(elevation, dtype=float)
    if e.ndim == 1:
        e = e[:, None]
    fluct = fluctuations(e).ravel()
    density, edges = np.histogram(fluct, bins=bins, density=True)
    mu, sigma = stats.norm.fit(fluct)
    centres = 0.5 * (edges[1:] + edges[:-1])
    return {
        "mean_m": float(e.mean()),
        "sigma_m": float(fluct.std()),
        "pdf_x_m": centres,
        "pdf": density,
        "gauss_mu_m": float(mu),
        "gauss_sigma_m": float(sigma),
        "gauss_pdf": stats.norm.pdf(centres, mu, sigma),
        "skewness": float(stats.skew(fluct)),
        "kurtosis": float(stats.kurtosis(fluct, fisher=False)),
    }


def fluctuations(elevation: np.ndarray) -> np.ndarray:
    """h'(t, x): the elevation less, at each gauge, its least-squares line in time (equally
    spaced samples). That removes the time mean the paper subtracts and also a slow rise or
    fall of the whole surface (the layer's expansion), which would otherwise pass for a
    fluctuation and correlate every gauge with every other at all lags."""
    e = np.asarray(elevation, dtype=float)
    if e.ndim == 1:
        return fluctuations(e[:, None])[:, 0]
    n = len(e)
    if n < 2:
        return e - e.mean(axis=0)
    s = np.arange(n) - 0.5 * (n - 1)
    slope = (s @ (e - e.mean(axis=0))) / (s @ s)
    return e - e.mean(axis=0) - np.outer(s, slope)


def cross_correlation(a: np.ndarray, b: np.ndarray, dt: float, max_lag: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """R_ab(τ) = ⟨(a(t) − ā)(b(t + τ) − b̄)⟩ / (σ_a σ_b) (paper Eq. 23) at lags τ = k dt,
    |k| ≤ max_lag; returns (τ, R). Pass detrended signals (`fluctuations`) to keep a slow
    trend out of R."""
    a = np.asarray(a, dtype=float) - np.mean(a)
    b = np.asarray(b, dtype=float) - np.mean(b)
    n = len(a)
    max_lag = n - 1 if max_lag is None else min(max_lag, n - 1)
    lags = np.arange(-max_lag, max_lag + 1)
    sa, sb = a.std(), b.std()
    if not (sa > 0 and sb > 0):
        return lags * dt, np.full(len(lags), np.nan)
    m = 1 << int(np.ceil(np.log2(2 * n)))
    full = np.fft.irfft(np.conj(np.fft.rfft(a, m)) * np.fft.rfft(b, m), m)  # Σ_t a(t) b(t + k)
    sums = np.concatenate([full[m - max_lag:], full[: max_lag + 1]])
    counts = n - np.abs(lags)
    return lags * dt, sums / counts / (sa * sb)


def _pair_mean_correlation(h: np.ndarray, x: np.ndarray, k: int, spacing: float, dt: float, max_lag: int) -> np.ndarray:
    """R(τ) averaged over the gauge pairs (i, i + k) that lie x[k] − x[0] apart (within a
    quarter of the spacing), on the fluctuations h; all NaN where no pair has a signal."""
    s = x[k] - x[0]
    curves = [cross_correlation(h[:, i], h[:, i + k], dt, max_lag)[1] for i in range(len(x) - k) if abs(x[i + k] - x[i] - s) < 0.25 * spacing]
    if not curves:
        return np.full(2 * max_lag + 1, np.nan)
    curves = np.asarray(curves)
    n = np.isfinite(curves).sum(axis=0)
    return np.where(n > 0, np.nansum(curves, axis=0) / np.maximum(n, 1), np.nan)


def correlation_extreme(elevation: np.ndarray, x: np.ndarray, dt: float, separation: float, max_lag_s: float = 1.0) -> dict:
    """Fig. 17's extreme: the cross-correlation of the detrended gauges (`fluctuations`)
    averaged over all pairs `separation` apart (the nearest separation the gauges hold), and
    its extreme (largest |R|) within |τ| ≤ max_lag_s. Returns separation_m (the one used),
    r_extreme, lag_s; the paper (after Horoshenkov et al. 2013) finds the extreme at a
    spatial lag U τ close to the separation. r_extreme and lag_s are None without a signal."""
    h = fluctuations(elevation)
    x = np.asarray(x, dtype=float)
    if len(x) < 2:
        return {"separation_m": None, "r_extreme": None, "lag_s": None}
    k = int(np.argmin(np.abs((x[1:] - x[0]) - separation))) + 1
    max_lag = max(1, min(len(h) // 2, int(round(max_lag_s / dt))))
    r = _pair_mean_correlation(h, x, k, float(np.min(np.diff(x))), dt, max_lag)
    out = {"separation_m": float(x[k] - x[0]), "r_extreme": None, "lag_s": None}
    if np.isfinite(r).any():
        j = int(np.nanargmax(np.abs(r)))
        out.update(r_extreme=float(r[j]), lag_s=(j - max_lag) * dt)
    return out


# A travelling pattern: at least this many gauge separations whose correlation peak stands
# this many times above the correlation's typical level (its median |R| over the lags), at a
# non-zero lag, on one straight line lag = separation / celerity (coefficient of
# determination at least CELERITY_MIN_R2). White noise reaches a ratio of about 4 (the
# largest of ~200 lags of a Gaussian against its median absolute value: 2.7σ/0.67σ), so 6.
CELERITY_MIN_SEPARATIONS = 3
CELERITY_MIN_PEAK_TO_BASELINE = 6.0
CELERITY_MIN_R2 = 0.8


def celerity_fit(elevation: np.ndarray, x: np.ndarray, dt: float, max_separation: float = 0.06, max_lag_s: float = 2.0) -> dict:
    """The speed of the surface patterns with the quality of its fit. For each gauge
    separation s ≤ max_separation, the cross-correlation of the detrended gauges
    (`fluctuations`) averaged over all pairs s apart; its peak within |τ| ≤ max_lag_s gives
    the lag τ_s, the peak height P_s and the baseline B_s (median |R̄_s| over the lags).
    Separations with P_s ≥ 6 B_s count; with at least three of them, at non-zero lags and on
    a line τ = s/c (r² ≥ 0.8), the pattern travels at c = Σ s² / Σ s τ_s. Otherwise
    `celerity_ms` is None and `verdict` says why. Returns celerity_ms, peak_to_baseline
    (median P_s/B_s over all separations), r2, separations_used, verdict."""
    h = fluctuations(elevation)
    x = np.asarray(x, dtype=float)
    n = len(h)
    max_lag = max(1, min(n // 2, int(round(max_lag_s / dt))))
    spacing = float(np.min(np.diff(x))) if len(x) > 1 else 0.0
    rows = []
    for k in range(1, len(x)):
        s = float(x[k] - x[0])
        if s > max_separation + 1e-12:
            break
        r = _pair_mean_correlation(h, x, k, spacing, dt, max_lag)
        if not np.isfinite(r).any():
            continue
        j = int(np.nanargmax(r))
        base = float(np.nanmedian(np.abs(r)))
        rows.append((s, (j - max_lag) * dt, float(r[j]), base))
    if not rows:
        return {"celerity_ms": None, "peak_to_baseline": None, "r2": None, "separations_used": 0, "verdict": "no gauge pairs within the separation"}
    ratio = [p / b if b > 0 else math.inf for _, _, p, b in rows]
    used = [(s, tau) for (s, tau, p, b), q in zip(rows, ratio) if q >= CELERITY_MIN_PEAK_TO_BASELINE and tau != 0]
    quality = float(np.median(ratio))
    out = {"celerity_ms": None, "peak_to_baseline": quality, "r2": None, "separations_used": len(used)}
    if len(used) < CELERITY_MIN_SEPARATIONS:
        zero = sum(1 for (s, tau, p, b), q in zip(rows, ratio) if q >= CELERITY_MIN_PEAK_TO_BASELINE and tau == 0)
        out["verdict"] = (
            f"no travelling pattern: the correlation peaks at zero lag at {zero} of {len(rows)} separations" if zero
            else f"no travelling pattern: no correlation peak stands {CELERITY_MIN_PEAK_TO_BASELINE:g}× above its baseline at {len(rows) - len(used)} of {len(rows)} separations"
        )
        return out
    s, tau = np.array(used).T
    c = float(np.sum(s * s) / np.sum(s * tau))
    fit = s / c
    r2 = float(1 - np.sum((tau - fit) ** 2) / np.sum((tau - tau.mean()) ** 2)) if np.ptp(tau) > 0 else 1.0
    out["r2"] = r2
    if r2 < CELERITY_MIN_R2:
        out["verdict"] = f"no travelling pattern: the peak lags lie off one line (r² = {r2:.2f})"
        return out
    out["celerity_ms"] = c
    out["verdict"] = "travelling"
    return out


def celerity(elevation: np.ndarray, x: np.ndarray, dt: float, max_separation: float | None = None, max_lag_s: float = 2.0) -> float:
    """celerity_fit's speed, m/s, or NaN where there is no travelling pattern."""
    fit = celerity_fit(elevation, x, dt, max_separation=0.06 if max_separation is None else max_separation, max_lag_s=max_lag_s)
    return math.nan if fit["celerity_ms"] is None else fit["celerity_ms"]


# exact solutions (physics.md section 4) ----------------------------------------------------
def poiseuille_series(y: np.ndarray, t: float, F: float, L: float, nu: float, terms: int = 100) -> np.ndarray:
    """Transient plane Poiseuille flow (Morris, Fox & Zhu 1997), walls at y = 0 and L,
    body force F, from rest: v_x(y, t), m/s."""
    y = np.asarray(y, dtype=float)
    u = F / (2 * nu) * y * (L - y)
    for n in range(terms):
        m = 2 * n + 1
        u = u - 4 * F * L**2 / (nu * np.pi**3 * m**3) * np.sin(np.pi * y * m / L) * np.exp(-(m**2) * np.pi**2 * nu * t / L**2)
    return u


def incline_profile(y: np.ndarray, g_sin: float, nu: float, depth: float) -> np.ndarray:
    """Laminar free-surface flow down an incline: u = (g sinθ/ν)(H y − y²/2), m/s."""
    y = np.asarray(y, dtype=float)
    return g_sin / nu * (depth * y - y**2 / 2)
