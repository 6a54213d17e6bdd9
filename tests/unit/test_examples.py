"""Each file of examples/ does what its comments say: my_flume.toml is a flume of none of the
8 conditions that gets the validated recipe, its column model, a short run and a
calibration; measured_profile.csv is read by `report --measured`; the notebook runs from top
to bottom against a kept run."""
import json
import math
import shutil
from pathlib import Path

import pytest

from flumesph import PRESETS, Case
from flumesph.analysis import log_law
from flumesph.column import solve_case
from flumesph.schema import UNIT_WIDTH

from flumesph_cli import run_cli

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
MY_FLUME = EXAMPLES / "my_flume.toml"
MEASURED = EXAMPLES / "measured_profile.csv"
NOTEBOOK = EXAMPLES / "reading_a_run.ipynb"
CONDITION_3 = ROOT / "reference-runs" / "defaults" / "condition-3"


def test_examples_holds_only_what_a_user_starts_from():
    """The diagnostics live in tools/; examples/ is the case file, the measured profile, the
    notebook, the sweeps and their README."""
    names = {p.name for p in EXAMPLES.iterdir()}
    assert names == {"README.md", "my_flume.toml", "measured_profile.csv", "reading_a_run.ipynb", "sweeps"}


def test_my_flume_is_none_of_the_presets_and_gets_the_validated_recipe():
    case = Case.from_toml(MY_FLUME)
    assert (case["bed.sphere_diameter"], case["domain.slope"]) == (0.012, 0.003)
    assert case["domain.depth"] - case.datum == pytest.approx(0.050, abs=1e-12)  # h_w = 50 mm, as the comment says
    geometry = ("bed.sphere_diameter", "bed.roughness_height", "domain.slope", "domain.depth")
    assert all(tuple(Case.preset(n)[k] for k in geometry) != tuple(case[k] for k in geometry) for n in PRESETS if n.startswith("condition-"))
    assert case["turbulence.model"] == "mixing-length"
    assert case["bed.unit_width"] == UNIT_WIDTH
    assert case["bed.drag_form"] == "resolution-independent"
    assert case["initial.velocity"] == "column"


def test_my_flume_column_model_gives_the_u_its_comments_quote():
    r = run_cli("column", str(MY_FLUME))
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert round(out["depth_averaged_velocity_ms"], 3) == 0.418
    assert out["water_depth_mm"] == pytest.approx(50.0, abs=1e-9)


def test_my_flume_runs_and_keeps_its_column_velocity(tmp_path):
    """The run as the comments give it, to 0.4 s here: from the column profile it keeps the
    column's U (within 3 %: a start from the steady column drifts little in 0.4 s)."""
    out = tmp_path / "my-flume"
    r = run_cli("run", str(MY_FLUME), "--out", str(out), "--no-progress", "--set", "time.t_end=0.4", "--set", "statistics.start=0.2")
    assert r.returncode == 0, r.stderr
    summary = json.loads((out / "summary.json").read_text())
    column = solve_case(Case.from_toml(MY_FLUME)).depth_averaged_velocity_ms
    assert summary["depth_averaged_velocity_ms"] == pytest.approx(column, rel=0.03)
    assert Case.from_toml(out / "case.toml") == Case.from_toml(MY_FLUME).with_overrides({"time.t_end": 0.4, "statistics.start": 0.2})


def test_calibrating_on_conditions_of_ones_own(tmp_path):
    """The CSV the comments describe, with two of Table 1's measured conditions in it: the
    fitted b is a length in metres, and the column with it meets those conditions no worse
    than with the recipe's b."""
    header = "name,water_depth_m,bed_slope,mean_velocity_ms,sphere_diameter_m,roughness_height_m"
    rows = []
    for n in (3, 8):
        c = Case.preset(f"condition-{n}")
        rows.append(f"c{n},{c['reference.depth']},{c['domain.slope']},{c['reference.mean_velocity']},{c['bed.sphere_diameter']},{c['bed.roughness_height']}")
    path = tmp_path / "my_conditions.csv"
    path.write_text(header + "\n" + "\n".join(rows) + "\n")
    r = run_cli("calibrate", str(path), "--json")
    assert r.returncode == 0, r.stderr
    fit = json.loads(r.stdout)
    assert fit["parameter"] == "bed.unit_width" and fit["unit"] == "m"
    assert 0.01 < fit["value"] < 10
    errors_at_recipe = []
    for n in (3, 8):
        c = Case.preset(f"condition-{n}")
        u = solve_case(c).depth_averaged_velocity_ms
        errors_at_recipe.append(abs(u / c["reference.mean_velocity"] - 1) * 100)
    assert fit["worst_error_pct"] <= max(errors_at_recipe) + 1e-6


def test_measured_profile_is_the_log_law_its_header_names():
    lines = [l for l in MEASURED.read_text().splitlines() if l and not l.startswith("#")]
    assert lines[0] == "y_m,u_ms"
    c3 = Case.preset("condition-3")
    for line in lines[1:]:
        y, u = map(float, line.split(","))
        assert u == pytest.approx(float(log_law(y, c3["reference.shear_velocity"], c3["reference.hydraulic_roughness"])), abs=5e-5)


def test_report_against_the_measured_profile(tmp_path):
    """The command of the CSV's header, on a copy of the kept condition-3 run."""
    run = tmp_path / "condition-3"
    shutil.copytree(CONDITION_3, run)
    r = run_cli("report", str(run), "--measured", str(MEASURED))
    assert r.returncode == 0, r.stderr
    numbers = json.loads((run / "report" / "measured.json").read_text())
    assert numbers["points"] == 11 and numbers["points_outside"] == 0
    assert math.isfinite(numbers["velocity_msep_pct"]) and numbers["velocity_msep_pct"] > 0
    assert (run / "report" / "measured_profile.png").stat().st_size > 0


def test_the_notebook_runs_top_to_bottom():
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    nb = nbformat.read(NOTEBOOK, as_version=4)
    assert all(not c.get("outputs") for c in nb.cells if c.cell_type == "code"), "commit the notebook without outputs"
    nbclient.NotebookClient(nb, timeout=120, kernel_name="python3", resources={"metadata": {"path": str(EXAMPLES)}}).execute()
    text = "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code" for o in c.outputs)
    assert "condition-3" in text and "surface sigma" in text
    images = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs if "image/png" in o.get("data", {})]
    assert len(images) == 3
