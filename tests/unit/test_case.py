"""Case loading and validation: every bad input is a CaseError naming field, value and rule."""
import math

import pytest

import flumesph
from flumesph import Case, CaseError
from flumesph.schema import FIELDS


def test_defaults_are_valid_and_resolved():
    case = Case()
    d = case.to_dict()
    assert d["numerics"]["dx"] == 0.0015
    assert d["fluid"]["sound_speed"] == 60.0
    # every schema field is present in the resolved case
    for f in FIELDS:
        section, _, leaf = f.key.partition(".")
        assert (d[section][leaf] if leaf else d[section]) == f.default


@pytest.mark.parametrize("name", list(flumesph.PRESETS))
def test_presets_are_valid(name):
    case = Case.preset(name)
    assert case.name == name
    assert Case(case.to_dict()) == case


def test_toml_round_trip(tmp_path):
    case = Case.preset("poiseuille").with_overrides({"numerics.dx": 1e-4, "initial.velocity": 0.0})
    path = tmp_path / "c.toml"
    path.write_text(case.to_toml())
    assert Case.from_toml(path) == case


def test_overrides_use_dotted_keys():
    case = Case.preset("flume").with_overrides({"numerics.dx": 0.002, "turbulence.model": "none"})
    assert case["numerics.dx"] == 0.002 and case["turbulence.model"] == "none"
    # the original is unchanged
    assert Case.preset("flume")["numerics.dx"] == 0.0015


BAD = [
    # (data, fragments that must appear in the message)
    ({"numerics": {"dx": -0.001}}, ["numerics.dx", "-0.001", "(0, 1]"]),
    ({"numerics": {"dx": "fine"}}, ["numerics.dx", "not a number"]),
    ({"numerics": {"cfl": 1.5}}, ["numerics.cfl", "1.5", "(0, 1]"]),
    ({"numerics": {"cfl": 0.0}}, ["numerics.cfl", "(0, 1]"]),
    ({"numerics": {"kernel": "gaussian"}}, ["numerics.kernel", '"gaussian"', '"cubic-spline"', '"wendland-c2"']),
    ({"numerics": {"filter_interval": 2.5}}, ["numerics.filter_interval", "integer"]),
    ({"numerics": {"filter_interval": 0}}, ["numerics.filter_interval", "[1,"]),
    ({"fluid": {"eos": "ideal-gas"}}, ["fluid.eos", '"tait"', '"linear"']),
    ({"fluid": {"viscosity": float("nan")}}, ["fluid.viscosity", "finite"]),
    ({"fluid": {"sound_speed": 0}}, ["fluid.sound_speed", "(0,"]),
    ({"bed": {"drag": "yes"}}, ["bed.drag", "true or false"]),
    ({"initial": {"velocity": "fast"}}, ["initial.velocity", '"rest"']),
    ({"domain": {"kind": "river"}}, ["domain.kind", '"flume"']),
    ({"domain": {"kind": "tank", "fluid_blocks": []}}, ["domain.fluid_blocks", "at least one"]),
    ({"domain": {"kind": "tank", "length": 0.1, "height": 0.1, "fluid_blocks": [{"x": [0.0, 0.2], "y": [0.0, 0.05]}]}}, ["fluid_blocks[0]", "inside the tank"]),
    ({"domain": {"kind": "tank", "fluid_blocks": [{"x": [0.1, 0.0], "y": [0.0, 0.05]}]}}, ["fluid_blocks[0]", "x1 > x0"]),
    ({"domain": {"kind": "tank", "fluid_blocks": [{"x": [0.0, 0.1]}]}}, ["fluid_blocks[0]"]),
    ({"domain": {"depth": 0.046}, "bed": {"drag": True, "roughness_height": 0.05, "sphere_diameter": 0.1}}, ["bed.roughness_height", "0.05 m", "below the water depth", "0.046"]),
    ({"bed": {"drag": True, "roughness_height": 0.02, "sphere_diameter": 0.01}}, ["bed.roughness_height", "sphere_diameter"]),
    ({"domain": {"kind": "channel"}, "bed": {"drag": True}}, ["bed.drag", "flume"]),
    ({"domain": {"length": 0.005}}, ["domain.length", "3 neighbour cells"]),
    ({"domain": {"depth": 0.001}}, ["domain.depth"]),
    ({"initial": {"velocity": "profile", "profile_y": [0.0], "profile_u": [0.1]}}, ["initial.profile_y", "same length"]),
    ({"initial": {"velocity": "profile", "profile_y": [0.0, 0.01, 0.005], "profile_u": [0.0, 0.1, 0.2]}}, ["profile_y", "increasing"]),
    ({"name": 3}, ["name", "string"]),
]


@pytest.mark.parametrize("data,fragments", BAD)
def test_bad_cases_give_clear_errors(data, fragments):
    with pytest.raises(CaseError) as err:
        Case(data)
    msg = str(err.value)
    for frag in fragments:
        assert frag in msg, f"{frag!r} not in {msg!r}"
    assert "\n" not in msg


@pytest.mark.parametrize(
    "data,suggestion",
    [
        ({"numerics": {"kernal": "cubic-spline"}}, "numerics.kernel"),
        ({"numerics": {"cfll": 0.2}}, "numerics.cfl"),
        ({"fluid": {"sound_sped": 30}}, "fluid.sound_speed"),
        ({"numerix": {"dx": 0.001}}, "numerics"),
        ({"turbulence": {"smagorinsky": 0.2}}, "turbulence.smagorinsky_cs"),
    ],
)
def test_unknown_keys_suggest_the_closest(data, suggestion):
    with pytest.raises(CaseError, match="unknown case key") as err:
        Case(data)
    assert f'did you mean "{suggestion}' in str(err.value)


def test_unknown_override_key():
    with pytest.raises(CaseError, match='did you mean "numerics.dx"'):
        Case.preset("flume").with_overrides({"numerics.ddx": 0.002})


def test_unknown_preset_suggests():
    with pytest.raises(CaseError, match='did you mean "poiseuille"'):
        Case.preset("poiseuile")


def test_malformed_toml_gives_line_and_column(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('name = "x"\n[numerics]\ndx = = 0.002\n')
    with pytest.raises(CaseError) as err:
        Case.from_toml(path)
    msg = str(err.value)
    assert "bad.toml" in msg and "line 3" in msg and "column" in msg


def test_missing_file():
    with pytest.raises(CaseError, match="cannot read case file"):
        Case.from_toml("/nonexistent/case.toml")


def test_rounding_is_reported():
    case = Case.preset("flume")  # 0.2 m and 46 mm are not whole multiples of 1.5 mm
    assert any("domain.length" in n and "133" in n for n in case.notes)
    assert any("domain.depth" in n and "31" in n for n in case.notes)


def test_low_sound_speed_warns():
    case = Case.preset("flume").with_overrides({"fluid.sound_speed": 2.0})
    assert any("fluid.sound_speed" in w for w in case.warnings)
    assert not Case.preset("flume").warnings


def test_gravity_is_tilted_exactly():
    gx, gy = Case.preset("flume").gravity_vector()
    theta = math.atan(0.004)
    assert gx == pytest.approx(9.81 * math.sin(theta), rel=1e-15)
    assert gy == pytest.approx(-9.81 * math.cos(theta), rel=1e-15)
