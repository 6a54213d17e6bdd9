"""flumesph.presets: the built-in cases, Table 1 and Table 2 as read from the paper's data,
and a description that says which numerics each preset runs."""
import csv
from pathlib import Path

import pytest

from flumesph import Case
from flumesph.presets import PRESETS, TABLE1, TABLE2

REFERENCE = Path(__file__).resolve().parents[3] / "shared" / "reference"


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_each_preset_builds_and_says_which_numerics_it_runs(name):
    case = Case.preset(name)
    assert case.name == name
    text = PRESETS[name].description.lower()
    assert "validated" in text or "sphysics" in text, name


def _rows(path):
    with open(path) as f:
        return {int(r["condition"]): r for r in csv.DictReader(line for line in f if not line.startswith("#"))}


@pytest.mark.skipif(not REFERENCE.exists(), reason="the shared reference data is not beside the checkout")
def test_the_packaged_tables_are_the_papers():
    assert TABLE1 == _rows(REFERENCE / "table1_flow_conditions.csv")
    assert TABLE2 == _rows(REFERENCE / "table2_water_surface.csv")


def test_eight_conditions_with_their_reference_numbers():
    assert sorted(TABLE1) == list(range(1, 9))
    for n in range(1, 9):
        c = Case.preset(f"condition-{n}")
        assert c["reference.mean_velocity"] == float(TABLE1[n]["mean_velocity_ms"])
