"""The rough-bed model on the Python side: the eight condition presets, the statistics
helpers and the steady-state rule (the column model: test_column.py)."""

import math
import warnings
from pathlib import Path

import numpy as np
import pytest

from flumesph import Case, CaseError
from flumesph.schema import UNIT_WIDTH

from flumesph_cli import one_error_line, run_cli, stderr_lines
from flumesph.column import end_time, relaxation_time, solve_case, statistics_start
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
    # presets added since (the exact references of numerical dissipation) are not in it
    assert set(before) <= set(PRESETS) and set(PRESETS) - set(before) == {"taylor-green", "standing-wave", "dam-break"}
    for name, old in before.items():
        new = Case.preset(name).with_overrides({"numerics.scheme": "sphysics"}).to_dict()
        assert new["numerics"].pop("scheme") == "sphysics"
        assert new["numerics"].pop("pair_loop") == "auto"
        # fields added since hold their defaults, which change nothing of the run
        assert new["statistics"].pop("drift_tolerance") == 0.005
        assert (new["bed"].pop("model"), new["bed"].pop("section"), new["bed"].pop("porous_fraction")) == ("drag", "centreline", 0.5)
        assert (new["fluid"].pop("background_pressure"), new["numerics"].pop("shifting_speed"), new["numerics"].pop("pressure_gradient"), new["numerics"].pop("split_margin")) == (0.0, "flow", "symmetric", 0.0225)
        assert (new["initial"].pop("speed"), new["initial"].pop("wave_amplitude")) == (1.0, 0.004)
        assert (new["time"].pop("stop"), new["statistics"].pop("tolerance"), new["statistics"].pop("min_window")) == ("t_end", 0.005, "auto")
        # the one change made since on purpose: the global drag constant b, 0.46 → 0.43 m
        # (schema.UNIT_WIDTH), the same under both schemes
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


# A rough-bed flume of the user's own (issue 35): the validated recipe follows the case ----------
GRAVEL = Path(__file__).parents[2] / "reference-runs" / "own-flumes" / "my-flume.toml"


def test_a_rough_bed_flume_of_ones_own_gets_the_validated_recipe():
    """Only the geometry written (reference-runs/own-flumes/my-flume.toml): every field left out gets what
    the condition presets get, the closure, the drag constant and form, c₀ and the protocol."""
    c = Case.from_toml(GRAVEL)
    assert (c["turbulence.model"], c["bed.unit_width"], c["bed.drag_form"]) == ("mixing-length", UNIT_WIDTH, "resolution-independent")
    assert (c["initial.velocity"], c["time.t_end"], c["statistics.start"]) == ("column", "auto", "auto")
    assert (c["numerics.kernel"], c["numerics.boundary"], c["numerics.integrator"]) == ("wendland-c2", "mdbc", "verlet")
    col = solve_case(c)
    fastest = float(np.max(col.u_ms))
    assert c["fluid.sound_speed"] == max(15.0, math.ceil(10 * fastest)) >= 10 * fastest
    assert c.warnings == []
    # the same fields as a preset's, field for field, but for the geometry and the reference data
    mine = c.to_dict()
    preset = Case.preset("condition-1").to_dict()
    assert (mine["numerics"].pop("dx"), preset["numerics"].pop("dx")) == (0.003, 0.0015)
    for section in ("numerics", "turbulence", "time", "initial", "statistics", "fluid"):
        assert mine[section] == preset[section], section


def test_a_field_one_writes_wins_over_the_recipe():
    c = Case.from_toml(GRAVEL).with_overrides({"turbulence.model": "smagorinsky", "fluid.sound_speed": 30.0, "bed.drag_form": "paper", "time.t_end": 2.0})
    assert (c["turbulence.model"], c["fluid.sound_speed"], c["bed.drag_form"], c["time.t_end"]) == ("smagorinsky", 30.0, "paper", 2.0)
    assert c["bed.unit_width"] == UNIT_WIDTH and c["initial.velocity"] == "column"


def test_under_sphysics_a_rough_bed_flume_gets_the_papers_protocol():
    c = Case.from_toml(GRAVEL).with_overrides({"numerics.scheme": "sphysics"})
    col = solve_case(c)
    assert (c["bed.drag_form"], c["fluid.sound_speed"], c["time.t_end"]) == ("paper", 60.0, 120.0)
    assert c["initial.velocity"] == pytest.approx(col.depth_averaged_velocity_ms)  # no measured U: the column's
    assert statistics_start(c) == 100.0
    measured = c.with_overrides({"reference.mean_velocity": 0.41})
    assert measured["initial.velocity"] == 0.41


@pytest.mark.parametrize("n", [1, 4, 8])
def test_a_change_of_dx_changes_the_numerics_not_the_bed(n):
    """The resolution-independent drag: the column U at 1.5 and 3 mm is the same (to the bit:
    the drag no longer sees Δx); the paper's form under "sphysics" is not (+17 % for
    condition 1 at 3 mm)."""
    c = Case.preset(f"condition-{n}")
    u = [solve_case(c.with_overrides({"numerics.dx": dx})).depth_averaged_velocity_ms for dx in (0.0015, 0.003)]
    assert u[0] == u[1]
    paper = [solve_case(c.with_overrides({"numerics.scheme": "sphysics", "numerics.dx": dx})).depth_averaged_velocity_ms for dx in (0.0015, 0.003)]
    assert paper[0] == pytest.approx(u[0], rel=1e-12)  # the two forms agree at 1.5 mm
    assert paper[1] > 1.1 * paper[0]


def test_a_case_file_may_start_from_a_preset(tmp_path):
    p = tmp_path / "steeper.toml"
    p.write_text('base = "condition-3"\nname = "condition-3-steeper"\n[domain]\nslope = 0.003\n')
    c = Case.from_toml(p)
    want = Case.preset("condition-3").with_overrides({"name": "condition-3-steeper", "domain.slope": 0.003})
    assert c == want and c.to_dict() == want.to_dict()
    assert c["reference.mean_velocity"] == Case.preset("condition-3")["reference.mean_velocity"]
    # the fields not written follow the preset and the scheme: the paper's scheme is one field away
    assert c.with_overrides({"numerics.scheme": "sphysics"})["initial.velocity"] == c["reference.mean_velocity"]
    # case.toml of a run directory is fully resolved: no base, the same case read back
    assert "base" not in c.to_toml() and Case.from_toml_string(c.to_toml()) == c
    p.write_text('base = "condition-33"\n')
    with pytest.raises(CaseError, match='unknown base "condition-33"; did you mean "condition-3"'):
        Case.from_toml(p)
    p.write_text("base = 3\n")
    with pytest.raises(CaseError, match="base \\(3\\) must be the name of a preset"):
        Case.from_toml(p)


def test_physics_that_cannot_be_meant_gets_a_clear_word_before_anything_runs():
    c = Case.from_toml(GRAVEL)
    # no closure in a flow of Re ~ 10⁶: a warning that it will be laminar
    laminar = c.with_overrides({"turbulence.model": "none"})
    assert any("will be laminar" in w and "Reynolds number" in w for w in laminar.warnings), laminar.warnings
    # c₀ the user wrote, below 10× the column's speed: which c₀ would do
    slow = c.with_overrides({"fluid.sound_speed": 4.0})
    fastest = max(float(np.max(solve_case(slow).u_ms)), slow.expected_speed())
    assert any(f"fluid.sound_speed = {math.ceil(10 * fastest)} would do" in w for w in slow.warnings), slow.warnings
    # a column with nothing to hold the weight: a CaseError naming the cause, no NumPy warning
    runaway = c.with_overrides({"bed.drag": False, "turbulence.model": "none", "fluid.viscosity": 1e-12, "initial.velocity": 0.3})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(CaseError, match='finds no steady flow.*turbulence.model = "none"'):
            solve_case(runaway)


def test_the_column_command_says_it_once_without_numpy_warnings():
    r = run_cli("column", str(GRAVEL), "--set", "turbulence.model=none", "--set", "fluid.sound_speed=15")
    assert r.returncode == 0, r.stderr
    lines = stderr_lines(r)
    assert len(lines) == 2 and all(l.startswith("warning: ") for l in lines), r.stderr
    assert "Warning" not in r.stderr  # no RuntimeWarning from NumPy
    r = run_cli("column", str(GRAVEL), "--set", "bed.drag=false", "--set", "turbulence.model=none", "--set", "fluid.viscosity=1e-12")
    assert "finds no steady flow" in one_error_line(r)
