"""flumesph.sampling: `Simulation` is a FlowState (what the statistics and the gauges read),
with the shapes and units the protocol states."""
import numpy as np

from flumesph import Case, Simulation
from flumesph.sampling import FlowState


def test_a_simulation_is_a_flow_state(tiny_flume):
    sim: FlowState = Simulation(tiny_flume)
    sim.advance_to(1e-3)
    assert isinstance(sim.time, float) and sim.time >= 1e-3
    p = sim.particles()
    n = len(p["x"])
    assert n == sim.n_fluid + sim.n_wall
    for k in ("x", "y", "u", "v", "rho", "p", "mass", "is_wall"):
        assert np.shape(p[k]) == (n,), k
    assert np.all(p["rho"] > 900) and np.all(p["mass"] > 0)
    pts = np.array([0.01, 0.02]), np.array([0.005, 0.006])
    probe = sim.probe(*pts)
    assert np.shape(probe["u"]) == (2,)
    # inside the fluid the Shepard probe reads a density near ρ₀
    assert np.all(np.abs(probe["rho"] - 1000.0) < 50.0)
