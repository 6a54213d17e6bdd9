"""The fluid's geometric extent against its SPH volume, snapshot by snapshot.

For each snapshot of a flume run it prints the top of the fluid (the highest fluid particle in
each 1 cm of length, averaged, mm), the lowest fluid particle (mm), the mean fluid density
(kg/m³) and the SPH volume Σ m/ρ (cm² per unit width). With fixed masses the SPH volume is
conserved; when the top moves while Σ m/ρ does not, the particle spacing has drifted away
from the particles' volumes m/ρ (docs/research.md, the drift of the ordered numerics over 120 s).

Usage: python tools/fluid_extent.py RUN_DIR [--every K]  (every K-th snapshot, default 5)
"""
import argparse
from pathlib import Path

import numpy as np

from flumesph.output import read_vtp

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("run", type=Path, help="run directory")
parser.add_argument("--every", type=int, default=5, help="every K-th snapshot (default 5)")
args = parser.parse_args()
every = args.every
run = args.run
for snap in sorted((run / "snapshots").glob("particles_*.vtp"))[::every]:
    s = read_vtp(snap)
    fluid = s["is_wall"] == 0
    x, y = s["points"][fluid, 0], s["points"][fluid, 1]
    column = np.floor(x / 0.01).astype(int)
    top = np.mean([y[column == c].max() for c in np.unique(column)])
    volume = np.sum(s["mass"][fluid] / s["rho"][fluid])
    print(f"{s['time']:7.1f} s: top {1e3 * top:6.2f} mm, bottom {1e3 * y.min():5.2f} mm, "
          f"mean rho {s['rho'][fluid].mean():9.3f} kg/m3, sum m/rho {1e4 * volume:7.3f} cm2")
