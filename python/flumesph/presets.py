"""Built-in cases. Each is a partial case dict on top of the schema defaults."""
from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path
from typing import Any

DATA = Path(__file__).resolve().parent / "data"


@dataclass(frozen=True)
class Preset:
    """`data`: the preset's own values, on top of what the scheme gives every case of its
    kind (schema.VALIDATED, schema.ROUGH_BED)."""

    description: str
    data: dict[str, Any]


PRESETS: dict[str, Preset] = {
    "still-water": Preset(
        "A tank of water at rest (0.1 m wide, 50 mm deep): hydrostatic pressure, no drift. Validated numerics: the Fourtakas density diffusion (SPHysics: none).",
        {
            "name": "still-water",
            "domain": {"kind": "tank", "length": 0.1, "height": 0.08, "fluid_blocks": [{"x": [0.0, 0.1], "y": [0.0, 0.05]}]},
            "fluid": {"sound_speed": 10.0},
            # Six wall layers fill the 2h support (two, as SPHysics lays them, let fluid creep
            # into the walls here); no density filter: MLS/Shepard on fluid neighbours only
            # undo the near-wall compression that holds the water up (docs/validation.md).
            # The scheme decides the density diffusion (none in SPHysics).
            "numerics": {"dx": 0.0025, "viscosity": "artificial", "artificial_alpha": 0.1, "density_filter": "none", "wall_layers": 6},
            "initial": {"velocity": "rest"},
            "time": {"t_end": 1.0},
            "output": {"snapshot_interval": 0.1, "timeseries_interval": 0.01},
        },
    ),
    "poiseuille": Preset(
        "Transient plane Poiseuille flow (Morris, Fox & Zhu 1997): plates 1 mm apart, ν = 1e-6 m²/s, F = 2e-4 m/s². Verifies SPHysics' laminar viscosity and walls: SPHysics numerics (the channel has no validated alternative).",
        {
            "name": "poiseuille",
            "domain": {"kind": "channel", "length": 0.001, "height": 0.001, "gravity": 0.0},
            "fluid": {"viscosity": 1.0e-6, "sound_speed": 0.01},
            "numerics": {"scheme": "sphysics", "dx": 5.0e-5, "density_filter": "none", "wall_layers": 6},
            "body_force": {"x": 2.0e-4},
            "initial": {"velocity": "rest"},
            "time": {"t_end": 1.0},
            "output": {"snapshot_interval": 0.1, "timeseries_interval": 0.01},
        },
    ),
    "incline": Preset(
        "Laminar free-surface flow down a periodic incline (20 mm deep, S₀ = 0.02, ν = 5e-3 m²/s): u(y) = (g sinθ/ν)(Hy − y²/2). Verifies SPHysics' laminar viscosity: SPHysics numerics (the validated flume numerics' wall offset moves this laminar profile's no-slip plane: 7 % error, docs/validation.md).",
        {
            "name": "incline",
            "domain": {"kind": "flume", "length": 0.02, "depth": 0.02, "slope": 0.02},
            "fluid": {"viscosity": 5.0e-3, "sound_speed": 10.0},
            "numerics": {"scheme": "sphysics", "dx": 0.001},
            "initial": {"velocity": "rest"},
            "time": {"t_end": 0.3},
            "output": {"snapshot_interval": 0.05, "timeseries_interval": 0.002},
        },
    ),
    "flume": Preset(
        "The paper's numerical channel over a smooth bed: 0.2 m periodic, 46 mm deep, Δx 1.5 mm, laminar + Smagorinsky SPS, MLS/30, c₀ 60 m/s, S₀ 0.004. SPHysics numerics: the channel SPHysics 2D's speed is measured on (flumesph bench).",
        {
            "name": "flume",
            "domain": {"kind": "flume", "length": 0.2, "depth": 0.046, "slope": 0.004},
            "fluid": {"sound_speed": 60.0},
            "numerics": {"scheme": "sphysics", "dx": 0.0015, "h_over_dx": 1.5, "kernel": "cubic-spline", "cfl": 0.15, "xsph_epsilon": 0.0, "density_filter": "mls", "filter_interval": 30},
            "turbulence": {"model": "smagorinsky"},
            "initial": {"velocity": 0.28},
            "time": {"t_end": 2.0},
            "output": {"snapshot_interval": 0.5, "timeseries_interval": 0.01},
        },
    ),
    "dam-break": Preset(
        "The collapse of a water column a = 57.15 mm wide and 2a high (Martin & Moyce 1952, n² = 2, their a = 2¼ in) in a tank 7a long: the surge front Z = x/a against T = t (2g/a)^½ and their measured fronts (validation.dam_break_front). Δx = a/24, c₀ 15 m/s, artificial viscosity α 0.1, 6 wall layers. Validated numerics: Fourtakas density diffusion (SPHysics: none).",
        {
            "name": "dam-break",
            "domain": {"kind": "tank", "length": 7 * 0.05715, "height": 0.15, "fluid_blocks": [{"x": [0.0, 0.05715], "y": [0.0, 2 * 0.05715]}]},
            "fluid": {"sound_speed": 15.0},
            "numerics": {"dx": 0.05715 / 24, "viscosity": "artificial", "artificial_alpha": 0.1, "density_filter": "none", "wall_layers": 6},
            "initial": {"velocity": "rest"},
            "time": {"t_end": 0.18},
            "output": {"snapshot_interval": 0.02, "timeseries_interval": 0.002},
        },
    ),
    "taylor-green": Preset(
        "The 2D Taylor-Green vortex (Taylor & Green 1937) in a 1 m doubly periodic box, 100² particles, U = 1 m/s, Re = UL/ν = 100: its kinetic energy decays as exp(−16π²νt/L²), so the measured decay against that rate is the scheme's numerical dissipation (docs/research.md). c₀ = 10 U. Validated numerics (SPHysics' in a box: cubic spline, MLS/30, background pressure ρ₀U²); numerics.scheme = \"low-dissipation\": the transport-velocity shift, no background pressure.",
        {
            "name": "taylor-green",
            "domain": {"kind": "box", "length": 1.0, "height": 1.0, "gravity": 0.0},
            "fluid": {"viscosity": 0.01, "sound_speed": 10.0},
            "numerics": {"dx": 0.01},
            "initial": {"velocity": "taylor-green", "speed": 1.0},
            "time": {"t_end": 1.0},
            "output": {"snapshot_interval": 0.1, "timeseries_interval": 0.005},
        },
    ),
    "standing-wave": Preset(
        "A linear standing gravity wave in a 0.2 m periodic flume, 0.1 m of still water (kd = π), amplitude 4 mm (ka = 0.13), ν = 1e-6 m²/s, Δx 2.5 mm (80 particles per wavelength, 1.6 per amplitude): its period against Airy's ω² = gk tanh kd and its loss of amplitude per period against the viscous decay exp(−2νk²t) measure the scheme's numerical dissipation at a free surface (docs/research.md). Validated flume numerics (they lose the wave after 3 s); numerics.scheme = \"low-dissipation\" adds Fourtakas density diffusion.",
        {
            "name": "standing-wave",
            "domain": {"kind": "flume", "length": 0.2, "depth": 0.1, "slope": 0.0},
            "fluid": {"sound_speed": 10.0},
            "numerics": {"dx": 0.0025},
            "initial": {"velocity": "standing-wave", "wave_amplitude": 0.004},
            "time": {"t_end": 3.6},
            "output": {"snapshot_interval": 0.1, "timeseries_interval": 0.005},
        },
    ),
}


def _read_table(name: str) -> list[dict[str, str]]:
    with open(DATA / name, encoding="utf-8") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


TABLE1 = {int(r["condition"]): r for r in _read_table("table1_flow_conditions.csv")}
TABLE2 = {int(r["condition"]): r for r in _read_table("table2_water_surface.csv")}

SPHERE_DIAMETER = 0.025  # m
DATUM_BELOW_TOP = 0.004  # m: the measurement datum y₀ is 4 mm below the sphere tops


def condition(n: int) -> Preset:
    """Laboratory condition n of the paper's Table 1 (physics.md section 2)."""
    r = TABLE1[n]
    h_w = float(r["depth_mm"]) * 1e-3
    hd = (0.4 if n <= 5 else 0.32) * SPHERE_DIAMETER
    depth = h_w + hd - DATUM_BELOW_TOP  # total SPH depth H above the flume bed
    U = float(r["mean_velocity_ms"])
    reference = {
        "mean_velocity": U,
        "depth": float(TABLE2[n]["measured_depth_mm"]) * 1e-3 if n in TABLE2 else h_w,
        "shear_velocity": float(r["shear_velocity_ms"]),
        "hydraulic_roughness": float(r["hydraulic_roughness_mm"]) * 1e-3,
    }
    if n in TABLE2:
        reference["surface_sigma"] = float(TABLE2[n]["measured_sigma_mm"]) * 1e-3
    # Only what is Table 1's: the geometry of the flume and its bed, and the measured data.
    # The closure, the drag's constant and form, the numerics and the run protocol are those of
    # every rough-bed flume under the scheme (schema.ROUGH_BED, Case._rough_bed_protocol).
    return Preset(
        f"Laboratory condition {n} (Table 1): h_w = {h_w * 1e3:g} mm, S₀ = {r['bed_slope']}, U = {U:g} m/s; "
        f"spheres D = 25 mm, h_d = {hd * 1e3:g} mm, mixing-length SPS, bed drag. Validated numerics at Δx 1.5 mm from the column profile, window T-2.5T (T = U/(2gS₀)).",
        {
            "name": f"condition-{n}",
            "domain": {"kind": "flume", "length": 0.2, "depth": round(depth, 9), "slope": float(r["bed_slope"])},
            "bed": {"drag": True, "sphere_diameter": SPHERE_DIAMETER, "roughness_height": round(hd, 9), "datum_below_top": DATUM_BELOW_TOP},
            "reference": reference,
            "output": {"snapshot_interval": 1.0, "timeseries_interval": 0.05},
        },
    )


for _n in sorted(TABLE1):
    PRESETS[f"condition-{_n}"] = condition(_n)
