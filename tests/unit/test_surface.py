"""flumesph.surface: the ∇·r gauges on a flow whose divergence field is known, their state
for checkpoints, and their summary."""
import numpy as np
import pytest

from flumesph import Case
from flumesph.surface import SurfaceGauges


class PlaneSurface:
    """A FlowState with a known surface η(x) = eta0 + a sin(2πx/L): fluid particles on a
    lattice below η, and ∇·r falling linearly from 2 at η − Δx to 0 at η + Δx (so it
    crosses 1.4 at η − 0.4 Δx)."""

    def __init__(self, case, eta0, amplitude=0.0, time=0.0):
        self.case, self.eta0, self.a, self.time = case, eta0, amplitude, time
        self.dx, self.L = case["numerics.dx"], case["domain.length"]

    def eta(self, x):
        return self.eta0 + self.a * np.sin(2 * np.pi * np.asarray(x) / self.L)

    def particles(self):
        xs = np.arange(0.5, self.L / self.dx) * self.dx
        X, Y = np.meshgrid(xs, np.arange(0.5, 40) * self.dx)
        keep = Y < self.eta(X)
        return {"x": X[keep], "y": Y[keep], "is_wall": np.zeros(keep.sum(), dtype=bool)}

    def probe(self, x, y):
        s = (np.asarray(y) - (self.eta(x) - self.dx)) / (2 * self.dx)
        return {"div_r": 2.0 * (1.0 - np.clip(s, 0.0, 1.0))}


@pytest.fixture
def case():
    return Case.preset("condition-1").with_overrides({"numerics.dx": 0.003})


def test_the_gauges_read_a_known_surface_to_their_resolution(case):
    gauges = SurfaceGauges(case)
    flow = PlaneSurface(case, eta0=0.0401, amplitude=0.0015)
    got = gauges.measure(flow)
    want = flow.eta(gauges.x) - 0.4 * case["numerics.dx"]  # where ∇·r = 1.4
    assert np.max(np.abs(got - want)) <= case["surface.resolution"]


def test_samples_round_trip_through_the_state_dict(case):
    a = SurfaceGauges(case)
    for k, t in enumerate((0.0, 0.02, 0.04)):
        a.sample(PlaneSurface(case, 0.04 + 1e-4 * k, time=t))
    b = SurfaceGauges(case)
    b.load_state_dict(a.state_dict())
    assert b.t == a.t and np.array_equal(b.array(), a.array())


def test_a_level_surface_has_no_fluctuation_and_its_sigma_is_flagged_at_the_lattice_floor(case):
    g = SurfaceGauges(case)
    for k in range(20):
        g.sample(PlaneSurface(case, 0.0401, time=0.02 * k))
    s = g.summary(still_sigma=5e-6)
    assert s["surface_sigma_mm"] == pytest.approx(0.0, abs=1e-9)
    assert s["surface_sigma_above_lattice_noise"] is False
