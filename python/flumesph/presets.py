"""Built-in cases. Each is a partial case dict on top of the schema defaults."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Preset:
    description: str
    data: dict[str, Any]


PRESETS: dict[str, Preset] = {
    "still-water": Preset(
        "A tank of water at rest (0.1 m wide, 50 mm deep): hydrostatic pressure, no drift.",
        {
            "name": "still-water",
            "domain": {"kind": "tank", "length": 0.1, "height": 0.08, "fluid_blocks": [{"x": [0.0, 0.1], "y": [0.0, 0.05]}]},
            "fluid": {"sound_speed": 10.0},
            # Six wall layers fill the 2h support (two, as SPHysics lays them, let fluid creep
            # into the walls here); no density filter: MLS/Shepard on fluid neighbours only
            # undo the near-wall compression that holds the water up (docs/validation.md).
            "numerics": {"dx": 0.0025, "viscosity": "artificial", "artificial_alpha": 0.1, "density_filter": "none", "wall_layers": 6},
            "initial": {"velocity": "rest"},
            "time": {"t_end": 1.0},
            "output": {"snapshot_interval": 0.1, "timeseries_interval": 0.01},
        },
    ),
    "poiseuille": Preset(
        "Transient plane Poiseuille flow (Morris, Fox & Zhu 1997): plates 1 mm apart, ν = 1e-6 m²/s, F = 2e-4 m/s².",
        {
            "name": "poiseuille",
            "domain": {"kind": "channel", "length": 0.001, "height": 0.001, "gravity": 0.0},
            "fluid": {"viscosity": 1.0e-6, "sound_speed": 0.01},
            "numerics": {"dx": 5.0e-5, "density_filter": "none", "wall_layers": 6},
            "body_force": {"x": 2.0e-4},
            "initial": {"velocity": "rest"},
            "time": {"t_end": 1.0},
            "output": {"snapshot_interval": 0.1, "timeseries_interval": 0.01},
        },
    ),
    "incline": Preset(
        "Laminar free-surface flow down a periodic incline (20 mm deep, S₀ = 0.02, ν = 5e-3 m²/s): u(y) = (g sinθ/ν)(Hy − y²/2).",
        {
            "name": "incline",
            "domain": {"kind": "flume", "length": 0.02, "depth": 0.02, "slope": 0.02},
            "fluid": {"viscosity": 5.0e-3, "sound_speed": 10.0},
            "numerics": {"dx": 0.001},
            "initial": {"velocity": "rest"},
            "time": {"t_end": 0.3},
            "output": {"snapshot_interval": 0.05, "timeseries_interval": 0.002},
        },
    ),
    "flume": Preset(
        "The paper's numerical channel over a smooth bed: 0.2 m periodic, 46 mm deep, Δx 1.5 mm, laminar + Smagorinsky SPS, MLS/30, c₀ 60 m/s, S₀ 0.004.",
        {
            "name": "flume",
            "domain": {"kind": "flume", "length": 0.2, "depth": 0.046, "slope": 0.004},
            "fluid": {"sound_speed": 60.0},
            "numerics": {"dx": 0.0015, "h_over_dx": 1.5, "kernel": "cubic-spline", "cfl": 0.15, "xsph_epsilon": 0.0, "density_filter": "mls", "filter_interval": 30},
            "turbulence": {"model": "smagorinsky"},
            "initial": {"velocity": 0.28},
            "time": {"t_end": 2.0},
            "output": {"snapshot_interval": 0.5, "timeseries_interval": 0.01},
        },
    ),
}
