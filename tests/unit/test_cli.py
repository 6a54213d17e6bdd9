"""The command line: contract of design.md, one-line errors with exit status 2."""
import json

import pytest

import flumesph
from flumesph.cli import main, parse_value

from flumesph_cli import run_cli


def test_presets_lists_every_preset(capsys):
    assert main(["presets"]) == 0
    out = capsys.readouterr().out
    for name in flumesph.PRESETS:
        assert name in out


def test_parse_value():
    assert parse_value("0.002") == 0.002
    assert parse_value("30") == 30
    assert parse_value("true") is True
    assert parse_value('"mls"') == "mls"
    assert parse_value("mls") == "mls"
    assert parse_value("[1, 2]") == [1, 2]


def test_run_with_overrides(tmp_path):
    out = tmp_path / "r"
    r = run_cli("run", "flume", "--out", str(out), "--no-progress", "--set", "domain.length=0.03", "--set", "domain.depth=0.012",
                "--set", "numerics.dx=0.002", "--set", "time.t_end=0.001", "--set", "turbulence.model=none")
    assert r.returncode == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["case"] == "flume" and s["steps"] > 0
    assert (out / "case.toml").read_text().count("none") >= 1
    assert str(out) in r.stdout


@pytest.mark.parametrize(
    "args,fragment",
    [
        (["run", "flume", "--set", "numerics.cfl=2"], "numerics.cfl (2.0)"),
        (["run", "flume", "--set", "numerics.kernal=cubic-spline"], 'did you mean "numerics.kernel"'),
        (["run", "flume", "--set", "dx"], "KEY=VALUE"),
        (["run", "no-such-preset"], "unknown preset"),
        (["run", "missing.toml"], "cannot read case file"),
        (["run", "condition-3", "--set", "numerics.scheme=paper"], 'numerics.scheme ("paper") is not allowed: must be one of "validated", "sphysics"'),
        (["run", "condition-3", "--set", "time.t_end=soon"], 'time.t_end ("soon") is not allowed: must be a number in (0, 1e+06] or "auto"'),
    ],
)
def test_bad_input_is_one_line_and_status_2(args, fragment, tmp_path):
    r = run_cli(*args, "--out", str(tmp_path / "x"), cwd=tmp_path)
    assert r.returncode == 2
    lines = [l for l in r.stderr.splitlines() if l.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: ") and fragment in lines[0], r.stderr
    assert "Traceback" not in r.stderr


def test_existing_run_directory_needs_force(tmp_path):
    out = tmp_path / "r"
    out.mkdir()
    (out / "f").write_text("x")
    r = run_cli("run", "poiseuille", "--out", str(out), "--no-progress", "--set", "time.t_end=0.01")
    assert r.returncode == 2 and "--force" in r.stderr
    r = run_cli("run", "poiseuille", "--out", str(out), "--no-progress", "--set", "time.t_end=0.01", "--force")
    assert r.returncode == 0, r.stderr


def test_a_condition_runs_the_validated_recipe_and_the_paper_is_one_switch_away(tmp_path):
    """`flumesph run condition-3` with no --set writes the validated numerics into the run's
    case.toml; `--set numerics.scheme=sphysics` the paper's (the same preset resolved under
    the other scheme). A few steps each at Δx = 3 mm."""
    import tomllib

    cases = {}
    for scheme in ("validated", "sphysics"):
        out = tmp_path / scheme
        extra = [] if scheme == "validated" else ["--set", "numerics.scheme=sphysics"]
        r = run_cli("run", "condition-3", "--out", str(out), "--no-progress", "--set", "numerics.dx=0.003", "--set", "time.t_end=0.002", *extra)
        assert r.returncode == 0, r.stderr
        cases[scheme] = tomllib.loads((out / "case.toml").read_text())
    v, p = cases["validated"], cases["sphysics"]
    assert (v["numerics"]["scheme"], v["numerics"]["kernel"], v["numerics"]["integrator"], v["initial"]["velocity"]) == ("validated", "wendland-c2", "verlet", "column")
    assert (p["numerics"]["scheme"], p["numerics"]["kernel"], p["numerics"]["integrator"], p["initial"]["velocity"]) == ("sphysics", "cubic-spline", "predictor-corrector", 0.26)
    assert (v["fluid"]["sound_speed"], p["fluid"]["sound_speed"]) == (15.0, 60.0)
    # the same bed but for the drag's form: the validated one does not grow as 1/Δx
    assert (v["bed"].pop("drag_form"), p["bed"].pop("drag_form")) == ("resolution-independent", "paper")
    assert v["domain"] == p["domain"] and v["bed"] == p["bed"] and v["reference"] == p["reference"]
