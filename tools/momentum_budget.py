"""Momentum budget of a flume run per unit bed area (Pa): weight, sphere drag, and what the
wall particles take, from the change of the fluid's total momentum Σ m u.

Fluid-fluid pair forces cancel in the sum (they are antisymmetric), so
    d(Σ m u)/dt = M g_x + Σ (drag on each particle) + (force of the walls on the fluid).

Usage: python tools/momentum_budget.py [KEY=VALUE ...]   (overrides on condition-1 at
Δx = 3 mm from the column profile), e.g. numerics.wall_layers=6
"""
import sys

import numpy as np

from flumesph import Case, Simulation
from flumesph.cli import parse_sets

overrides = {"numerics.dx": 0.003, "initial.velocity": "column", "numerics.threads": 1, **parse_sets(sys.argv[1:])}
case = Case.preset("condition-1").with_overrides(overrides)
sim = Simulation(case)
L, gx = case["domain.length"], case.gravity_vector()[0]
hd, D, cd, b, dx = (case[k] for k in ("bed.roughness_height", "bed.sphere_diameter", "bed.drag_coefficient", "bed.unit_width", "numerics.dx"))
dx_drag = 0.0015 if case["bed.drag_form"] == "resolution-independent" else dx


def state():
    p = sim.particles()
    f = ~p["is_wall"]
    y, u, m = p["y"][f], p["u"][f], p["mass"][f]
    z = y + D / 2 - hd
    lr = np.where((y >= 0) & (y <= hd), np.sqrt(np.clip((D / 2) ** 2 - z * z, 0, None)), 0.0)
    drag = (m * (-cd * lr * u * np.abs(u) / (dx_drag * b))).sum() if case["bed.drag"] else 0.0
    return (m * u).sum(), drag, m.sum(), sim.statistics.measure(p)[0], u[y < dx].mean()


sim.advance_to(0.2)
P0, _, M, U0, _ = state()
t0 = sim.time
drags = []
while sim.time < 1.0:
    sim.advance_to(sim.time + 0.01)
    drags.append(state()[1])
P1, _, _, U1, u_row1 = state()
dPdt = (P1 - P0) / (sim.time - t0)
drag = float(np.mean(drags))
print(
    f"{' '.join(sys.argv[1:]) or 'defaults'}: per unit bed area, Pa: weight {M * gx / L:.3f}, drag {drag / L:.3f}, "
    f"d(momentum)/dt {dPdt / L:.3f} => walls {(dPdt - M * gx - drag) / L:.3f}; U {U0:.4f} -> {U1:.4f} m/s; first fluid row u {u_row1:.3f} m/s"
)
