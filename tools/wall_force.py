"""Force of the wall particles on the fluid, split by term, per unit bed area (Pa).

Recomputes in NumPy, from a snapshot of the particles, the x-force that every fluid-wall
pair contributes in the pair loop (docs/numerics.md): pressure, tensile correction, Lo & Shao
laminar viscosity and the SPS stress (τ_xy only: the wall lattice is symmetric in x, so the
τ_xx term nearly cancels). Summed over fluid particles and divided by the flume length, it is
the bed friction of tools/momentum_budget.py split into its causes. Cubic spline only.

Averages over snapshots every 5 ms between consecutive times: the pair forces fluctuate with
the acoustic field by several Pa from one snapshot to the next.

Usage: python tools/wall_force.py T0,T1,T2,... [KEY=VALUE ...]  (condition-1, Δx = 3 mm,
column start, overrides as in momentum_budget.py)
"""
import sys

import numpy as np
from scipy.spatial import cKDTree

from flumesph import Case, Simulation
from flumesph.cli import parse_sets

times = [float(t) for t in sys.argv[1].split(",")]
overrides = {"numerics.dx": 0.003, "initial.velocity": "column", "numerics.threads": 1, **parse_sets(sys.argv[2:])}
case = Case.preset("condition-1").with_overrides(overrides)
assert case["numerics.kernel"] == "cubic-spline"
sim = Simulation(case)
L, dx = case["domain.length"], case["numerics.dx"]
h = case["numerics.h_over_dx"] * dx
nu0 = case["fluid.viscosity"]
sigma = 10.0 / (7.0 * np.pi * h * h)


def w_and_f(r):
    q = r / h
    w = np.where(q < 1, sigma * (1 - 1.5 * q**2 + 0.75 * q**3), sigma * 0.25 * (2 - q) ** 3)
    dw = np.where(q < 1, sigma / h * (-3 * q + 2.25 * q**2), -sigma / h * 0.75 * (2 - q) ** 2)
    return w, dw / r


w_dx = w_and_f(np.array([dx]))[0][0]


def breakdown():
    p = sim.particles()
    wall = p["is_wall"]
    fl, wl = np.flatnonzero(~wall), np.flatnonzero(wall)
    pos = np.column_stack([np.mod(p["x"], L), p["y"] - p["y"].min()])
    tree_w = cKDTree(pos[wl], boxsize=[L, 1e3])
    pairs = cKDTree(pos[fl], boxsize=[L, 1e3]).sparse_distance_matrix(tree_w, 2 * h, output_type="coo_matrix")
    a, b = fl[pairs.row], wl[pairs.col]
    xab = p["x"][a] - p["x"][b]
    xab -= L * np.round(xab / L)
    yab = p["y"][a] - p["y"][b]
    r = np.hypot(xab, yab)
    w, f = w_and_f(r)
    ra, rb, ma, mb = p["rho"][a], p["rho"][b], p["mass"][a], p["mass"][b]
    pa, pb = p["p"][a] / ra**2, p["p"][b] / rb**2
    tens = lambda x: np.where(x < 0, -0.2 * x, 0.01 * x)
    terms = {
        "pressure": -mb * (pa + pb) * f * xab,
        "tensile": -mb * (tens(pa) + tens(pb)) * (w / w_dx) ** 4 * f * xab,
        "laminar": mb * 4 * nu0 * r**2 * f / ((ra + rb) * (r**2 + 0.01 * h * h)) * (p["u"][a] - p["u"][b]),
        "sps_xy": mb * (p["tau_xy"][a] / ra**2) * f * yab,
    }
    out = {k: float((ma * v).sum() / L) for k, v in terms.items()}
    out["total"] = sum(out.values())
    row1 = ~wall & (p["y"] < 1.5 * dx)
    out["u_row1"] = float(p["u"][row1].mean())
    return out


sim.advance_to(times[0])
for t0, t1 in zip(times, times[1:]):
    rows = []
    while sim.time < t1:
        sim.advance_to(sim.time + 0.005)
        rows.append(breakdown())
    mean = {k: np.mean([r[k] for r in rows]) for k in rows[0]}
    print(f"t = {t0:.1f}-{t1:.1f} s ({len(rows)} snapshots): " + ", ".join(f"{k} {v:.3f}" for k, v in mean.items()), flush=True)
