"""How far each initial row of fluid particles has moved vertically, snapshot by snapshot.

The fluid particles of a flume run start on a lattice of rows at (k + 1/2) Δx above the bed
line. Following each particle by its id, this prints the mean vertical displacement (mm) of
the particles of every initial row, bottom row first, at the snapshots asked for. A
displacement that grows linearly with the row's height is a uniform vertical strain of the
whole layer; one that sits in the top rows is a compaction from the surface
(docs/research.md, the drift of the ordered numerics). Compare with tools/fluid_extent.py,
which shows whether Σ m/ρ moved with it. Reads the run's case.toml and snapshots only.

Usage: python tools/row_drift.py RUN_DIR K [K ...]  (snapshot numbers, e.g. 6 12 18;
the first snapshot, 0, is the reference)
"""
import argparse
from pathlib import Path

import numpy as np

from flumesph import Case
from flumesph.output import read_vtp

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("run", type=Path, help="run directory")
parser.add_argument("snapshots", nargs="+", type=int, help="snapshot numbers (particles_K.vtp)")
args = parser.parse_args()
dx = Case.from_toml(args.run / "case.toml")["numerics.dx"]


def snapshot(k: int) -> dict:
    return read_vtp(args.run / "snapshots" / f"particles_{k:06d}.vtp")


s0 = snapshot(0)
fluid = s0["is_wall"] == 0
ids, y0 = s0["id"][fluid], s0["points"][fluid, 1]
row = np.round(y0 / dx - 0.5).astype(int)
print(f"{args.run}: Δx = {1e3 * dx:.2f} mm, {row.max() + 1} rows; mean vertical displacement of each initial row since t = {s0['time']:.1f} s, mm")
for k in args.snapshots:
    s = snapshot(k)
    f = s["is_wall"] == 0
    y_of = dict(zip(s["id"][f], s["points"][f, 1]))
    d = np.array([y_of[i] for i in ids]) - y0
    means = [d[row == r].mean() for r in range(row.max() + 1)]
    print(f"  {s['time']:6.1f} s: " + " ".join(f"{1e3 * m:+.3f}" for m in means))
