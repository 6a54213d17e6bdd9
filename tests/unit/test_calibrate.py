"""`flumesph calibrate` (calibrate.py): a planted constant comes back, the floor of a pair of
conditions that differ in slope alone, Table 1 by default, and the reference CSV's errors."""
import json
import math

import pytest

from flumesph import Case, CaseError
from flumesph.calibrate import Reference, calibrate, floor, read_reference, table1
from flumesph.column import solve_case

from flumesph_cli import run_cli

HEADER = "name,water_depth_m,bed_slope,mean_velocity_ms,sphere_diameter_m,roughness_height_m\n"


def cli(*args):
    return run_cli("calibrate", *args)


def test_a_planted_drag_coefficient_is_recovered(tmp_path):
    # "measured" velocities made by the column model with C_d = 0.65 over four of Table 1's
    # geometries; the fit over C_d (b fixed at the presets' 0.43 m) must give 0.65 back
    rows = [r for r in table1() if r.name in ("condition-1", "condition-4", "condition-6", "condition-8")]
    lines = []
    for r in rows:
        u = solve_case(r.case().with_overrides({"bed.drag_coefficient": 0.65})).depth_averaged_velocity_ms
        lines.append(f"{r.name},{r.water_depth_m!r},{r.bed_slope!r},{u!r},{r.sphere_diameter_m!r},{r.roughness_height_m!r}\n")
    path = tmp_path / "planted.csv"
    path.write_text("# made by the column model with C_d = 0.65\n" + HEADER + "".join(lines))
    r = cli(str(path), "--parameter", "drag_coefficient", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["parameter"] == "bed.drag_coefficient" and out["fixed"] == {"bed.unit_width": 0.43}
    # brentq stops within 1e-5 of log(C_d/b); the errors are then ~1e-5 × dU/dlog q / U
    assert out["value"] == pytest.approx(0.65, rel=2e-5)
    assert out["worst_error_pct"] < 1e-3 and set(out["errors_pct"]) == {r.name for r in rows}
    assert out["floor_pct"] == 0.0 and out["floor_pairs"] == []


def test_the_floor_of_two_conditions_that_differ_in_slope_alone():
    a = Reference("a", 0.07, 0.002, 0.33, 0.025, 0.01)
    b = Reference("b", 0.07, 0.003, 0.36, 0.025, 0.01)
    r = (0.36 / 0.33) / math.sqrt(1.5)  # measured ratio over the √S₀ ratio of a depth-and-bed model
    least, pairs = floor([a, b, Reference("c", 0.05, 0.003, 0.36, 0.025, 0.01)])
    assert least == pytest.approx(100 * (1 - r) / (1 + r), rel=1e-12) and least == pytest.approx(5.780, abs=1e-3)
    assert [p[:2] for p in pairs] == [("a", "b")]
    # the errors that split the factor evenly reach the floor and no lower: e_a = +f, e_b = −f
    f = least / 100
    assert (1 - f) / (1 + f) == pytest.approx(r * 1.0, rel=1e-12)


def test_table_1_by_default_matches_the_presets_at_the_fitted_width():
    refs = table1()
    out = calibrate(refs)
    assert out["parameter"] == "bed.unit_width" and 0.40 < out["value"] < 0.46
    # the errors are those of the condition presets run with that width
    for n in (3, 4, 6):
        u = solve_case(Case.preset(f"condition-{n}").with_overrides({"bed.unit_width": out["value"]})).depth_averaged_velocity_ms
        assert out["errors_pct"][f"condition-{n}"] == pytest.approx(100 * (u / refs[n - 1].mean_velocity_ms - 1), abs=1e-9)
    # minimax: the largest and the most negative errors balance, and no fit beats the floor
    e = out["errors_pct"].values()
    assert max(e) == pytest.approx(-min(e), abs=1e-3)
    assert out["worst_error_pct"] >= out["floor_pct"] > 5.7
    assert [p["conditions"] for p in out["floor_pairs"]] == [["condition-4", "condition-5"]]


@pytest.mark.parametrize(
    "text, message",
    [
        ("name,water_depth_m,bed_slope\nx,0.04,0.004\n", r"the header lacks mean_velocity_ms, sphere_diameter_m, roughness_height_m"),
        (HEADER.replace("bed_slope", "slope"), r"the header lacks bed_slope"),
        (HEADER + "x,0.04,0.004,fast,0.025,0.01\n", r"data line 1: mean_velocity_ms \('fast'\) is not a number"),
        (HEADER + "x,0.04,-0.004,0.3,0.025,0.01\n", r"data line 1: bed_slope \(-0.004\) must be a positive number"),
        (HEADER + "x,0.04,0.004,0.3,0.025,0.03\n", r"x: roughness_height_m \(0.03\) must not exceed sphere_diameter_m"),
        (HEADER.rstrip("\n") + ",colour\nx,0.04,0.004,0.3,0.025,0.01,red\n", r"unknown column colour"),
        ("# nothing\n", r"no rows"),
    ],
)
def test_a_malformed_reference_file_gets_a_clear_error(tmp_path, text, message):
    path = tmp_path / "ref.csv"
    path.write_text(text)
    with pytest.raises(CaseError, match=message):
        read_reference(path)
    r = cli(str(path))
    assert r.returncode == 2 and r.stderr.startswith("error: ") and len(r.stderr.strip().splitlines()) == 1
