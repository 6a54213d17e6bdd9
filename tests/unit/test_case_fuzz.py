"""Property-based tests of the case loader (hypothesis): random and mutated case files may
only give a valid case or a CaseError, never another exception."""
import copy

import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from flumesph import Case, CaseError
from flumesph.presets import PRESETS
from flumesph.schema import FIELDS

KEYS = [f.key for f in FIELDS]
values = st.one_of(
    st.none(), st.booleans(), st.integers(-10**6, 10**6), st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=12), st.lists(st.floats(-1, 1), max_size=3), st.dictionaries(st.text(max_size=3), st.integers(), max_size=2),
)


def load(data):
    try:
        case = Case(data)
    except CaseError as e:
        assert str(e)  # a message that says something
        return None
    assert Case(case.to_dict()) == case  # a valid case round-trips
    return case


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(preset=st.sampled_from(sorted(PRESETS)), key=st.sampled_from(KEYS), value=values)
def test_mutating_one_field_of_a_preset(preset, key, value):
    data = copy.deepcopy(PRESETS[preset].data)
    section, _, leaf = key.partition(".")
    if leaf:
        data.setdefault(section, {})
        if not isinstance(data[section], dict):
            data[section] = {}
        data[section][leaf] = value
    else:
        data[section] = value
    load(data)


@settings(max_examples=200, deadline=None)
@given(st.dictionaries(st.text(max_size=10), st.one_of(values, st.dictionaries(st.text(max_size=10), values, max_size=4)), max_size=6))
def test_random_documents(data):
    load(data)


@settings(max_examples=200, deadline=None)
@given(preset=st.sampled_from(sorted(PRESETS)), cut=st.integers(0, 2000), junk=st.text(max_size=8))
def test_mutated_toml_text(preset, cut, junk):
    text = tomli_w.dumps(PRESETS[preset].data)
    cut = min(cut, len(text))
    mutated = text[:cut] + junk + text[cut:]
    try:
        Case.from_toml_string(mutated)
    except CaseError as e:
        assert str(e)


def test_malformed_toml_names_line_and_column():
    try:
        Case.from_toml_string('[numerics]\ndx = 0.002\ncfl = = 0.1\n', source="bad.toml")
    except CaseError as e:
        assert "bad.toml" in str(e) and "line 3" in str(e) and "column" in str(e)
    else:
        raise AssertionError("no error")


def test_statistics_window_must_lie_inside_the_run():
    try:
        Case.preset("incline").with_overrides({"statistics.start": 0.5})
    except CaseError as e:
        assert "statistics.start (0.5 s) must be before time.t_end (0.3 s)" in str(e)
    else:
        raise AssertionError("no error")
