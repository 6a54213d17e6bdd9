"""The uncertainty of a run's time means (analysis.mean_confidence_interval, relative_drift)
and the window's steady test, on synthetic series whose answers are known."""
import math

import numpy as np
import pytest

from flumesph.analysis import integrated_autocorrelation_time, mean_confidence_interval, relative_drift
from flumesph.statistics import window_is_steady


def ar1(rng, n, phi, mean=0.0):
    """x_t = φ x_{t−1} + ε_t, ε ~ N(0, 1), started in its stationary law (variance 1/(1 − φ²))."""
    x = np.empty(n)
    x[0] = rng.normal(0.0, 1.0 / math.sqrt(1 - phi**2))
    eps = rng.normal(0.0, 1.0, n)
    for i in range(1, n):
        x[i] = phi * x[i - 1] + eps[i]
    return mean + x


@pytest.mark.parametrize("phi", [0.0, 0.5, 0.9])
def test_autocorrelation_time_of_ar1(phi):
    # τ_int = (1 + φ)/(1 − φ): 1, 3, 19 samples. 20 000 samples estimate it to a few per cent.
    tau = integrated_autocorrelation_time(ar1(np.random.default_rng(1), 20_000, phi))
    assert tau == pytest.approx((1 + phi) / (1 - phi), rel=0.12)


def test_confidence_interval_of_an_ar1_mean_has_its_width_and_coverage():
    """AR(1) with φ = 0.8 (τ_int = 9) of known variance 1/(1 − φ²) = 2.78, 1000 samples: the
    standard error of the mean is (σ² τ_int / n)^½ = 0.158, so the 95 % half-width is
    1.96 × 0.158 = 0.31 (t with ≈ 110 degrees of freedom: 0.313). Over 400 independent
    series, the mean half-width must be within 10 % of that, and the interval must cover
    the true mean in 95 % of them: the binomial spread of 400 trials is ±1.1 %, so 91-99 %
    (an estimator that ignored the correlation would cover only ≈ 50 %)."""
    rng = np.random.default_rng(7)
    phi, n, mean = 0.8, 1000, 0.3
    exact = 1.96 * math.sqrt(1 / (1 - phi**2) * (1 + phi) / (1 - phi) / n)
    widths, covered = [], 0
    for _ in range(400):
        ci = mean_confidence_interval(ar1(rng, n, phi, mean))
        widths.append(ci["half_width"])
        covered += abs(ci["mean"] - mean) <= ci["half_width"]
    assert np.mean(widths) == pytest.approx(exact, rel=0.10)
    assert 0.91 <= covered / 400 <= 0.99, covered


def test_too_short_a_series_has_no_interval():
    assert math.isnan(mean_confidence_interval(np.array([1.0, 2.0]))["half_width"])
    assert math.isnan(mean_confidence_interval(np.array([]))["mean"])


def test_drift_and_steady_test():
    t = np.linspace(0.0, 10.0, 201)
    u = 0.3 * (1 + 0.001 * t)  # +0.1 %/s
    assert relative_drift(t, u) == pytest.approx(0.1 / (1 + 0.005), rel=1e-9)  # relative to the mean
    # 0.1 %/s over 10 s is a 1 % change: steady under a 2 % drift tolerance, not under 0.5 %
    d = relative_drift(t, u)
    assert window_is_steady(u, 10.0, d, tolerance=0.02, drift_tolerance=0.02) is True
    assert window_is_steady(u, 10.0, d, tolerance=0.02, drift_tolerance=0.005) is False
    # a flat series with one sample outside the ±2 % band fails the paper's rule
    flat = np.full(201, 0.3)
    flat[100] = 0.31
    assert window_is_steady(flat, 10.0, 0.0, tolerance=0.02, drift_tolerance=0.005) is False
