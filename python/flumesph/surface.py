"""Water-surface gauges by particle divergence (paper Eq. 22, physics.md section 3).

At each gauge x, ∇·r (2 inside the fluid in 2D, falling through the surface as the kernel
support empties) is evaluated by the core's probe on points `surface.resolution` apart on
a vertical line through the surface region; the elevation is the point where ∇·r is
closest to `surface.threshold` (1.4). The line spans 2Δx below to 1Δx above the highest
fluid particle near the gauge, so it always brackets the crossing. Sampled every
`surface.interval` (50 Hz) inside the statistics window.
"""
from __future__ import annotations

import numpy as np

from .analysis import fluctuations
from .sampling import FlowState


class SurfaceGauges:
    def __init__(self, case) -> None:
        self.case = case
        self.dx = case["numerics.dx"]
        self.h = case.h
        x0, x1 = case.gauge_range
        self.x = np.arange(x0, x1 + 1e-12, case["surface.spacing"])
        self.res = case["surface.resolution"]
        self.threshold = case["surface.threshold"]
        self.offsets = np.arange(-2 * self.dx, self.dx + 1e-12, self.res)
        self.t: list[float] = []
        self.elevation: list[np.ndarray] = []

    def measure(self, sim: FlowState) -> np.ndarray:
        """Elevations (m above the flume bed) at the gauges now."""
        p = sim.particles()
        fluid = ~p["is_wall"].astype(bool)
        x, y = p["x"][fluid], p["y"][fluid]
        L = self.case["domain.length"]
        top = np.empty(len(self.x))
        for i, xg in enumerate(self.x):  # 65 gauges: a loop over gauges, not particles
            d = np.abs((x - xg + 0.5 * L) % L - 0.5 * L)
            near = d < self.h
            top[i] = y[near].max() if near.any() else y.max()
        Y = top[:, None] + self.offsets[None, :]
        X = np.broadcast_to(self.x[:, None], Y.shape)
        q = sim.probe(X.ravel(), Y.ravel())
        div = np.nan_to_num(q["div_r"].reshape(Y.shape), nan=0.0)
        k = np.argmin(np.abs(div - self.threshold), axis=1)
        return Y[np.arange(len(self.x)), k]

    def sample(self, sim: FlowState) -> None:
        self.t.append(sim.time)
        self.elevation.append(self.measure(sim))

    def state_dict(self) -> dict:
        """The samples so far: times (s) and the (samples, gauges) elevation array (m)."""
        return {"t": list(self.t), "elevation": self.array()}

    def load_state_dict(self, state: dict) -> None:
        self.t = [float(t) for t in state["t"]]
        self.elevation = list(np.asarray(state["elevation"]))

    def array(self) -> np.ndarray:
        return np.array(self.elevation) if self.elevation else np.empty((0, len(self.x)))

    def dataset(self):
        """surface.nc content as an xarray Dataset (time × gauge)."""
        import xarray as xr

        e = self.array()
        return xr.Dataset(
            {"elevation": (("time", "x"), e, {"units": "m", "long_name": "water-surface elevation above the flume bed (∇·r method)"})},
            coords={
                "time": ("time", np.array(self.t), {"units": "s", "long_name": "simulated time"}),
                "x": ("x", self.x, {"units": "m", "long_name": "gauge position"}),
            },
            attrs={
                "datum_m": self.case.datum,
                "threshold": self.threshold,
                "resolution_m": self.res,
                "case": self.case.name,
                "Conventions": "CF-1.8",
                "source": "flumesph",
            },
        )

    def summary(self, still_sigma: float | None = None) -> dict:
        """The gauges' depth (∇·r threshold) and σ of h' (`analysis.fluctuations`); with
        `still_sigma` (m, `still_tank_sigma`), also that noise floor and whether σ stands
        above it (more than LATTICE_NOISE_FACTOR times)."""
        e = self.array()
        if len(e) < 2:
            return {}
        sigma = float(fluctuations(e).std())
        out = {
            "water_depth_divr_mm": float(1e3 * (e.mean() - self.case.datum)),
            "surface_sigma_mm": 1e3 * sigma,
            "surface_samples": int(len(e)),
        }
        if still_sigma is not None:
            out["surface_sigma_still_tank_mm"] = 1e3 * still_sigma
            out["surface_sigma_above_lattice_noise"] = bool(sigma > LATTICE_NOISE_FACTOR * still_sigma)
        return out


# σ of a flowing surface counts as measured only above this many times the still-tank σ at
# the same Δx: below it, a fifth or more of its variance (1/3²) would be the gauges' own noise.
LATTICE_NOISE_FACTOR = 3.0
