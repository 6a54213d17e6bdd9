"""Still water over a sphere bed (bed.model = "resolved" or "hybrid"), for the tests of both."""
import numpy as np


def advance_and_check_hydrostatic(case, sim, until=0.5):
    """Runs `sim` (of `case`, still water over its bed) to `until` s and checks what still water
    must keep: every fluid particle, pressures away from the bed and the surface within 2 % of
    ρ₀gH of hydrostatic (bias and scatter), speeds below 0.05 m/s. Returns the particles then."""
    n0 = sim.n_fluid
    sim.advance_to(until)
    p = sim.particles()
    f = ~p["is_wall"].astype(bool)
    assert sim.n_fluid == n0
    H, y, pr = case["domain.depth"], p["y"][f], p["p"][f]
    away = (y > case.roughness_top + 3 * case.h) & (y < H - 2 * case.h)
    d = (pr[away] - 1000.0 * 9.81 * (H - y[away])) / (1000.0 * 9.81 * H)
    assert abs(d.mean()) < 0.02 and d.std() < 0.02, (d.mean(), d.std())
    assert np.hypot(p["u"][f], p["v"][f]).max() < 0.05
    return p
