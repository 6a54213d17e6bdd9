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


def linear_shear_stress(y: np.ndarray, tau_b: float, depth: float, roughness_height: float) -> np.ndarray:
    """τ(y) = τ_b (H − y)/(H − h_d) (paper Eq. 19), Pa."""
    return tau_b * (depth - np.asarray(y)) / (depth - roughness_height)


def nezu_nakagawa(y: np.ndarray, depth: float) -> tuple[np.ndarray, np.ndarray]:
    """(U_rms/u*, V_rms/u*) of Nezu & Nakagawa (1993) at heights y/H."""
    e = np.exp(-np.asarray(y) / depth)
    return NEZU_NAKAGAWA_U * e, NEZU_NAKAGAWA_V * e


# water surface ------------------------------------------------------------------------
def surface_statistics(elevation: np.ndarray, bins: int = 40) -> dict:
    """Mean, σ of the fluctuation h' = h − mean_t(h) (per gauge, pooled), and its PDF
    with a Gaussian fit. `elevation`: (time, gauge) or (time,), m."""
    from scipy import stats

    e = np.asarray(elevation, dtype=float)
    if e.ndim == 1:
        e = e[:, None]
    fluct = (e - e.mean(axis=0)).ravel()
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
    """h'(t, x) = h − its time mean at each gauge."""
    e = np.asarray(elevation, dtype=float)
    return e - e.mean(axis=0)


def cross_correlation(a: np.ndarray, b: np.ndarray, dt: float, max_lag: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """R_ab(τ) = ⟨(a(t) − ā)(b(t + τ) − b̄)⟩ / (σ_a σ_b) (paper Eq. 23) at lags τ = k dt,
    |k| ≤ max_lag; returns (τ, R)."""
    a = np.asarray(a, dtype=float) - np.mean(a)
    b = np.asarray(b, dtype=float) - np.mean(b)
    n = len(a)
    max_lag = n - 1 if max_lag is None else min(max_lag, n - 1)
    lags = np.arange(-max_lag, max_lag + 1)
    sa, sb = a.std(), b.std()
    r = np.empty(len(lags))
    for i, k in enumerate(lags):
        if k >= 0:
            r[i] = np.mean(a[: n - k] * b[k:])
        else:
            r[i] = np.mean(a[-k:] * b[: n + k])
    return lags * dt, r / (sa * sb) if sa > 0 and sb > 0 else np.full(len(lags), np.nan)


def celerity(elevation: np.ndarray, x: np.ndarray, dt: float, max_separation: float | None = None, max_lag_s: float = 2.0) -> float:
    """Speed of the surface patterns, m/s: for each gauge pair, the time lag of the peak of
    R(τ) within |τ| ≤ max_lag_s (positive lags: downstream), then the least-squares line
    lag = separation / c."""
    h = fluctuations(elevation)
    seps, lags = [], []
    n = len(x)
    for i in range(n):
        for j in range(i + 1, n):
            s = x[j] - x[i]
            if s <= 0 or (max_separation is not None and s > max_separation):
                continue
            tau, r = cross_correlation(h[:, i], h[:, j], dt, max_lag=min(len(h) // 2, int(max_lag_s / dt)))
            seps.append(s)
            lags.append(tau[np.nanargmax(r)])
    seps, lags = np.array(seps), np.array(lags)
    if not len(seps) or not np.any(lags != 0):
        return float("nan")
    return float(np.sum(seps * seps) / np.sum(seps * lags))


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
