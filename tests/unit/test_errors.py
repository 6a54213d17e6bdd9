"""flumesph.errors: what each error is (so `except ValueError` and `except OSError` catch
what a user expects), and that the compiled core's failures arrive as them, with their
fields."""
import pytest

from flumesph import Case, Simulation
from flumesph.errors import CaseError, CheckpointError, FlumesphError, InstabilityError, OutputError


def test_each_error_is_a_flumesph_error_and_the_builtin_it_stands_for():
    assert issubclass(CaseError, ValueError) and issubclass(OutputError, OSError) and issubclass(InstabilityError, RuntimeError)
    for e in (CaseError, OutputError, InstabilityError, CheckpointError):
        assert issubclass(e, FlumesphError)


def test_a_bad_field_is_a_case_error_naming_it():
    with pytest.raises(ValueError, match="numerics.dx"):
        Case.preset("poiseuille").with_overrides({"numerics.dx": -1.0})


def test_the_cores_instability_arrives_with_where_and_what(tmp_path):
    sim = Simulation(Case.preset("poiseuille").with_overrides({"numerics.dt_min": 0.5}))
    with pytest.raises(InstabilityError) as info:
        sim.advance_to(0.01)
    e = info.value
    assert e.step is not None and e.step >= 0 and e.time is not None and e.time >= 0.0
    assert e.hint and str(e)


def test_resuming_what_is_not_a_run_is_a_checkpoint_error(tmp_path):
    with pytest.raises(CheckpointError, match="not a run directory"):
        Simulation.load(tmp_path)
