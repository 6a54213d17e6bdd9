"""The rough-bed model of issue 3 on the Python side: the eight condition presets, the 1D
column model, the statistics helpers and the steady-state rule."""
import math

import numpy as np
import pytest

from flumesph import Case, CaseError
from flumesph.column import ColumnParameters, end_time, half_chord, mixing_length, relaxation_time, solve, solve_case, statistics_start
from flumesph.presets import TABLE1
from flumesph.statistics import fit_ks, log_law, msep, steady_time


@pytest.mark.parametrize("n", range(1, 9))
def test_condition_presets_follow_table1(n):
    """Under numerics.scheme = "sphysics": the paper's numerics and protocol."""
    c = Case.preset(f"condition-{n}").with_overrides({"numerics.scheme": "sphysics"})
    row = TABLE1[n]
    hd = (0.4 if n <= 5 else 0.32) * 0.025
    assert c["bed.roughness_height"] == pytest.approx(hd)
    # H = h_w + h_d − 4 mm
    assert c["domain.depth"] == pytest.approx(float(row["depth_mm"]) * 1e-3 + hd - 0.004)
    assert c["domain.slope"] == float(row["bed_slope"])
    assert c["initial.velocity"] == float(row["mean_velocity_ms"])
    assert c.datum == pytest.approx(hd - 0.004)
    assert (c["numerics.dx"], c["numerics.h_over_dx"], c["fluid.sound_speed"], c["numerics.cfl"]) == (0.0015, 1.5, 60.0, 0.15)
    assert (c["turbulence.model"], c["bed.drag"], c["bed.drag_coefficient"], c["numerics.filter_interval"]) == ("mixing-length", True, 0.8, 30)
    assert statistics_start(c) == 100.0  # the paper's window: the last 20 s of 120 s
    assert (c["numerics.kernel"], c["numerics.integrator"], c["numerics.density_filter"]) == ("cubic-spline", "predictor-corrector", "mls")


@pytest.mark.parametrize("n", range(1, 9))
def test_condition_presets_run_the_validated_recipe_by_default(n):
    """No --set: the numerics that reproduce the column model (docs/validation.md), at the
    paper's Δx, from the column profile, over the window T … 2.5T of the relaxation time
    T = U/(2 g S₀) with the column model's U."""
    c = Case.preset(f"condition-{n}")
    assert c["numerics.scheme"] == "validated"
    assert c["numerics.dx"] == 0.0015
    assert (c["numerics.kernel"], c["numerics.shifting"], c["numerics.boundary"], c["numerics.wall_offset"]) == ("wendland-c2", 2.0, "mdbc", 0.25)
    assert (c["numerics.density_filter"], c["numerics.integrator"], c["fluid.sound_speed"]) == ("none", "verlet", 15.0)
    assert c["initial.velocity"] == "column" and c["time.t_end"] == "auto"
    T = solve_case(c).depth_averaged_velocity_ms / (2 * 9.81 * float(TABLE1[n]["bed_slope"]))
    assert relaxation_time(c) == pytest.approx(T, rel=1e-4)  # tan θ = S₀ in the case, g the same
    assert (statistics_start(c), end_time(c)) == (pytest.approx(T, rel=1e-4), pytest.approx(2.5 * T, rel=1e-4))
    # the physics (bed, closure, reference data) is the same under either scheme
    paper = c.with_overrides({"numerics.scheme": "sphysics"})
    for key in ("domain.depth", "domain.slope", "bed.roughness_height", "bed.unit_width", "turbulence.model", "reference.mean_velocity"):
        assert c[key] == paper[key]


def test_condition_8_relaxes_three_times_slower_than_condition_1():
    t1, t8 = (relaxation_time(Case.preset(f"condition-{n}")) for n in (1, 8))
    assert 2.7 < t8 / t1 < 3.3, (t1, t8)


def test_the_sphysics_scheme_resolves_to_the_presets_before_the_scheme_existed():
    """tests/unit/data/sphysics_presets.json: every preset as it resolved before
    numerics.scheme existed (written by that build). With the scheme set to "sphysics" each
    resolves to the same values, field for field, but for the global drag constant."""
    import json
    from pathlib import Path

    from flumesph.presets import PRESETS

    before = json.loads((Path(__file__).parent / "data" / "sphysics_presets.json").read_text())
    assert sorted(before) == sorted(PRESETS)
    for name, old in before.items():
        new = Case.preset(name).with_overrides({"numerics.scheme": "sphysics"}).to_dict()
        assert new["numerics"].pop("scheme") == "sphysics"
        # fields added since hold their defaults, which change nothing of the run
        assert new["statistics"].pop("drift_tolerance") == 0.005
        # the one change made since on purpose: the global drag constant b, 0.46 → 0.43 m
        # (presets.UNIT_WIDTH), the same under both schemes
        if name.startswith("condition-"):
            assert (old["bed"]["unit_width"], new["bed"]["unit_width"]) == (0.46, 0.43)
            old["bed"]["unit_width"] = 0.43
        assert new == old, name

def test_every_condition_field_can_be_overridden():
    c = Case.preset("condition-3").with_overrides({"numerics.dx": 0.002, "bed.drag_coefficient": 0.76, "domain.slope": 0.0025})
    assert (c["numerics.dx"], c["bed.drag_coefficient"], c["domain.slope"]) == (0.002, 0.76, 0.0025)


def test_column_start_needs_a_flume_with_forcing():
    with pytest.raises(CaseError, match='initial.velocity \\("column"\\) needs domain.kind = "flume"'):
        Case.preset("poiseuille").with_overrides({"initial.velocity": "column"})
    with pytest.raises(CaseError, match="needs a downstream forcing"):
        Case.preset("condition-1").with_overrides({"initial.velocity": "column", "domain.slope": 0.0})


def test_auto_window_after_a_column_start_is_one_to_two_and_a_half_relaxation_times():
    c = Case.preset("condition-1").with_overrides({"numerics.scheme": "sphysics", "initial.velocity": "column", "time.t_end": "auto"})
    u = solve_case(c).depth_averaged_velocity_ms
    assert solve_case(c) is solve_case(Case.from_dict(c.to_dict()))  # solved once per parameter set
    T = u / (2 * 9.81 * 0.004)
    assert statistics_start(c) == pytest.approx(T, rel=1e-6)
    assert end_time(c) == pytest.approx(2.5 * T, rel=1e-6)
    short = c.with_overrides({"time.t_end": 2.0})
    assert statistics_start(short) == 1.0  # never past half of a short run
    # without a column start, "auto" is the paper's 120 s
    assert end_time(c.with_overrides({"initial.velocity": 0.28})) == 120.0


def test_half_chord_and_mixing_length_hand_values():
    # D = 25 mm, h_d = 10 mm: at y = 5 mm the section is 7.5 mm above the centre → l_r = 10 mm.
    assert half_chord(np.array([0.005]), 0.0125, 0.010)[0] == pytest.approx(0.010, abs=1e-15)
    assert half_chord(np.array([0.011, -0.001]), 0.0125, 0.010).tolist() == [0.0, 0.0]
    # l_m = κ y up to y = (λ/κ) H, λ H above: H = 0.1 m → the switch at 21.95 mm.
    lm = mixing_length(np.array([0.01, 0.02, 0.05]), 0.1, 0.41, 0.09)
    assert lm == pytest.approx([0.0041, 0.0082, 0.009])


def test_column_laminar_no_drag_gives_the_parabola():
    """Known answer: u(y) = (g sinθ/ν)(H y − y²/2). The midpoint rule on 2000 intervals is
    second order, so the error is ~(Δy/H)² ≈ 1e-7 of u_max; 1e-5 leaves room for the
    bisection's final interpolation."""
    H, gx, nu = 0.02, 9.81 * math.sin(math.atan(0.02)), 5e-3
    p = ColumnParameters(depth=H, gx=gx, nu=nu, turbulence=False, kappa=0.41, lam=0.09, drag=False, sphere_diameter=0.025, roughness_height=0.01,
                         drag_coefficient=0.8, drag_length=0.0015, unit_width=1.0, datum=0.0)
    sol = solve(p)
    exact = gx / nu * (H * sol.y_m - sol.y_m**2 / 2)
    assert np.max(np.abs(sol.u_ms - exact)) < 1e-5 * exact.max()
    # the depth average of the parabola is (2/3) u_max
    assert sol.depth_averaged_velocity_ms == pytest.approx(2 / 3 * exact.max(), rel=1e-5)


def test_column_smagorinsky_is_a_constant_mixing_length():
    """Known answer: with ν_t = l²|u'| and l = C_s Δ constant, no drag and ν → 0,
    τ/ρ = g S (H − y) = l² u'² gives u(y) = (2/3)(√(gS)/l)(H^{3/2} − (H − y)^{3/2}).
    ν = 1e-9 m²/s changes u by ~ν/(l u*) ≈ 1e-4 relative near the bed; 1e-3 bounds it."""
    H, gx, cs, delta = 0.05, 9.81 * math.sin(math.atan(0.003)), 0.6, 0.0015 / math.sqrt(2)
    l = cs * delta
    p = ColumnParameters(depth=H, gx=gx, nu=1e-9, turbulence=False, kappa=0.41, lam=0.09, drag=False, sphere_diameter=0.025, roughness_height=0.01,
                         drag_coefficient=0.8, drag_length=0.0015, unit_width=1.0, datum=0.0, smagorinsky_length=l)
    sol = solve(p)
    exact = 2 / 3 * math.sqrt(gx) / l * (H**1.5 - (H - sol.y_m) ** 1.5)
    assert np.max(np.abs(sol.u_ms - exact)) < 1e-3 * exact.max()
    # from a case: turbulence.model = "smagorinsky" uses C_s Δ (Δ = Δx/√2 unless set)
    c = Case.preset("condition-3").with_overrides({"turbulence.model": "smagorinsky", "turbulence.smagorinsky_cs": cs})
    assert ColumnParameters.from_case(c).smagorinsky_length == pytest.approx(cs * c["numerics.dx"] / math.sqrt(2))


def test_column_momentum_balance_above_the_roughness():
    """Above the spheres there is no drag, so the total stress is the weight of the water
    above: τ(y) = ρ g S₀ (H − y) (the linear law of the paper's Eq. 19)."""
    c = Case.preset("condition-3")
    sol = solve_case(c)
    H, hd = c["domain.depth"], c["bed.roughness_height"]
    above = sol.y_m >= hd
    expected = 1000 * c.gravity_vector()[0] * (H - sol.y_m[above])
    assert np.max(np.abs(sol.tau_pa[above] - expected)) < 1e-6 * expected.max()
    # the drag layer carries the rest: the bed stress at y = 0 is below τ(h_d)
    assert 0 < sol.tau_pa[0] < expected[0]
    assert sol.u_ms[0] == 0.0 and np.all(np.diff(sol.u_ms) > 0)


def test_column_drag_forms_and_resolution():
    """The paper's drag grows as 1/Δx, so the column U rises with Δx; the
    resolution-independent form does not depend on Δx at all (and equals the paper's at
    Δx = 1.5 mm)."""
    base = Case.preset("condition-1")
    paper = [solve_case(base.with_overrides({"numerics.dx": dx})).depth_averaged_velocity_ms for dx in (0.0015, 0.002, 0.003)]
    ri = [solve_case(base.with_overrides({"numerics.dx": dx, "bed.drag_form": "resolution-independent", "domain.depth": 0.045})).depth_averaged_velocity_ms
          for dx in (0.0015, 0.003)]
    assert paper[0] < paper[1] < paper[2]
    assert ri[0] == pytest.approx(ri[1], rel=1e-9)
    assert ri[0] == pytest.approx(solve_case(base.with_overrides({"domain.depth": 0.045})).depth_averaged_velocity_ms, rel=1e-9)


def test_log_law_fit_and_msep():
    y = np.linspace(0.005, 0.04, 30)
    u = log_law(y, 0.04, 0.03)
    assert fit_ks(y, u, 0.04) == pytest.approx(0.03, rel=1e-12)
    assert msep(u, u) == 0.0
    assert msep(1.1 * u, u) == pytest.approx(1.0)  # 10 % everywhere → 100·0.01


def test_steady_time_rule():
    t = np.arange(0, 100, 0.5)
    u = 0.3 + 0.1 * np.exp(-t / 10.0)  # settles: within ±2 % over 30 s once the decay is small
    ts = steady_time(t, u, 30.0, 0.02)
    assert ts is not None
    seg = u[(t >= ts - 30) & (t <= ts)]
    assert np.max(np.abs(seg - seg.mean())) <= 0.02 * seg.mean()
    earlier = u[(t >= ts - 30.5) & (t <= ts - 0.5)]
    assert np.max(np.abs(earlier - earlier.mean())) > 0.02 * earlier.mean()
    assert steady_time(t, 0.3 + 0.05 * np.sin(t), 30.0, 0.02) is None  # ±17 %: never steady
    assert steady_time(t[:10], u[:10], 30.0, 0.02) is None  # shorter than the window
