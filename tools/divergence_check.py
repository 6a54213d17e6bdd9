"""The velocity divergence of the bulk fluid as the continuity equation sees it, against a
first-order consistent estimate, snapshot by snapshot.

For each snapshot of a flume run it prints, averaged over the fluid more than 3h from the
lowest fluid particle and from the top (weights m/ρ, 1/s):
- `plain`: Σ_b V_b (v_b − v_a)·∇_a W_ab, the divergence in the solver's continuity equation;
- `corrected`: the trace of the same sum times the inverse of Σ_b V_b (r_b − r_a) ⊗ ∇_a W_ab
  (the kernel-gradient correction of Bonet & Lok 1999), exact for any linear velocity field;
- `du/dy`, the corrected shear, for scale.
A plain mean near zero while the rows still compact means the continuity equation does not
see the strain (docs/research.md, the drift of the ordered numerics). The corrected number
is not a reliable reference on disordered neighbourhoods: in a run without shifting it reads
an expansion ten times the geometry's (validation.md). The snapshot holds the velocity v, not
dr/dt, so a particle shift is in neither number. Wendland C2 or cubic spline, per the run's
case.toml.

Usage: python tools/divergence_check.py RUN_DIR K [K ...]  (snapshot numbers)
"""
import argparse
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from flumesph import Case
from flumesph.output import read_vtp

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("run", type=Path, help="run directory")
parser.add_argument("snapshots", nargs="+", type=int, help="snapshot numbers (particles_K.vtp)")
args = parser.parse_args()
case = Case.from_toml(args.run / "case.toml")
dx, L = case["numerics.dx"], case["domain.length"]
h = case["numerics.h_over_dx"] * dx


def kernel_f(r):
    """F = (1/r) dW/dr, 1/m⁴."""
    q = r / h
    if case["numerics.kernel"] == "wendland-c2":
        return -5 * 7 / (4 * np.pi * h * h) * np.clip(1 - 0.5 * q, 0, None) ** 3 / (h * h)
    a = 10 / (7 * np.pi * h * h)
    return np.where(q < 1, a * (-3 * q + 2.25 * q * q), a * (-0.75 * (2 - q) ** 2)) / (h * r)


rows = []
for k in args.snapshots:
    s = read_vtp(args.run / "snapshots" / f"particles_{k:06d}.vtp")
    pos = s["points"][:, :2] + [0.0, 1.0]  # lifted so that the tree's box holds every y
    pos[:, 0] %= L
    vel, vol, fluid = s["velocity"][:, :2], s["mass"] / s["rho"], s["is_wall"] == 0
    n = len(pos)
    pairs = cKDTree(pos, boxsize=[L, 1e9]).query_pairs(2 * h, output_type="ndarray")
    a, b = np.r_[pairs[:, 0], pairs[:, 1]], np.r_[pairs[:, 1], pairs[:, 0]]
    r_ab = pos[a] - pos[b]
    r_ab[:, 0] -= L * np.round(r_ab[:, 0] / L)
    grad = kernel_f(np.hypot(*r_ab.T))[:, None] * r_ab  # ∇_a W_ab
    dv = vel[b] - vel[a]
    plain = np.bincount(a, vol[b] * np.sum(dv * grad, axis=1), n)
    moment = np.zeros((n, 2, 2))
    vgrad = np.zeros((n, 2, 2))
    for i in range(2):
        for j in range(2):
            moment[:, i, j] = np.bincount(a, vol[b] * -r_ab[:, i] * grad[:, j], n)
            vgrad[:, i, j] = np.bincount(a, vol[b] * dv[:, i] * grad[:, j], n)
    y = pos[:, 1]
    bulk = fluid & (y > y[fluid].min() + 3 * h) & (y < np.quantile(y[fluid], 0.995) - 3 * h)
    corrected = np.einsum("nij,njk->nik", vgrad[bulk], np.linalg.inv(moment[bulk]))
    w = vol[bulk]
    row = (np.average(plain[bulk], weights=w), np.average(corrected[:, 0, 0] + corrected[:, 1, 1], weights=w))
    rows.append(row)
    print(f"t = {s['time']:6.1f} s: plain {row[0]:+.2e}, corrected {row[1]:+.2e}, du/dy {np.average(corrected[:, 0, 1], weights=w):+.2f} 1/s ({bulk.sum()} particles)")
if len(rows) > 1:
    m, se = np.mean(rows, axis=0), np.std(rows, axis=0, ddof=1) / np.sqrt(len(rows))
    print(f"mean of {len(rows)}: plain {m[0]:+.2e} ± {se[0]:.1e}, corrected {m[1]:+.2e} ± {se[1]:.1e} 1/s (± one standard error)")
