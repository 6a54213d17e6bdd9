"""numerics.pressure_gradient = "split" (pressure/hydrostatic_split.rs): the cases that may
use it and the word a case gets that may not. Its physics is tested in the core
(tests/integration/pressure_split.rs)."""
import pytest

from flumesph import Case, CaseError, Simulation


def test_a_tank_has_no_still_surface_to_hang_the_reference_from():
    case = Case.preset("dam-break").with_overrides({"numerics.pressure_gradient": "split"})
    with pytest.raises(CaseError, match=r'numerics.pressure_gradient: "split" .* only a flume or a channel'):
        Simulation(case)


def test_the_margin_must_be_a_depth_within_the_water():
    with pytest.raises(CaseError, match=r"numerics.split_margin"):
        Case.preset("condition-1").with_overrides({"numerics.pressure_gradient": "split", "numerics.split_margin": -1.0})
    with pytest.raises(CaseError, match=r"numerics.split_margin \(0.1 m\) must be below the water depth domain.depth"):
        Case.preset("condition-1").with_overrides({"numerics.pressure_gradient": "split", "numerics.split_margin": 0.1})


def test_a_flume_runs_with_it_and_its_case_says_so(tmp_path):
    case = Case.preset("condition-1").with_overrides({
        "numerics.pressure_gradient": "split", "numerics.dx": 0.003, "time.t_end": 0.02,
        "statistics.start": 0.0, "statistics.interval": 0.01, "numerics.threads": 1})
    Simulation(case, out=tmp_path / "r").run()
    kept = Case.from_toml(tmp_path / "r" / "case.toml")
    assert (kept["numerics.pressure_gradient"], kept["numerics.split_margin"]) == ("split", 0.0225)
