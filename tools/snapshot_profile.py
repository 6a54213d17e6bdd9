"""A run's mean velocity profile from its snapshots, against another run's profiles.csv.

For a run whose statistics window has not begun (or a stretch of a run outside it), this
averages the fluid particles' u over the snapshots asked for, in layers Δx thick centred on
the initial rows ((k + 1/2) Δx above the bed line), and prints u(y) beside the other run's
time-averaged profile (interpolated to the same heights), with the RMS and the mean of the
difference in % of the other run's depth-averaged velocity. A handful of instantaneous
snapshots carries the turbulent fluctuations (a few % of U per layer and snapshot), and
particle layers are not the Shepard probe of profiles.csv, so this is an early look, not the
target-2 comparison (that is tools/compare_runs.py on two finished windows).

Usage: python tools/snapshot_profile.py RUN_DIR OTHER_RUN_DIR K [K ...]  (snapshot numbers)
"""
import argparse
import json
from pathlib import Path

import numpy as np

from flumesph import Case
from flumesph.output import read_vtp
from flumesph.validation import read_profiles

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("run", type=Path, help="run directory whose snapshots are averaged")
parser.add_argument("other", type=Path, help="run directory with profiles.csv and summary.json")
parser.add_argument("snapshots", nargs="+", type=int, help="snapshot numbers (particles_K.vtp)")
args = parser.parse_args()

dx = Case.from_toml(args.run / "case.toml")["numerics.dx"]
snaps = [read_vtp(args.run / "snapshots" / f"particles_{k:06d}.vtp") for k in args.snapshots]
times = [s["time"] for s in snaps]
fluid = [~s["is_wall"].astype(bool) for s in snaps]
layer = np.floor(np.concatenate([s["points"][f, 1] for s, f in zip(snaps, fluid)]) / dx).astype(int)
u_all = np.concatenate([s["velocity"][f, 0] for s, f in zip(snaps, fluid)])
above = layer >= 0  # fluid pushed below the bed line, if any, is left out
counts = np.bincount(layer[above])
sums = np.bincount(layer[above], weights=u_all[above])
layers = np.flatnonzero(counts)
y = (layers + 0.5) * dx
u = sums[layers] / counts[layers]

prof = read_profiles(args.other)
U = json.loads((args.other / "summary.json").read_text())["depth_averaged_velocity_ms"]
ok = np.isfinite(prof["u_ms"])
top = prof["y_m"][ok].max()
inside = y <= top
u_other = np.interp(y[inside], prof["y_m"][ok], prof["u_ms"][ok])
print(f"{args.run}: snapshots at t = {', '.join(f'{t:.1f}' for t in times)} s; {args.other}: U = {U:.4f} m/s")
print("   y (mm)   u run (m/s)   u other (m/s)")
for yi, ui, uo in zip(y[inside], u[inside], u_other):
    print(f"{1e3 * yi:9.2f} {ui:13.4f} {uo:15.4f}")
d = u[inside] - u_other
print(f"difference over {inside.sum()} layers below {1e3 * top:.1f} mm: RMS {100 * np.sqrt(np.mean(d**2)) / U:.2f} % of U, mean {100 * d.mean() / U:+.2f} % of U")
