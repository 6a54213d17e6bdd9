"""flumesph.schema: every field is declared once, with a unit, a description, a default that
passes its own check, and a section; the scheme defaults name real fields."""
import pytest

from flumesph import Case, CaseError
from flumesph.schema import BY_KEY, FIELDS, SECTIONS, VALIDATED


def test_each_field_is_declared_once_with_a_description_and_a_section():
    keys = [f.key for f in FIELDS]
    assert len(keys) == len(set(keys))
    for f in FIELDS:
        assert f.doc.strip(), f.key
        assert f.key == "name" or f.key.split(".")[0] in SECTIONS, f.key


@pytest.mark.parametrize("f", [f for f in FIELDS if f.kind in ("float", "int")], ids=lambda f: f.key)
def test_numeric_defaults_lie_in_their_range_and_the_range_is_enforced(f):
    if f.low is not None:
        assert f.default >= f.low or (f.default == f.low and not f.low_open), f.key
        below = f.low - (1 if f.kind == "int" else max(1e-6, abs(f.low) * 1e-3))
        with pytest.raises(CaseError, match=f.key.replace(".", r"\.")):
            Case({f.key: below})
    if f.high is not None:
        assert f.default <= f.high, f.key


@pytest.mark.parametrize("f", [f for f in FIELDS if f.kind == "choice"], ids=lambda f: f.key)
def test_choices_hold_their_default_and_refuse_others(f):
    assert f.default in f.choices, f.key
    with pytest.raises(CaseError, match="must be one of"):
        Case({f.key: "no-such-choice"})


def test_the_validated_scheme_sets_only_declared_fields():
    for kind, values in VALIDATED.items():
        for key in values:
            assert key in BY_KEY, (kind, key)
