"""Numerical dissipation measured against exact solutions: the decay of the Taylor-Green
vortex and of a standing gravity wave, from a run's kinetic energy (timeseries.csv's
`kinetic_energy_j_per_m`). docs/research.md, "Numerical dissipation", holds the numbers.

Taylor-Green (Taylor & Green 1937): in a box of side L the vortex's kinetic energy decays as
exp(−16π²νt/L²) exactly (the Navier-Stokes solution; the nonlinear term is a pressure
gradient). A scheme's excess decay rate is a numerical viscosity ν_num = (rate − exact)/(16π²/L²).

Standing wave (Airy; Lamb 1932 §227, §348): η = a cos kx sin ωt, ω² = gk tanh kd, the
amplitude decaying as exp(−2νk²t) (deep water, Lamb's free-surface dissipation; the bed's
boundary layer adds little where kd ≳ π). The kinetic energy oscillates at 2ω as a²cos²ωt,
so its successive maxima, T/2 apart, fall as the amplitude squared.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Decay:
    """An exponential decay rate fitted to ln E(t), 1/s, with its 95 % interval."""

    rate_per_s: float
    ci95_per_s: float
    exact_per_s: float

    @property
    def ratio(self) -> float:
        """Measured over exact rate."""
        return self.rate_per_s / self.exact_per_s


def taylor_green_exact_rate(viscosity: float, length: float) -> float:
    """The kinetic energy's decay rate 16π²ν/L², 1/s."""
    return 16.0 * math.pi**2 * viscosity / length**2


def energy_decay(t: np.ndarray, energy: np.ndarray, exact_rate: float, skip: float = 0.05) -> Decay:
    """The least-squares rate of ln E against t over the run less its first `skip` of the
    time (the start-up's acoustic transient), with the 95 % interval of the slope."""
    t, energy = np.asarray(t, float), np.asarray(energy, float)
    keep = (t >= t[0] + skip * (t[-1] - t[0])) & (energy > 0)
    tt, y = t[keep], np.log(energy[keep])
    if tt.size < 3:
        raise ValueError("fewer than 3 energy samples to fit a decay rate to")
    a = np.vstack([tt, np.ones_like(tt)]).T
    (slope, icpt), res, *_ = np.linalg.lstsq(a, y, rcond=None)
    resid = y - (slope * tt + icpt)
    s2 = float(resid @ resid) / max(1, tt.size - 2)
    se = math.sqrt(s2 / float(((tt - tt.mean()) ** 2).sum()))
    return Decay(rate_per_s=-float(slope), ci95_per_s=1.96 * se, exact_per_s=exact_rate)


def numerical_viscosity_taylor_green(decay: Decay, length: float) -> float:
    """ν_num = (measured − exact rate) L²/(16π²), m²/s."""
    return (decay.rate_per_s - decay.exact_per_s) * length**2 / (16.0 * math.pi**2)


def airy(wavelength: float, depth: float, gravity: float = 9.81) -> tuple[float, float]:
    """(ω rad/s, T s) of linear waves: ω² = gk tanh kd."""
    k = 2.0 * math.pi / wavelength
    omega = math.sqrt(gravity * k * math.tanh(k * depth))
    return omega, 2.0 * math.pi / omega


@dataclass(frozen=True)
class WaveFit:
    """A standing wave measured from its kinetic energy's maxima."""

    period_s: float
    airy_period_s: float
    amplitude_kept_per_period: float  # a(t + T)/a(t), from the maxima's decay
    viscous_kept_per_period: float  # exp(−2νk²T) of linear theory
    numerical_viscosity_m2s: float  # ν giving the measured loss, less the fluid's
    peaks: int

    @property
    def period_error(self) -> float:
        return self.period_s / self.airy_period_s - 1.0


def _peaks(t: np.ndarray, e: np.ndarray, half_period: float) -> tuple[np.ndarray, np.ndarray]:
    """Times and values of the maxima of e, one in each window of ±`half_period`/2 around
    n·half_period (n ≥ 1): the window's largest sample refined by a least-squares parabola
    through the samples within ±half_period/4 of it (the kinetic energy carries the pressure
    waves' ripple, so a three-point vertex would follow the ripple)."""
    tp, ep = [], []
    n = 1
    while (n + 0.5) * half_period <= t[-1]:
        sel = np.flatnonzero(np.abs(t - n * half_period) <= 0.5 * half_period)
        n += 1
        if sel.size < 5:
            continue
        k = sel[np.argmax(e[sel])]
        near = np.flatnonzero(np.abs(t - t[k]) <= 0.25 * half_period)
        c2, c1, c0 = np.polyfit(t[near] - t[k], e[near], 2)
        if c2 < 0 and abs(c1 / (2 * c2)) < 0.25 * half_period:
            dt = -c1 / (2 * c2)
            tp.append(t[k] + dt)
            ep.append(c0 + c1 * dt + c2 * dt * dt)
        else:
            tp.append(t[k])
            ep.append(e[k])
    return np.array(tp), np.array(ep)


def standing_wave(t: np.ndarray, energy: np.ndarray, wavelength: float, depth: float, viscosity: float, gravity: float = 9.81) -> WaveFit:
    """Period and decay of a standing wave started at its level phase (the kinetic energy
    largest at t = 0): the maxima of E after the start, about T/2 apart (found in windows
    around Airy's n T/2, so the period must lie within ±25 % of Airy's), their times fitted
    by a line in n (period) and ln E by a line in time (the decay of a², so the amplitude's
    rate is half of it)."""
    t, energy = np.asarray(t, float), np.asarray(energy, float)
    _, t_airy = airy(wavelength, depth, gravity)
    tp, ep = _peaks(t, energy, 0.5 * t_airy)
    if tp.size < 3:
        raise ValueError(f"{tp.size} maxima of the kinetic energy: too few to fit a period (run several periods)")
    n = np.rint(tp / (0.5 * t_airy))
    half, _ = np.polyfit(n, tp, 1)
    rate_e, _ = np.polyfit(tp, np.log(ep), 1)
    period = 2.0 * half
    kept = math.exp(0.5 * rate_e * period)
    k = 2.0 * math.pi / wavelength
    viscous = math.exp(-2.0 * viscosity * k * k * period)
    nu_total = -0.5 * rate_e / (2.0 * k * k)
    return WaveFit(period, t_airy, kept, viscous, nu_total - viscosity, int(tp.size))
