"""The in-run statistics against NumPy on the stored samples, and the probe's Shepard
interpolation on a linear field (exact where the lattice is symmetric about the point)."""
import numpy as np
import pytest

from flumesph import Case, Simulation
from flumesph.statistics import FlumeStatistics


def test_accumulators_match_numpy_on_the_samples(monkeypatch):
    samples = []
    real = FlumeStatistics.sample

    def recording(self, sim):
        out = real(self, sim)
        if sim.time >= self.start:
            X, Y = np.meshgrid(self.px, self.py)
            samples.append(sim.probe(X.ravel(), Y.ravel()))
        return out

    monkeypatch.setattr(FlumeStatistics, "sample", recording)
    case = Case.preset("condition-1").with_overrides({"numerics.dx": 0.003, "initial.velocity": "column", "time.t_end": 0.06, "statistics.start": 0.02, "statistics.interval": 0.004, "surface.gauges": False})
    sim = Simulation(case)
    sim.run()
    f = sim.statistics.fields()
    u = np.array([q["u"] for q in samples])
    v = np.array([q["v"] for q in samples])
    wet = np.array([(q["shepard"] > 0.5) & np.isfinite(q["u"]) for q in samples]).all(axis=0)
    shape = f["u"].shape
    assert sim.statistics.samples == len(samples) >= 10
    for name, ref in (("u", u.mean(0)), ("v", v.mean(0)), ("u_var", u.var(0)), ("v_var", v.var(0)), ("uv_cov", (u * v).mean(0) - u.mean(0) * v.mean(0))):
        got = f[name].ravel()[wet]
        # running sums of squares minus squared means: rounding ~1e-16 · u² / var
        assert np.allclose(got, ref[wet], rtol=1e-9, atol=1e-12), name
    assert f["u"].shape == shape
    # the closure's part of each sample's stress, τ ν_t/(ν₀ + ν_t), averaged apart from τ
    nu0 = case["fluid.viscosity"]
    tau = np.array([q["tau_xy"] for q in samples])
    nu_t = np.array([q["nu_t"] for q in samples])
    sps = (tau * nu_t / (nu0 + nu_t)).mean(0)
    assert np.allclose(f["tau_sps"].ravel()[wet], sps[wet], rtol=1e-9, atol=1e-12)
    assert np.all(np.abs(f["tau_sps"].ravel()[wet]) <= np.abs(f["tau"].ravel()[wet]) * (1 + 1e-12) + 1e-15)
    # the modelled intensities are their own columns; the resolved ones are the samples' own
    prof = sim.profiles()
    assert np.nanmax(prof["u_rms_modelled_ms"]) > 10 * np.nanmax(prof["u_rms_ms"])


def test_a_checkpoint_from_before_the_modelled_stress_leaves_it_unknown():
    case = Case.preset("condition-1").with_overrides({"numerics.dx": 0.003, "time.t_end": 0.05, "statistics.start": 0.0, "statistics.interval": 0.01, "surface.gauges": False})
    sim = Simulation(case)
    sim.run()
    state = sim.statistics.state_dict()
    del state["sums"]["tau_sps"]
    other = FlumeStatistics(case)
    other.load_state_dict(state)
    prof = other.profiles()
    assert np.isnan(prof["u_rms_modelled_ms"]).all() and np.isfinite(prof["u_rms_ms"]).any()


def test_probe_is_exact_for_a_linear_field_on_lattice_symmetric_points():
    """u(y) = c·y laid out on the lattice (initial profile): at particle positions and at
    midpoints between rows, the kernel weights are symmetric about the point, so Shepard
    interpolation returns c·y to rounding."""
    c = 5.0
    case = Case.preset("incline").with_overrides({"initial.velocity": "profile", "initial.profile_y": [0.0, 0.02], "initial.profile_u": [0.0, c * 0.02]})
    sim = Simulation(case)
    dx = case["numerics.dx"]
    y = np.array([0.0075, 0.008, 0.0085, 0.010, 0.0125])  # rows at (k + ½)Δx and midpoints, away from bed and surface
    q = sim.probe(np.full(y.size, 0.0105), y)
    assert np.allclose(q["u"], c * y, rtol=1e-12, atol=1e-15), q["u"] - c * y
    assert dx == 0.001


@pytest.mark.parametrize("dx", [0.003, 0.002])
def test_water_depth_reads_a_still_tank_without_bias(dx):
    """A still, level flume 46 mm deep (46 mm is no multiple of either Δx, so the layout's
    exact depth is in the test too), 0.1 s: summary water_depth_mm is the geometric surface,
    within 0.1 Δx of the depth (measured −0.002 Δx at 3 mm, +0.0001 Δx at 2 mm). The paper's
    ∇·r threshold 1.4, reported as water_depth_divr_mm, reads 0.75 Δx low on this lattice
    (Wendland C2, h = 1.5 Δx) at both Δx: asserted 0.5-1.0 Δx low."""
    case = Case({
        "name": "still-flume", "domain": {"kind": "flume", "length": 0.06, "depth": 0.046, "slope": 0.0},
        "fluid": {"sound_speed": 15.0}, "numerics": {"dx": dx, "threads": 1}, "initial": {"velocity": "rest"},
        "time": {"t_end": 0.1}, "statistics": {"start": 0.0},
    })
    s = Simulation(case).run()
    assert abs(s["water_depth_mm"] - 46.0) < 0.1 * dx * 1e3, s["water_depth_mm"]
    low = (46.0 - s["water_depth_divr_mm"]) / (dx * 1e3)
    assert 0.5 < low < 1.0, low
