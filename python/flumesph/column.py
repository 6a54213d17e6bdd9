"""The 1D column model: steady uniform open-channel flow in one vertical column with the
same laminar viscosity, mixing-length eddy viscosity (or the Smagorinsky one, a constant
mixing length C_s Δ in a column) and sphere-bed drag as the SPH model.

    0 = g_x + f_x + (1/ρ) dτ/dy − C_d l_r(y) u|u| / (Δx_d b),
    τ/ρ = (ν + l_m(y)² |du/dy|) du/dy,     u(0) = 0 (flume bed),   τ(H) = 0 (free surface),

with l_m(y) = κ y for y ≤ (λ/κ) H, λ H above (y from the flume bed, the zero-velocity level
that the SPH model also uses), l_r the half chord of spheres of diameter D whose tops are at
h_d, and Δx_d the particle spacing (paper form) or 1.5 mm (resolution-independent form).

Solved by shooting from the surface: for a trial surface velocity u_s, integrate τ and u
down to the bed (du/dy from the quadratic τ/ρ = ν u' + l_m² u'|u'|, midpoint rule on a
fine grid); u(0) grows monotonically with u_s (more drag carries more of the weight, so less
shear remains below), so the root u(0) = 0 is bracketed and found by vectorised bisection
(many trial u_s at once, and many cases at once in `solve_many`). About 0.1 s per case.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any, Protocol, Sequence

import numpy as np

from . import _core
from .errors import CaseError



class CaseFields(Protocol):
    """What the column model reads of a case (`case.Case` is one): a resolved field by its
    dotted key, the datum y₀ in m and the tilted gravity in m/s². A protocol, so that the
    column sits below the case it serves."""

    @property
    def datum(self) -> float: ...

    def __getitem__(self, key: str) -> Any: ...

    def gravity_vector(self) -> tuple[float, float]: ...

REFERENCE_DX = 0.0015  # m, where the two drag forms coincide (crates/flumesph-core/src/bed/drag.rs)


@dataclass(frozen=True)
class ColumnParameters:
    depth: float  # H, m, above the flume bed
    gx: float  # streamwise acceleration g sinθ + f_x, m/s²
    nu: float  # m²/s
    turbulence: bool
    kappa: float
    lam: float
    drag: bool
    sphere_diameter: float  # m
    roughness_height: float  # h_d, m
    drag_coefficient: float
    drag_length: float  # Δx_d, m
    unit_width: float  # b, m
    datum: float  # y0 = h_d − 4 mm, m: the depth-average is taken over [y0, H]
    # Smagorinsky closure: ν_t = (C_s Δ)²|S| is, in a column (|S| = |du/dy|), a mixing length
    # that is the constant C_s Δ; 0 when the case uses another closure.
    smagorinsky_length: float = 0.0

    @classmethod
    def from_case(cls, case: CaseFields) -> "ColumnParameters":
        if case["domain.kind"] != "flume":
            raise ValueError(f"the column model needs domain.kind = \"flume\", not \"{case['domain.kind']}\"")
        gx = case.gravity_vector()[0] + case["body_force.x"]
        drag = bool(case["bed.drag"])
        dx = case["numerics.dx"]
        return cls(
            # the depth the SPH geometry lays out (exactly domain.depth)
            depth=case["domain.depth"],
            gx=gx,
            nu=case["fluid.viscosity"] if case["numerics.viscosity"] == "laminar" else 0.0,
            turbulence=case["turbulence.model"] == "mixing-length",
            kappa=case["turbulence.kappa"],
            lam=case["turbulence.lambda"],
            drag=drag,
            sphere_diameter=case["bed.sphere_diameter"],
            roughness_height=case["bed.roughness_height"],
            drag_coefficient=case["bed.drag_coefficient"],
            drag_length=REFERENCE_DX if case["bed.drag_form"] == "resolution-independent" else case["numerics.dx"],
            unit_width=case["bed.unit_width"],
            datum=case.datum if drag else 0.0,
            smagorinsky_length=(
                case["turbulence.smagorinsky_cs"] * (case["turbulence.filter_width"] or dx / np.sqrt(2.0))
                if case["turbulence.model"] == "smagorinsky"
                else 0.0
            ),
        )


@dataclass(frozen=True)
class ColumnSolution:
    y_m: np.ndarray
    u_ms: np.ndarray
    tau_pa: np.ndarray  # total shear stress ρ(ν + ν_t) du/dy, for ρ = 1000 kg/m³ scaled by rho
    nu_t_m2s: np.ndarray
    depth_averaged_velocity_ms: float  # mean of u over [datum, H]
    datum_m: float
    surface_velocity_ms: float

    def to_dict(self) -> dict:
        return {
            "depth_averaged_velocity_ms": self.depth_averaged_velocity_ms,
            "surface_velocity_ms": self.surface_velocity_ms,
            "datum_m": self.datum_m,
            "depth_m": float(self.y_m[-1]),
            "y_m": self.y_m.tolist(),
            "u_ms": self.u_ms.tolist(),
            "tau_pa": self.tau_pa.tolist(),
            "nu_t_m2s": self.nu_t_m2s.tolist(),
        }


def half_chord(y: np.ndarray, r: float, h_d: float) -> np.ndarray:
    """l_r(y), m: the core's half chord (the bed drag's), at heights y (m)."""
    return _core.half_chord(np.ascontiguousarray(y, dtype=np.float64), float(r), float(h_d))


def mixing_length(y: np.ndarray, depth: float, kappa: float, lam: float) -> np.ndarray:
    """l_m(y; H), m: the core's mixing length (the closure's), at heights y (m)."""
    return _core.mixing_length(np.ascontiguousarray(y, dtype=np.float64), float(depth), float(kappa), float(lam))


def _shear_rate(tau: np.ndarray, nu: np.ndarray | float, lm2: np.ndarray | float) -> np.ndarray:
    """u' from τ/ρ = ν u' + l_m² u'|u'| (odd in τ)."""
    a = np.abs(tau)
    lm2 = np.asarray(lm2, dtype=float)
    nu = np.asarray(nu, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        turb = (np.sqrt(nu * nu + 4.0 * lm2 * a) - nu) / (2.0 * lm2)
        lam = np.where(nu > 0, a / nu, np.inf)
    rate = np.where(lm2 > 0, turb, lam)
    return np.sign(tau) * rate


@functools.lru_cache(maxsize=64)
def solve(params: ColumnParameters, n: int = 2000, rho: float = 1000.0) -> ColumnSolution:
    """Steady profile u(y) on n intervals of [0, H]. Solved once per parameter set (the
    parameters are a frozen dataclass); the solution's arrays are shared, do not modify."""
    return solve_many((params,), n=n, rho=rho)[0]


def solve_many(params: Sequence[ColumnParameters], n: int = 2000, rho: float = 1000.0) -> list[ColumnSolution]:
    """`solve` for several parameter sets at once: the shooting runs on all of them together
    (rows of one array), which costs about what one set does. Each row's arithmetic is the
    one-set arithmetic, so the solutions are those of `solve` to the bit. Trial surface
    speeds far too high overflow on the way down, which only says they are too high: no
    NumPy warning reaches the caller; a solution that is not finite is a CaseError."""
    with np.errstate(over="ignore", invalid="ignore"):
        out = _solve_many(params, n, rho)
    for p, sol in zip(params, out):
        if not (np.all(np.isfinite(sol.u_ms)) and math.isfinite(sol.depth_averaged_velocity_ms)):
            raise _no_steady_flow(p, float(np.nanmax(np.abs(sol.u_ms))) if np.isfinite(sol.u_ms).any() else math.inf)
    return out


def _solve_many(params: Sequence[ColumnParameters], n: int, rho: float) -> list[ColumnSolution]:
    for p in params:
        if p.nu <= 0 and not p.turbulence and p.smagorinsky_length <= 0:
            raise ValueError("the column model needs a laminar viscosity or a turbulence closure")
        if p.gx <= 0:
            raise ValueError(f"the column model needs a positive streamwise forcing (slope or body force), got {p.gx:g} m/s²")
    m = len(params)
    H = np.array([p.depth for p in params])
    y = np.stack([np.linspace(0.0, p.depth, n + 1) for p in params])
    dy = (H / n)[:, None]
    ym = y[:, :-1] + 0.5 * dy  # midpoints

    def lm2(p: ColumnParameters, yy: np.ndarray) -> np.ndarray:
        if p.turbulence:
            return mixing_length(yy, p.depth, p.kappa, p.lam) ** 2
        return np.full_like(yy, p.smagorinsky_length**2)  # Smagorinsky: constant C_s Δ; laminar: 0

    def cdrag(p: ColumnParameters, yy: np.ndarray) -> np.ndarray:
        if not p.drag:
            return np.zeros_like(yy)
        return p.drag_coefficient * half_chord(yy, 0.5 * p.sphere_diameter, p.roughness_height) / (p.drag_length * p.unit_width)

    lm2_nodes = np.stack([lm2(p, y[r]) for r, p in enumerate(params)])
    lm2_mid = np.stack([lm2(p, ym[r]) for r, p in enumerate(params)])
    cdrag_nodes = np.stack([cdrag(p, y[r]) for r, p in enumerate(params)])
    cdrag_mid = np.stack([cdrag(p, ym[r]) for r, p in enumerate(params)])
    gx = np.array([p.gx for p in params])[:, None]
    nu = np.array([p.nu for p in params])[:, None]

    def shoot(us: np.ndarray, keep: bool = False):
        """Integrate from the surface down for each trial surface velocity (rows: parameter
        sets, columns: trials); returns u(0)."""
        u = us.astype(float).copy()
        tau = np.zeros_like(u)  # τ/ρ
        us_rows = [u.copy()] if keep else None
        taus = [tau.copy()] if keep else None
        for k in range(n, 0, -1):
            # midpoint step from node k down to node k−1
            s = gx - cdrag_nodes[:, k, None] * u * np.abs(u)
            rate = _shear_rate(tau, nu, lm2_nodes[:, k, None])
            u_half = u - 0.5 * dy * rate
            tau_half = tau + 0.5 * dy * s
            s_half = gx - cdrag_mid[:, k - 1, None] * u_half * np.abs(u_half)
            rate_half = _shear_rate(tau_half, nu, lm2_mid[:, k - 1, None])
            u = u - dy * rate_half
            tau = tau + dy * s_half
            if keep:
                us_rows.append(u.copy())
                taus.append(tau.copy())
        if keep:
            return u, np.array(us_rows[::-1]), np.array(taus[::-1])
        return u

    lo = np.zeros(m)
    hi = np.array([max(1.0, 10.0 * math.sqrt(p.gx * p.depth)) for p in params])
    while True:
        low = shoot(hi[:, None])[:, 0] <= 0.0
        if not low.any():
            break
        hi[low] *= 4.0
        if (hi > 1e6).any():
            r = int(np.argmax(hi > 1e6))
            raise _no_steady_flow(params[r], float(hi[r]))
    rows_m = np.arange(m)
    for _ in range(4):
        trial = np.stack([np.linspace(lo[r], hi[r], 33) for r in range(m)])
        u0 = shoot(trial)
        i = (u0 < 0.0).sum(axis=1)  # first trial with u(0) ≥ 0 (u(0) grows with u_s)
        i = np.clip(i, 1, trial.shape[1] - 1)
        lo, hi = trial[rows_m, i - 1], trial[rows_m, i]
    # final: linear interpolation between the bracket ends
    ends = shoot(np.stack([lo, hi], axis=1))
    u_lo, u_hi = ends[:, 0], ends[:, 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        us = np.where(u_hi != u_lo, lo - u_lo * (hi - lo) / (u_hi - u_lo), 0.5 * (lo + hi))
    _, rows, taus = shoot(us[:, None], keep=True)
    out = []
    for r, p in enumerate(params):
        yr = y[r]
        u = rows[:, r, 0]
        tau = taus[:, r, 0]
        u = u - u[0] * (1.0 - yr / p.depth)  # remove the residual bed velocity (≪ 1e-6 m/s)
        rate = _shear_rate(tau, p.nu, lm2_nodes[r])
        nu_t = lm2_nodes[r] * np.abs(rate)
        band = yr >= p.datum
        yb, ub = yr[band], u[band]
        # trapezoidal mean over [datum, H] (the datum is on the grid to within dy)
        u_mean = float(np.sum(0.5 * (ub[1:] + ub[:-1]) * np.diff(yb)) / (yb[-1] - yb[0]))
        out.append(ColumnSolution(yr, u, rho * tau, nu_t, u_mean, p.datum, float(u[-1])))
    return out


def solve_case(case: CaseFields, n: int = 2000) -> ColumnSolution:
    """The steady column-model solution of a case. Raises ValueError where the model does
    not apply (not a flume, no forcing, neither viscosity nor closure), CaseError where it
    finds no steady flow."""
    return solve(ColumnParameters.from_case(case), n=n, rho=case["fluid.density"])


def _no_steady_flow(p: ColumnParameters, fastest: float) -> CaseError:
    """Why the column found no steady flow (or an overflowing one), in the case's fields."""
    if not p.turbulence and p.smagorinsky_length <= 0:
        cause = ('turbulence.model = "none" leaves only the laminar viscosity '
                 f"fluid.viscosity = {p.nu:g} m²/s to carry the bed stress: set turbulence.model = \"mixing-length\"")
    elif not p.drag:
        cause = "nothing resists the flow but the closure over a smooth bed: set bed.drag = true for a bed of spheres"
    else:
        cause = (f"the bed drag (bed.drag_coefficient / bed.unit_width = {p.drag_coefficient / p.unit_width:.3g} 1/m) "
                 f"and the closure do not hold the weight (g sin θ = {p.gx:.3g} m/s² over H = {p.depth:g} m)")
    return CaseError(f"the column model finds no steady flow (surface speeds up to {fastest:.3g} m/s tried): {cause}")


# the run protocol that follows from the column model ------------------------------------
def relaxation_time(case: CaseFields) -> float | None:
    """T = U/(2 g S₀), s: e-folding time of the depth-averaged velocity in the bulk
    momentum balance dU/dt = g S₀ − τ_b/(ρH) with τ_b ∝ U² (None without a slope).
    U is the initial uniform velocity, or the column model's U."""
    slope, g = case["domain.slope"], case["domain.gravity"]
    if case["domain.kind"] != "flume" or slope <= 0 or g <= 0:
        return None
    v = case["initial.velocity"]
    if isinstance(v, float) and v != 0:
        u = abs(v)
    else:
        try:
            u = solve_case(case).depth_averaged_velocity_ms
        except (ValueError, RuntimeError):
            return None
    return u / (2 * g * slope)


def end_time(case: CaseFields) -> float:
    """time.t_end resolved, s: "auto" is 2.5 T after a start from the column profile (with
    time.stop = "converged" the cap, so that a run that stops when converged never runs
    longer than the fixed window), otherwise the paper's 120 s."""
    v = case["time.t_end"]
    if v != "auto":
        return float(v)
    T = relaxation_time(case) if case["initial.velocity"] == "column" else None
    if T is None:
        return 120.0
    return 2.5 * T


def min_window(case: CaseFields) -> float:
    """statistics.min_window resolved, s: "auto" is T after a start from the column profile,
    else 10 s."""
    v = case["statistics.min_window"]
    if v != "auto":
        return float(v)
    T = relaxation_time(case) if case["initial.velocity"] == "column" else None
    return T if T is not None else 10.0


def statistics_start(case: CaseFields) -> float:
    """statistics.start resolved, s: "auto" is T after a start from the column profile
    (never past half the run), otherwise the paper's t_end − 20 s when t_end ≥ 40 s, else
    the second half of the run; "steady" is not known before the run (inf: the statistics
    open the window when the flow passes the steady test, `opening_span`)."""
    v = case["statistics.start"]
    t_end = end_time(case)
    if v == "steady":
        return math.inf
    if v != "auto":
        return float(v)
    if case["initial.velocity"] == "column":
        T = relaxation_time(case)
        if T is not None:
            return min(T, 0.5 * t_end)
    if t_end >= 40.0:
        return t_end - 20.0
    return 0.5 * t_end


def opening_span(case: CaseFields) -> float:
    """statistics.start = "steady": the trailing stretch of the depth-averaged velocity, s,
    that must pass the steady test for the window to open: half of statistics.min_window."""
    return 0.5 * min_window(case)


def soonest_stop(case: CaseFields) -> float:
    """time.stop = "converged": the earliest simulated time, s, at which the rule can end the
    run: the window open (statistics.start, or for "steady" its `opening_span`) and
    statistics.min_window long; never past the cap, time.t_end."""
    opens = opening_span(case) if case["statistics.start"] == "steady" else statistics_start(case)
    return min(end_time(case), opens + min_window(case))
