"""flumesph.column: the 1D column model, its parts shared with the core (mixing length,
half chord), and the run protocol that follows from it (relaxation time, auto end time
and statistics window)."""
import math

import numpy as np
import pytest

from flumesph import Case, _core
from flumesph.column import ColumnParameters, end_time, half_chord, mixing_length, relaxation_time, solve, solve_case, statistics_start


def test_the_column_models_mixing_length_and_half_chord_are_the_cores():
    """One definition: the column model evaluates the closure's l_m and the drag's l_r in
    the core, so the 1D model and the SPH solver cannot drift apart."""
    y = np.linspace(-0.002, 0.06, 2001)
    assert np.array_equal(mixing_length(y, 0.046, 0.41, 0.09), _core.mixing_length(y, 0.046, 0.41, 0.09))
    assert np.array_equal(half_chord(y, 0.0125, 0.01), _core.half_chord(y, 0.0125, 0.01))
    # and they are the closed forms of physics.md
    lm = np.where(y <= 0, 0.0, np.where(y <= (0.09 / 0.41) * 0.046, 0.41 * y, 0.09 * 0.046))
    lr = np.where((y >= 0) & (y <= 0.01), np.sqrt(np.clip(0.0125**2 - (y + 0.0125 - 0.01) ** 2, 0, None)), 0.0)
    assert np.allclose(mixing_length(y, 0.046, 0.41, 0.09), lm, rtol=0, atol=1e-16)
    assert np.allclose(half_chord(y, 0.0125, 0.01), lr, rtol=0, atol=1e-16)


def test_a_parameter_set_is_solved_once():
    c = Case.preset("condition-2")
    assert solve_case(c) is solve_case(Case.from_dict(c.to_dict()))
    assert solve_case(c) is not solve_case(c.with_overrides({"bed.drag_coefficient": 0.9}))


def test_explicit_end_time_and_window_are_taken_as_given():
    c = Case.preset("condition-1").with_overrides({"time.t_end": 12.0, "statistics.start": 3.0})
    assert (end_time(c), statistics_start(c)) == (12.0, 3.0)
    assert relaxation_time(Case.preset("poiseuille")) is None  # not a flume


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
    paper = [solve_case(base.with_overrides({"numerics.dx": dx, "bed.drag_form": "paper"})).depth_averaged_velocity_ms for dx in (0.0015, 0.002, 0.003)]
    ri = [solve_case(base.with_overrides({"numerics.dx": dx, "bed.drag_form": "resolution-independent", "domain.depth": 0.045})).depth_averaged_velocity_ms
          for dx in (0.0015, 0.003)]
    assert paper[0] < paper[1] < paper[2]
    assert ri[0] == pytest.approx(ri[1], rel=1e-9)
    assert ri[0] == pytest.approx(solve_case(base.with_overrides({"domain.depth": 0.045})).depth_averaged_velocity_ms, rel=1e-9)


