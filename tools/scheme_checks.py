"""The exact-solution checks of `flumesph validate` (transient Poiseuille, the laminar
incline, still water in a tank) and the dam break against Martin & Moyce's surge front, under
each numerics scheme, side by side
(docs/research.md, "Numerical dissipation"):

    python tools/scheme_checks.py validated low-dissipation
"""
from __future__ import annotations

import sys

from flumesph import Case, Simulation
import numpy as np

from flumesph.validation import MARTIN_MOYCE_Z, dam_break_fronts, hydrostatic_error, incline_error, poiseuille_error


def checks(scheme: str) -> dict[str, float]:
    over = {"numerics.scheme": scheme, "numerics.threads": 1}
    # the Poiseuille and incline presets pin the SPHysics scheme: here the scheme asked
    sim = Simulation(Case.preset("poiseuille").with_overrides(over))
    errs = []
    for t in (0.05, 0.1, 0.2, 0.5, 1.0):
        sim.advance_to(t)
        errs.append(poiseuille_error(sim))
    out = {"poiseuille_l2_pct": 100 * max(errs)}
    sim = Simulation(Case.preset("incline").with_overrides(over))
    sim.advance_to(0.3)
    out["incline_l2_pct"] = 100 * incline_error(sim)
    sim = Simulation(Case.preset("still-water").with_overrides(over))
    sim.advance_to(1.0)
    out["still_water_max_pct"] = 100 * float(hydrostatic_error(sim).max())
    _, z = dam_break_fronts(Simulation(Case.preset("dam-break").with_overrides(over)))
    out["dam_break_front_rms_dz"] = float(np.sqrt(np.mean((z - MARTIN_MOYCE_Z) ** 2)))
    out["dam_break_front_max_dz"] = float(np.max(np.abs(z - MARTIN_MOYCE_Z)))
    return out


if __name__ == "__main__":
    for scheme in sys.argv[1:] or ["validated", "low-dissipation"]:
        print(scheme, {k: round(v, 3) for k, v in checks(scheme).items()}, flush=True)
