"""The in-run statistics against NumPy on the stored samples, a ramp in time kept out of the
variances, and the probe's Shepard interpolation on a linear field (exact where the lattice
is symmetric about the point)."""
import numpy as np
import pytest

from flumesph import Case, Simulation
from flumesph.statistics import FlumeStatistics


def test_accumulators_match_numpy_on_the_samples(monkeypatch):
    samples, times = [], []
    real = FlumeStatistics.sample

    def recording(self, sim):
        out = real(self, sim)
        if sim.time >= self.start:
            X, Y = np.meshgrid(self.px, self.py)
            samples.append(sim.probe(X.ravel(), Y.ravel()))
            times.append(sim.time)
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
    # the fluctuations about each point's least-squares line in time
    A = np.column_stack([np.ones(len(times)), np.array(times)])
    ru = u - A @ np.linalg.lstsq(A, u, rcond=None)[0]
    rv = v - A @ np.linalg.lstsq(A, v, rcond=None)[0]
    for name, ref in (("u", u.mean(0)), ("v", v.mean(0)), ("u_var", (ru**2).mean(0)), ("v_var", (rv**2).mean(0)), ("uv_cov", (ru * rv).mean(0))):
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


class Ramp:
    """A flow state whose probes read u = 0.3 + 0.01 t + σ_u n₁ and v = σ_v n₂ (white noise,
    σ_u = 0.02, σ_v = 0.01 m/s) everywhere: a flow speeding up at 0.01 m/s², as the resolved
    bed's runs do, with turbulence of a known size."""

    def __init__(self, case, seed=0):
        self.case, self.time, self.rng = case, 0.0, np.random.default_rng(seed)

    def particles(self):
        x = np.linspace(0.0, self.case["domain.length"], 50, endpoint=False)
        return {"x": np.repeat(x, 20), "y": np.tile(np.linspace(0.0, 0.04, 20), 50), "u": np.full(1000, 0.3), "is_wall": np.zeros(1000, dtype=bool)}

    def probe(self, x, y):
        n = len(x)
        return {"u": 0.3 + 0.01 * self.time + 0.02 * self.rng.normal(size=n), "v": 0.01 * self.rng.normal(size=n), "shepard": np.ones(n),
                "tau_xy": np.zeros(n), "nu_t": np.zeros(n)}


def test_a_ramp_in_time_stays_out_of_the_intensities():
    """Over a 12-s window of 1200 samples the ramp alone has a standard deviation of
    0.01 × 12/√12 = 0.035 m/s, more than the turbulence's 0.02: the intensities read the
    turbulence (within 10 %, about 4 standard errors of 1200 samples), the ramp does not
    enter the covariance, and a window whose points hold no trend sums (an older
    checkpoint) falls back to the plain variance about the mean."""
    case = Case.preset("condition-1").with_overrides({"numerics.dx": 0.003, "statistics.start": 8.0})
    st, flow = FlumeStatistics(case), Ramp(case)
    for t in np.linspace(8.0, 20.0, 1200):
        flow.time = float(t)
        st.sample(flow)
    f = st.fields()
    wet = np.isfinite(f["u_var"])
    assert wet.mean() > 0.5
    assert np.allclose(np.sqrt(f["u_var"][wet]), 0.02, rtol=0.1) and np.allclose(np.sqrt(f["v_var"][wet]), 0.01, rtol=0.1)
    assert np.all(np.abs(f["uv_cov"][wet]) < 4 * 0.02 * 0.01 / np.sqrt(1200))
    state = st.state_dict()
    for k in ("t", "t2", "ut", "vt"):
        del state["sums"][k]
    old = FlumeStatistics(case)
    old.load_state_dict(state)
    plain = np.sqrt(old.fields()["u_var"][wet])
    assert np.allclose(plain, np.hypot(0.02, 0.01 * 12 / np.sqrt(12)), rtol=0.1)
    # a checkpoint without those sums taken before the window began: the window gets them all
    early = FlumeStatistics(case)
    state = early.state_dict()
    for k in ("t", "t2", "ut", "vt"):
        del state["sums"][k]
    early.load_state_dict(state)
    flow = Ramp(case)
    for t in np.linspace(8.0, 20.0, 1200):
        flow.time = float(t)
        early.sample(flow)
    assert np.allclose(np.sqrt(early.fields()["u_var"][wet]), 0.02, rtol=0.1)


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
