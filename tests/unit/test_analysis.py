"""flumesph.analysis against inputs with known answers."""
import math

import numpy as np
import pytest

from flumesph import analysis as an


def test_log_law_fits_recover_ks_and_u_star():
    y = np.linspace(0.004, 0.04, 40)
    u = an.log_law(y, 0.045, 0.028)
    assert an.fit_ks(y, u, 0.045) == pytest.approx(0.028, rel=1e-12)
    u_star, ks = an.fit_log_law(y, u)
    assert (u_star, ks) == (pytest.approx(0.045, rel=1e-10), pytest.approx(0.028, rel=1e-9))


def test_msep_and_gradient_and_depth_average():
    y = np.linspace(0, 1, 101)
    assert an.msep(np.full(5, 1.1), np.ones(5)) == pytest.approx(1.0)
    assert np.allclose(an.velocity_gradient(y, 3 * y**2)[1:-1], 6 * y[1:-1], atol=1e-3)
    assert an.depth_average(y, 2 * y, 0.0, 1.0) == pytest.approx(1.0)


def test_shear_stress_laws():
    tau_b = an.bed_shear_stress(1000, 9.81, 0.004, 0.046, 0.01)
    assert tau_b == pytest.approx(1000 * 9.81 * 0.004 * 0.036)
    lin = an.linear_shear_stress(np.array([0.01, 0.028, 0.046]), tau_b, 0.046, 0.01)
    assert lin == pytest.approx([tau_b, tau_b / 2, 0.0])
    urms, vrms = an.nezu_nakagawa(np.array([0.0, 0.046]), 0.046)
    assert urms == pytest.approx([2.30, 2.30 / np.e]) and vrms == pytest.approx([1.27, 1.27 / np.e])


def test_surface_statistics_of_a_gaussian_signal():
    rng = np.random.default_rng(1)
    sigma = 0.4e-3
    e = 0.05 + rng.normal(0, sigma, size=(4000, 5))
    s = an.surface_statistics(e)
    # 20 000 samples: the standard error of σ is σ/√(2n) ≈ 0.5 %
    assert s["sigma_m"] == pytest.approx(sigma, rel=0.02)
    assert s["gauss_sigma_m"] == pytest.approx(sigma, rel=0.02)
    assert s["mean_m"] == pytest.approx(0.05, abs=2e-5)
    assert np.trapezoid(s["pdf"], s["pdf_x_m"]) == pytest.approx(1.0, rel=0.05)
    assert abs(s["skewness"]) < 0.1 and s["kurtosis"] == pytest.approx(3.0, abs=0.15)


def test_travelling_pattern_gives_its_celerity_and_lag():
    """h(x, t) = f(x − c t) + noise with f a smooth random (broadband) pattern: the
    correlation peak between gauges Δx apart sits at τ = Δx/c, i.e. at the spatial lag
    x_l = c τ = Δx."""
    c, dt = 0.3, 0.02
    t = np.arange(0, 20, dt)
    x = np.arange(0.02, 0.18, 0.0075)
    rng = np.random.default_rng(2)
    s = np.linspace(-7.0, 1.0, 16001)  # 0.5 mm grid of x − c t
    f = np.convolve(rng.normal(size=s.size), np.exp(-0.5 * (np.arange(-200, 201) * 0.0005 / 0.01) ** 2), mode="same")
    e = 1e-4 * np.interp(x[None, :] - c * t[:, None], s, f) + 1e-5 * rng.normal(size=(len(t), len(x)))
    assert an.celerity(e, x, dt, max_separation=0.06) == pytest.approx(c, rel=0.05)
    tau, r = an.cross_correlation(e[:, 0], e[:, 4], dt, max_lag=100)
    assert c * tau[np.argmax(r)] == pytest.approx(x[4] - x[0], abs=c * dt)
    tau0, r0 = an.cross_correlation(e[:, 0], e[:, 0], dt, max_lag=10)
    assert r0[tau0 == 0][0] == pytest.approx(1.0)


def synthetic_gauges(rng, c=0.3, sigma_wave=1e-4, trend=0.0, noise=0.0, dt=0.02, duration=10.0, common=False):
    """Gauges every 2.5 mm over 0.02-0.18 m (the paper's), sampled at 50 Hz: a broadband
    pattern f(x − c t) of standard deviation sigma_wave (m), plus a linear rise of `trend`
    m/s shared by all gauges (the layer expansion), plus white noise of σ `noise`. With
    common=True every gauge sees the same f(−c t): a surface that rises and falls as one."""
    t = np.arange(0, duration, dt)
    x = np.arange(0.02, 0.18 + 1e-9, 0.0025)
    s = np.linspace(-c * duration - 0.3, 0.5, 40001)
    f = np.convolve(rng.normal(size=s.size), np.exp(-0.5 * (np.arange(-600, 601) * (s[1] - s[0]) / 0.008) ** 2), mode="same")
    f *= sigma_wave / f.std()
    xs = np.zeros_like(x) if common else x
    e = 0.05 + np.interp(xs[None, :] - c * t[:, None], s, f) + trend * t[:, None] + noise * rng.normal(size=(len(t), len(x)))
    return t, x, e, dt


def test_sigma_and_pdf_leave_out_the_layer_expansion():
    """A pattern of σ 0.1 mm plus white noise of 0.05 mm (total 0.112 mm), on a rise of
    0.01 mm/s (0.1 mm over the 10 s, as the layer expansion of the issue): σ within 3 % of
    0.112 mm. Without the detrending the rise alone adds its own 0.029 mm."""
    t, x, e, dt = synthetic_gauges(np.random.default_rng(3), trend=1e-5, noise=5e-5)
    s = an.surface_statistics(e)
    assert s["sigma_m"] == pytest.approx(np.hypot(1e-4, 5e-5), rel=0.03)
    naive = (e - e.mean(axis=0)).std()
    assert naive > 1.02 * np.hypot(1e-4, 5e-5)  # the plain time mean keeps the rise
    assert abs(s["gauss_mu_m"]) < 1e-6


def test_celerity_of_a_travelling_pattern_with_trend_and_noise():
    """c = 0.3 m/s under the same trend and noise: the fit finds it within 3 % with a peak
    standing well above its baseline, on a straight line."""
    t, x, e, dt = synthetic_gauges(np.random.default_rng(4), trend=1e-5, noise=5e-5)
    fit = an.celerity_fit(e, x, dt)
    assert fit["verdict"] == "travelling", fit
    assert fit["celerity_ms"] == pytest.approx(0.3, rel=0.03)
    assert fit["peak_to_baseline"] > 5 and fit["r2"] > 0.95


def test_correlation_extreme_of_a_travelling_pattern_sits_at_the_separation():
    """Fig. 17's extreme for the pattern at 0.3 m/s under trend and noise: at 30 mm the
    gauges' correlation peaks at τ = 0.03 / 0.3 = 0.1 s (within one 0.02-s sample, so U τ
    lies within 20 % of the separation), with R close to the pattern's share of the
    variance, 0.1² / (0.1² + 0.05²) = 0.8."""
    t, x, e, dt = synthetic_gauges(np.random.default_rng(4), trend=1e-5, noise=5e-5)
    ext = an.correlation_extreme(e, x, dt, 0.03)
    assert ext["separation_m"] == pytest.approx(0.03, abs=1e-12)
    assert abs(ext["lag_s"] - 0.1) <= dt + 1e-12
    assert ext["r_extreme"] == pytest.approx(0.8, abs=0.1)
    flat = an.correlation_extreme(np.full_like(e, 0.05), x, dt, 0.03)
    assert flat["r_extreme"] is None and flat["lag_s"] is None


def test_no_celerity_without_a_travelling_pattern():
    """White noise on a trend (what the lattice and the expansion give without waves), and a
    surface that rises and falls as one (zero-lag correlation at every separation): both are
    reported as no travelling pattern, with no number."""
    rng = np.random.default_rng(5)
    t = np.arange(0, 10, 0.02)
    x = np.arange(0.02, 0.18 + 1e-9, 0.0025)
    noise = 0.05 + 1e-5 * t[:, None] + 5e-5 * rng.normal(size=(len(t), len(x)))
    fit = an.celerity_fit(noise, x, 0.02)
    assert fit["celerity_ms"] is None and fit["verdict"].startswith("no travelling pattern"), fit
    assert math.isnan(an.celerity(noise, x, 0.02))
    _, _, together, dt = synthetic_gauges(rng, common=True)
    fit = an.celerity_fit(together, x, dt)
    assert fit["celerity_ms"] is None and "zero lag" in fit["verdict"], fit


def test_modelled_intensities_follow_bradshaw_and_nezu_nakagawa():
    from flumesph.analysis import modelled_intensities

    k = np.array([0.0, 1e-3, 4e-3])
    tau = 1000.0 * 0.3 * k  # −u'v' = a₁ k, a₁ = 0.3, ρ = 1000 kg/m³
    m = modelled_intensities(-tau)  # the sign of the stress does not matter
    assert np.allclose(m["k_m2s2"], k, rtol=1e-14)
    # u'² + v'² + w'² = 2k with w'/v' = 1.63/1.27; u'/v' = 2.30/1.27
    w2 = m["v_rms_ms"] ** 2 * (1.63 / 1.27) ** 2
    assert np.allclose(m["u_rms_ms"] ** 2 + m["v_rms_ms"] ** 2 + w2, 2 * k, rtol=1e-12)
    assert np.allclose(m["u_rms_ms"][1:] / m["v_rms_ms"][1:], 2.30 / 1.27, rtol=1e-12)
    # against N&N itself: k/u*² = ½(2.30² + 1.27² + 1.63²) e^{−2y/H} gives back 2.30 e^{−y/H}
    u_star, e = 0.04, np.exp(-0.5)
    k_nn = 0.5 * (2.30**2 + 1.27**2 + 1.63**2) * u_star**2 * e**2
    assert modelled_intensities(np.array([1000 * 0.3 * k_nn]))["u_rms_ms"][0] / u_star == pytest.approx(2.30 * e, rel=1e-12)


def test_outer_intensity_ratio_reads_nezu_nakagawa_as_one():
    """Intensities exactly on Nezu & Nakagawa read 1 (u and v), half of them 0.5; values
    outside 0.2 < y/H < 0.8 do not count; no shear velocity or no band gives NaN."""
    H, u_star = 0.05, 0.03
    y = np.linspace(0.0005, 0.0495, 99)
    nu, nv = an.nezu_nakagawa(y, H)
    assert an.outer_intensity_ratio(y, nu * u_star, u_star, H, "u") == pytest.approx(1.0, rel=1e-12)
    assert an.outer_intensity_ratio(y, nv * u_star, u_star, H, "v") == pytest.approx(1.0, rel=1e-12)
    half = np.where((y / H > 0.2) & (y / H < 0.8), 0.5 * nu * u_star, 99.0)
    assert an.outer_intensity_ratio(y, half, u_star, H, "u") == pytest.approx(0.5, rel=1e-12)
    assert math.isnan(an.outer_intensity_ratio(y, nu * u_star, 0.0, H))
    assert math.isnan(an.outer_intensity_ratio(y[:5], nu[:5] * u_star, u_star, H))
