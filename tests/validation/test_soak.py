"""Soak (issue 6, slow tier): a still-water tank for 10⁶ steps. Nothing lost, mass exactly
constant, the peak speed stays at the level of the pressure noise. Numbers in
docs/validation.md."""
import math

import numpy as np
import pytest

from flumesph import Case, Simulation


@pytest.mark.slow
def test_still_water_for_a_million_steps():
    case = Case.preset("still-water").with_overrides({"time.t_end": 1e6})
    sim = Simulation(case)
    p0 = sim.particles()
    mass0 = np.sort(p0["mass"])
    n0 = sim.n_fluid
    peak = []
    while sim.steps < 1_000_000:
        sim._solver.step(50_000)
        p = sim.particles()
        fluid = ~p["is_wall"]
        assert sim.n_fluid == n0
        # exactly: every particle keeps its mass (compared as a multiset: the cell sort
        # reorders particles, so a plain sum would differ in the last bit)
        assert np.array_equal(np.sort(p["mass"]), mass0) and math.fsum(p["mass"]) == math.fsum(mass0)
        assert (p["x"][fluid].min() > 0 and p["x"][fluid].max() < case["domain.length"] and p["y"][fluid].min() > 0)
        peak.append(float(np.hypot(p["u"][fluid], p["v"][fluid]).max()))
    print(f"\nsoak: {sim.steps} steps to t = {sim.time:.1f} s; peak fluid speed per 50 000 steps: max {max(peak):.2e}, last {peak[-1]:.2e} m/s")
    # sqrt(g H) ≈ 0.7 m/s is the scale of a real flow here; the pressure noise stays ~1e-3
    assert max(peak[2:]) < 0.03
