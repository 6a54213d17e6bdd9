"""How ordered the fluid particles of a flume run are, snapshot by snapshot.

For the interior fluid particles (y > 3 Δx above the bed line and more than 3 Δx below the
99th percentile of the fluid's height) it prints
the fraction whose nearest neighbour is closer than 0.7 Δx ("paired": on the initial lattice
every nearest neighbour is at 1 Δx) and the standard deviation of the nearest-neighbour
distance in Δx (0 on the lattice), and the row coherence R = |mean(exp(2πi y/Δx))| of the
same particles (1 while every particle sits on one of the initial lattice's rows, near 0 while
the rows re-form; rows that re-form at another height bring it back up), and the widest band
of height with no fluid particle in it, in Δx, with its height in mm (about 1 Δx while the
rows stay Δx apart; more where rows have come apart). Periodic in x with the run's period. Reads the run's
case.toml and snapshots/particles_*.vtp only.

Usage: python tools/particle_order.py RUN_DIR [RUN_DIR ...] [--every K]  (every K-th snapshot, default 3)
"""
import argparse
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from flumesph import Case
from flumesph.output import read_vtp

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("runs", nargs="+", type=Path, help="run directories")
parser.add_argument("--every", type=int, default=3, help="every K-th snapshot (default 3)")
args = parser.parse_args()
every = args.every
for run in args.runs:
    case = Case.from_toml(run / "case.toml")
    dx = case["numerics.dx"]
    period = round(case["domain.length"] / dx) * dx
    cells = []
    for snap in sorted((run / "snapshots").glob("particles_*.vtp"))[::every]:
        s = read_vtp(snap)
        fluid = s["is_wall"] == 0
        x, y = np.mod(s["points"][fluid, 0], period), s["points"][fluid, 1]
        pts = np.c_[x, y - y.min()]
        d, _ = cKDTree(pts, boxsize=[period, 1e9]).query(pts, k=2)
        nn = d[:, 1] / dx
        inner = (y > 3 * dx) & (y < np.percentile(y, 99) - 3 * dx)
        rows = abs(np.mean(np.exp(2j * np.pi * y[inner] / dx)))
        ys = np.sort(y)
        k = int(np.argmax(np.diff(ys)))
        gap = f"{(ys[k + 1] - ys[k]) / dx:.2f} at {500 * (ys[k] + ys[k + 1]):.1f}"
        cells.append(f"{s['time']:.0f} s: {(nn[inner] < 0.7).mean():.2f}/{nn[inner].std():.3f}/{rows:.2f}/{gap}")
    print(f"{run}: paired fraction / nearest-neighbour spread (Δx) / row coherence / widest empty band (Δx) at (mm) at " + ", ".join(cells))
