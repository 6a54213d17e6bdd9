"""Rough-bed conditions (issue 3). The quick regression runs in the default suite; the
long validation runs against Table 1 sit behind the `slow` marker (minutes to hours:
`make test-slow`); their measured numbers are in docs/validation.md."""
import numpy as np
import pytest

from flumesph import Case, Simulation
from flumesph.column import solve_case

STEPS = 3000  # ≈ 0.034 s of simulated time at Δx = 3 mm
# The ordered numerics (docs/numerics.md, "Particle order"), which the fast profile builds on.
ORDERED = {"numerics.kernel": "wendland-c2", "numerics.shifting": 2.0}


def coarse_condition_1(**overrides):
    """Condition 1 at Δx = 3 mm from the column profile with the paper's numerics (the
    measured numbers below are against those)."""
    return Case.preset("condition-1").with_overrides({"numerics.scheme": "sphysics", "numerics.dx": 0.003, "initial.velocity": "column", "numerics.threads": 1, **overrides})


def test_coarse_condition_1_holds_the_column_velocity():
    """Started from the column profile, the depth-averaged velocity may move only as fast as
    the flow's weight allows: |dU/dt| ≤ g S₀ ≈ 0.04 m/s², i.e. ≤ 0.4 % of U over these
    steps, plus ≈ 0.3 % of start-up pressure waves. Measured: −0.08 % over the preset's mdbc bed
    (−0.12 % over the paper's DBC with 2 layers). A band of ±0.75 %
    fails on a blow-up, a broken initial profile or forces beyond the weight of the water."""
    case = coarse_condition_1()
    u_col = solve_case(case).depth_averaged_velocity_ms
    sim = Simulation(case)
    u0, _ = sim.statistics.measure(sim.particles())
    assert u0 == pytest.approx(u_col, rel=2e-3)  # the profile was laid out as asked
    sim._solver.step(STEPS)
    u1, surface = sim.statistics.measure(sim.particles())
    assert abs(u1 / u_col - 1) < 0.0075, (u1, u_col)
    assert surface == pytest.approx(case["domain.depth"], abs=0.0015)  # the 46 mm laid out exactly


def test_the_default_numerics_hold_the_column_velocity():
    """`Case.preset("condition-1")` as it comes (the validated recipe) at Δx = 3 mm for STEPS
    steps from its column start: like the paper's settings above, U within ±0.75 % of the
    column model (measured: +0.08 %) and the surface within 0.05 Δx of the exact 46 mm laid
    out (measured +0.003 mm: the rows do not move yet)."""
    case = Case.preset("condition-1").with_overrides({"numerics.dx": 0.003, "numerics.threads": 1})
    u_col = solve_case(case).depth_averaged_velocity_ms
    sim = Simulation(case)
    sim._solver.step(STEPS)
    u1, surface = sim.statistics.measure(sim.particles())
    assert abs(u1 / u_col - 1) < 0.0075, (u1, u_col)
    assert abs(surface - case["domain.depth"]) < 0.05 * case["numerics.dx"], surface


def lever_against_paper(levers, rel_u, abs_surface):
    """Coarse condition 1 with `levers` against the paper's settings on the same start, both
    STEPS steps: U within rel_u (relative) and the surface within abs_surface (m) of the
    paper's run, and the lever's run holding the column velocity."""
    case = coarse_condition_1()
    out = {}
    for name, ov in (("paper", {}), ("lever", levers)):
        sim = Simulation(case.with_overrides(ov))
        sim._solver.step(STEPS)
        out[name] = sim.statistics.measure(sim.particles())
    (u0, s0), (u1, s1) = out["paper"], out["lever"]
    assert u1 == pytest.approx(u0, rel=rel_u)
    assert abs(s1 - s0) < abs_surface
    assert abs(u1 / solve_case(case).depth_averaged_velocity_ms - 1) < 0.0075


@pytest.mark.parametrize(
    "levers",
    [
        {"numerics.precision": "mixed"},
        {"numerics.integrator": "verlet"},
        {"numerics.precision": "mixed", "numerics.integrator": "verlet"},
    ],
    ids=["mixed", "verlet", "mixed+verlet"],
)
def test_fast_levers_follow_the_paper_settings(levers):
    """The speed levers (docs/performance.md) against the paper's f64 predictor-corrector on
    the same start: over these steps the runs are the same flow (chaos has not yet amplified
    the differences: measured equal to 5-6 digits in U and in the surface). Asserted: U within
    1e-4 relative, surface within 1 µm, and the fast run holds the column velocity."""
    lever_against_paper(levers, rel_u=1e-4, abs_surface=1e-6)


def test_density_diffusion_follows_the_paper_settings():
    """Fourtakas density diffusion in place of the MLS filter (with Verlet) against the
    paper's settings on the same start. Not the same arithmetic, so not the same digits:
    measured after these steps (46 mm laid out exactly) U +0.007 % and the surface +5.0 µm
    (no filter and no diffusion: −0.057 %, +29.2 µm). Asserted: U within 0.1 % and the
    surface within 12 µm (so a run whose diffusion did nothing fails), and the run holds
    the column velocity. Long runs of this profile are not stable over the DBC bed
    (docs/numerics.md): this checks the term, not a recommended setting."""
    diffusion = {"numerics.density_diffusion": "fourtakas", "numerics.density_filter": "none", "numerics.integrator": "verlet"}
    lever_against_paper(diffusion, rel_u=1e-3, abs_surface=12e-6)


def test_particle_shifting_reaches_the_core_and_holds_the_column_velocity():
    """The ordered profile (docs/numerics.md, "Particle order"): the presets' mdbc bed,
    Wendland C2 and particle shifting. Over these steps it must hold the column velocity like the paper's
    settings (band as in test_coarse_condition_1_holds_the_column_velocity), and the shift
    must act: the same run with numerics.shifting = 0 ends with other positions. Measured:
    U −0.07 % (no shifting) and +0.12 % (shifting) of the column's, positions up to 0.21 mm
    apart; asserted > 1 µm, far above rounding and far below what was measured."""
    x = {}
    for a in (0.0, 2.0):
        case = coarse_condition_1(**{**ORDERED, "numerics.integrator": "verlet", "numerics.shifting": a})
        sim = Simulation(case)
        sim._solver.step(STEPS)
        p = sim.particles()
        order = np.argsort(p["id"])
        x[a] = p["x"][order]
        u, surface = sim.statistics.measure(p)
    assert abs(u / solve_case(case).depth_averaged_velocity_ms - 1) < 0.0075
    assert surface == pytest.approx(case["domain.depth"], abs=0.0015)
    assert np.abs(x[2.0] - x[0.0]).max() > 1e-6


def test_lower_sound_speed_follows_c0_30_in_the_ordered_profile():
    """The fast profile's sound speed (docs/performance.md, "c₀ = 15 m/s"): the ordered
    numerics with Verlet at c₀ = 15 m/s against the same at 30 m/s, both advanced to the same
    0.1 s of flow from the column start (2256 and 4472 steps). Measured: U −6·10⁻⁵ relative,
    surface +10 µm; at c₀ = 5 m/s (below 10× √(g h)) −3.8·10⁻⁴ and +28 µm. Asserted: U within
    2·10⁻⁴ and the surface within 20 µm, which c₀ = 5 fails."""
    out = {}
    for c0 in (30.0, 15.0):
        sim = Simulation(coarse_condition_1(**{**ORDERED, "numerics.integrator": "verlet", "fluid.sound_speed": c0}))
        sim.advance_to(0.1)
        out[c0] = sim.statistics.measure(sim.particles())
    (u30, s30), (u15, s15) = out[30.0], out[15.0]
    assert u15 == pytest.approx(u30, rel=2e-4)
    assert abs(s15 - s30) < 20e-6


def test_wall_offset_keeps_the_first_fluid_row_down_under_shifting():
    """numerics.wall_offset (docs/validation.md, the ordered numerics over 120 s): with the
    top wall layer on the wall line, its Δx/2 strip overlaps the first fluid row by Δx/4 and
    the shift lifts that row. With the layers 0.25 Δx lower the row stays. Ordered numerics,
    Verlet, c₀ 15, 0.1 s of flow at 3 mm. Measured: the first row's mean height 1.50 → 2.07 mm
    on the line, 1.50 → 1.45 mm with the offset. Asserted: a lift above Δx/8 on the line, and
    within Δx/16 of the start with the offset."""
    first_row = {}
    for offset in (0.0, 0.25):
        sim = Simulation(coarse_condition_1(**{**ORDERED, "numerics.integrator": "verlet", "fluid.sound_speed": 15.0, "numerics.wall_offset": offset}))
        dx = sim.case["numerics.dx"]
        sim.advance_to(0.1)
        p = sim.particles()
        y = np.sort(p["y"][~p["is_wall"]])
        first_row[offset] = y[: round(sim.case["domain.length"] / dx)].mean()
    assert first_row[0.0] - 0.5 * dx > dx / 8, first_row
    assert abs(first_row[0.25] - 0.5 * dx) < dx / 16, first_row


def test_bed_drag_slows_the_flow():
    """Same start, same steps, with and without the sphere drag: the drag must take
    momentum out (deterministic runs, so the difference is the drag alone). Measured
    difference 0.15 % of U; the assertion asks for the sign and a third of that."""
    u = {}
    for drag in (True, False):
        sim = Simulation(coarse_condition_1(**{"bed.drag": drag, "initial.velocity": 0.3}))
        sim._solver.step(STEPS)
        u[drag], _ = sim.statistics.measure(sim.particles())
    assert u[False] - u[True] > 0.0005 * 0.3, u


@pytest.mark.slow
def test_condition_1_with_the_defaults_lands_on_its_column_model(tmp_path):
    """`flumesph run condition-1` with no --set (the job of `make run`: Δx = 1.5 mm, the
    validated numerics, window T-2.5T, about 10 min on 2 cores). Measured in docs/validation.md
    ("The 8 conditions with the defaults"). Asserted: U within 3 % of the column model (the
    issue's target), its 95 % interval narrower than 1 % of U, and the modelled stress
    within 5 % RMS of the linear law."""
    from flumesph.validation import condition_row

    Simulation(Case.preset("condition-1"), out=tmp_path / "run").run(progress=False)
    row = condition_row(tmp_path / "run")
    assert abs(row["sph_u_ms"] / row["column_u_ms"] - 1) < 0.03, row
    assert row["sph_u_ci_ms"] < 0.01 * row["sph_u_ms"], row
    assert row["tau_linear_rms_pct"] < 5.0, row


@pytest.mark.slow
def test_ordered_numerics_reproduce_the_column_model(tmp_path):
    """With the bed friction (mdbc) and the particle disorder (Wendland C2 + shifting) removed,
    the SPH carries the stress through its closure and lands on its own 1D column model
    (docs/research.md, "Particle order"). Condition 1, 3 mm, c₀ 30 m/s, 30 s from the column
    start, window 15-30 s: measured (that run in mixed precision, runs/mdbc/queue_s6e.sh) U
    −1.3 % from the column's (0.293 vs 0.297 m/s; the cubic spline lands 26 % below its
    column), modelled stress within 2.4 % RMS of the linear law. Asserted: U
    within 5 % of the column and the stress within 10 % (about 15 min on one core)."""
    case = Case.preset("condition-1").with_overrides({
        "numerics.scheme": "sphysics", "numerics.dx": 0.003, "initial.velocity": "column", "time.t_end": 30.0, "statistics.start": 15.0,
        "bed.drag_form": "resolution-independent", "fluid.sound_speed": 30.0, "numerics.integrator": "verlet", **ORDERED})
    from flumesph.validation import condition_row

    Simulation(case, out=tmp_path / "run").run(progress=False)
    row = condition_row(tmp_path / "run")
    assert abs(row["sph_u_ms"] / row["column_u_ms"] - 1) < 0.05, row
    assert row["tau_linear_rms_pct"] < 10.0, row


@pytest.mark.slow
def test_shift_in_the_continuity_keeps_the_ordered_layer_to_its_volume():
    """numerics.shifting_continuity (docs/numerics.md, "The shift in the continuity
    equation"): without it the ordered layer expands uniformly because the shift moves
    particles without changing their density. Condition 1, 3 mm, column start, Verlet,
    c₀ 15 m/s, the reference's numerics (wall offset 0.25, no filter), 30 s (≈ 4 min on one
    core). Measured: the top row's mean displacement −0.006 mm at 30 s (+0.808 mm without the
    term, which this fails), U over 25-30 s −0.004 % from 15-20 s (−0.17 % without). Asserted:
    the top row within 0.1 mm of its start, and U over those two spans within 0.1 %."""
    case = coarse_condition_1(**{
        **ORDERED, "numerics.integrator": "verlet", "fluid.sound_speed": 15.0, "numerics.wall_offset": 0.25,
        "numerics.density_filter": "none", "numerics.shifting_continuity": True})
    sim = Simulation(case)
    dx = case["numerics.dx"]
    p0 = sim.particles()
    fluid0 = ~p0["is_wall"]
    top_ids = p0["id"][fluid0][p0["y"][fluid0] > p0["y"][fluid0].max() - 0.5 * dx]
    sim.advance_to(15.0)
    u = {}
    for t in (20.0, 25.0, 30.0):  # U sampled every 0.5 s over the 5 s up to t
        us = []
        while sim.time < t - 1e-9:
            sim.advance_to(min(t, sim.time + 0.5))
            us.append(sim.statistics.measure(sim.particles())[0])
        u[t] = np.mean(us)
    p = sim.particles()
    y_of = dict(zip(p["id"], p["y"]))
    lift = np.mean([y_of[i] for i in top_ids]) - p0["y"][fluid0].max()
    assert abs(lift) < 0.1e-3, lift
    assert abs(u[30.0] / u[20.0] - 1) < 1e-3, u


def test_mdbc_takes_less_momentum_than_the_dbc_bed():
    """The modified DBC exists to remove the DBC bed's numerical friction (numerics.md, "Wall
    treatment"; tools/wall_force.py measured 1.8 Pa of wall force under DBC and 0.2 Pa
    under mdbc over t = 0.2-1 s, the column model's bed stress being 0.25 Pa). Same start,
    same 0.5 s (Verlet), both with 6 wall layers: the fluid's momentum loss per unit bed area
    beyond the column's balance of weight and drag is what the bed takes. Measured over the
    0.5 s: U falls by 7.8 mm/s under DBC and by 3.2 mm/s (0.41 of it) under mdbc, part of which
    is the start-up adjustment both share. Asserted: mdbc loses less than 0.6 of DBC's."""
    loss = {}
    for boundary in ("dbc", "mdbc"):
        sim = Simulation(coarse_condition_1(**{"numerics.boundary": boundary, "numerics.wall_layers": 6, "numerics.integrator": "verlet"}))
        u0, _ = sim.statistics.measure(sim.particles())
        sim.advance_to(0.5)
        u1, _ = sim.statistics.measure(sim.particles())
        loss[boundary] = u0 - u1
    assert 0.0 < loss["mdbc"] < 0.6 * loss["dbc"], loss
