"""Numerical dissipation against exact solutions, at the resolutions docs/research.md
("Numerical dissipation") reports: the Taylor-Green vortex's decay rate and the standing
wave's period and amplitude loss. Slow (a minute or two each): `pytest -m slow`.

The bounds are the measured values with a margin for the machine (f64 results are the same
bits on every x86-64, so the margin covers only a change of the code); the issue's targets
are asserted where they are met and recorded as missed where they are not."""
import math

import pytest

from flumesph import Case, Simulation
from flumesph.dissipation import energy_decay, standing_wave, taylor_green_exact_rate

pytestmark = pytest.mark.slow


def tg_ratio(scheme: str, re: int, n: int) -> float:
    case = Case.preset("taylor-green").with_overrides({"numerics.scheme": scheme, "numerics.dx": 1.0 / n, "fluid.viscosity": 1.0 / re})
    sim = Simulation(case)
    sim.run(progress=False)
    t, e = sim.timeseries.column("time_s"), sim.timeseries.column("kinetic_energy_j_per_m")
    return energy_decay(t, e, taylor_green_exact_rate(1.0 / re, 1.0)).ratio


def test_taylor_green_at_re_100_decays_at_the_exact_rate_with_low_dissipation():
    # measured 0.988 at 100²; validated 1.76
    assert tg_ratio("low-dissipation", 100, 100) == pytest.approx(1.0, abs=0.03)


def test_taylor_green_at_re_1000_low_dissipation_against_validated():
    # the target is within 5 % of exact at 100²: measured 1.108, a miss by 6 %;
    # validated measured 3.61. Asserted: the measured state, and the factor between them.
    low, validated = tg_ratio("low-dissipation", 1000, 100), tg_ratio("validated", 1000, 100)
    assert 1.0 <= low < 1.15
    assert validated > 3 * low


def test_the_standing_wave_keeps_its_period_and_most_of_its_amplitude():
    # Δx 2.5 mm (80 particles per wavelength, 1.6 per amplitude), 10 periods: the period
    # within 1 % of Airy's (measured −0.39 %); the amplitude kept per period 0.980 (the issue's
    # target of 0.99 missed), asserted > 0.97
    case = Case.preset("standing-wave").with_overrides({"numerics.scheme": "low-dissipation"})
    sim = Simulation(case)
    sim.run(progress=False)
    t, e = sim.timeseries.column("time_s"), sim.timeseries.column("kinetic_energy_j_per_m")
    fit = standing_wave(t, e, 0.2, 0.1, case["fluid.viscosity"])
    assert abs(fit.period_error) < 0.01
    assert 0.97 < fit.amplitude_kept_per_period < 1.0
    assert fit.peaks >= 18
    assert math.isfinite(fit.numerical_viscosity_m2s)
