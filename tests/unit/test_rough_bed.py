"""The rough-bed model on the Python side: the eight condition presets, the statistics
helpers and the steady-state rule (the column model: test_column.py)."""

import numpy as np
import pytest

from flumesph import Case, CaseError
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
    assert sorted(before) == sorted(PRESETS)
    for name, old in before.items():
        new = Case.preset(name).with_overrides({"numerics.scheme": "sphysics"}).to_dict()
        assert new["numerics"].pop("scheme") == "sphysics"
        assert new["numerics"].pop("pair_loop") == "auto"
        # fields added since hold their defaults, which change nothing of the run
        assert new["statistics"].pop("drift_tolerance") == 0.005
        assert (new["bed"].pop("model"), new["bed"].pop("section")) == ("drag", "centreline")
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
