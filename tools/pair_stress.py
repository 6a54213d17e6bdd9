"""Who carries the shear stress over the bed: validation.stress_budget of a run (what the
flow needs, the closure, the resolved Reynolds stress, the dispersive stress, and the rest),
and the rest measured directly as the stress of the SPH pressure term across a level.

The pressure term's pair force on fluid particle i from particle j (docs/numerics.md),
    F_ij = −m_i m_j (P_i/ρ_i² + P_j/ρ_j²) ∇_i W_ij,
summed over the pairs with i above a level y_p and j below it (fluid or wall), is the force
the water below the level exerts on the water above; −Σ F_ij,x / L is then the shear stress
it transmits, Pa (an Irving-Kirkwood stress across the plane). A uniform pressure on an
isotropic particle arrangement gives none; on a sheared, disordered arrangement the pairs
lean along the shear and the pressure term carries a shear stress of its own. The Lo & Shao
laminar term is summed the same way. The pressure term is also split: P = P̄ + P′ with P̄
the mean of the fluid particles' P in the particle's Δx-high band (the hydrostatic part);
the share of P̄ is what a pressure gradient exact for a uniform pressure would not carry.
Averages over the run's last snapshots (Wendland C2 kernel; the tensile correction, off for
it, is left out).

    python tools/pair_stress.py RUN_DIR [N_SNAPSHOTS]   (default: the last 8)
"""
import glob
import sys
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from flumesph import Case
from flumesph.output import read_vtp
from flumesph.validation import stress_budget

run = Path(sys.argv[1])
count = int(sys.argv[2]) if len(sys.argv) > 2 else 8
case = Case.from_toml(run / "case.toml")
assert case["numerics.kernel"] == "wendland-c2", "the pair sums here use the Wendland C2 kernel"
dx = case["numerics.dx"]
h = case["numerics.h_over_dx"] * dx
L = round(case["domain.length"] / dx) * dx  # the laid-out (periodic) length: whole Δx
nu0 = case["fluid.viscosity"]
budget = stress_budget(run)
files = sorted(glob.glob(str(run / "snapshots" / "*.vtp")))[-count:]
if budget is None or not files:
    sys.exit(f"{run}: needs stats.nc and snapshots")
top, surface = case.roughness_top, budget["surface_m"]
levels = np.arange(top + 2 * h, surface - 2 * h, 5e-3)
alpha = 7.0 / (4.0 * np.pi * h * h)  # Wendland C2 in 2D, support 2h
pressure, laminar, banded = (np.zeros((len(files), len(levels))) for _ in range(3))
for k, f in enumerate(files):
    s = read_vtp(Path(f))
    x, y = s["points"][:, 0] % L, s["points"][:, 1]
    P, rho, m, u = s["p"], s["rho"], s["mass"], s["velocity"][:, 0]
    fluid = s["is_wall"] == 0
    band = np.floor((y - y.min()) / dx).astype(int)
    mean_p = np.bincount(band[fluid], weights=P[fluid], minlength=band.max() + 1) / np.maximum(np.bincount(band[fluid], minlength=band.max() + 1), 1)
    Pbar = np.where(fluid, mean_p[band], P)  # wall particles keep their own pressure
    y0 = y.min() - 1.0
    tree = cKDTree(np.column_stack([x, y - y0]), boxsize=[L, 10.0 + np.ptp(y)])
    i, j = tree.query_pairs(2 * h, output_type="ndarray").T
    rx = x[i] - x[j]
    rx -= L * np.round(rx / L)
    ry = y[i] - y[j]
    r = np.hypot(rx, ry)
    q = r / h
    dw = alpha * (-5.0 * q * (1.0 - 0.5 * q) ** 3) / h  # dW/dr
    fp = -m[i] * m[j] * (P[i] / rho[i] ** 2 + P[j] / rho[j] ** 2) * dw * rx / r  # x-force on i from j
    fb = -m[i] * m[j] * (Pbar[i] / rho[i] ** 2 + Pbar[j] / rho[j] ** 2) * dw * rx / r
    fl = m[i] * m[j] * 4 * nu0 / (rho[i] + rho[j]) * dw / r * (u[i] - u[j])
    for n, yp in enumerate(levels):
        # force on the fluid above yp from what is below: i above (fp as it is) or j above (−fp)
        up_i = (y[i] > yp) & (y[j] < yp) & fluid[i]
        up_j = (y[j] > yp) & (y[i] < yp) & fluid[j]
        pressure[k, n] = -(fp[up_i].sum() - fp[up_j].sum()) / L
        laminar[k, n] = -(fl[up_i].sum() - fl[up_j].sum()) / L
        banded[k, n] = -(fb[up_i].sum() - fb[up_j].sum()) / L
print(f"{run}: {len(files)} snapshots, t = {read_vtp(Path(files[0]))['time']:.2f}-{read_vtp(Path(files[-1]))['time']:.2f} s; "
      f"a = dU/dt = {budget['acceleration_ms2']:+.4f} m/s²; Pa, ± the 95 % interval over the snapshots")
print("| y, mm | needed | closure (ν + ν_t) | resolved −ρ⟨u′v′⟩ | dispersive | rest | pressure term across y | of which P̄ | laminar term across y |")
print("|---|---|---|---|---|---|---|---|---|")
for n, yp in enumerate(levels):
    b = {key: float(np.interp(yp, budget["y_m"], budget[f"{key}_pa"])) for key in ("need", "closure", "resolved", "dispersive", "rest")}
    ci = 1.96 * pressure[:, n].std(ddof=1) / np.sqrt(len(files)) if len(files) > 1 else float("nan")
    print(f"| {yp * 1e3:.1f} | {b['need']:.3f} | {b['closure']:.3f} | {b['resolved']:.3f} | {b['dispersive']:.3f} | {b['rest']:.3f} "
          f"| {pressure[:, n].mean():.3f} ± {ci:.3f} | {banded[:, n].mean():.3f} | {laminar[:, n].mean():.4f} |")
