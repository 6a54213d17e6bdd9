"""`flumesph report DIR --measured FILE.csv` (measured.py): a profile of known MSEP, heights
above the datum, points outside the run's profile, and the file's errors."""
import json
import re

import numpy as np
import pandas as pd
import pytest

from flumesph import Case

from flumesph_cli import run_cli as cli

SETS = ["--set", "domain.length=0.03", "--set", "numerics.dx=0.003", "--set", "time.t_end=0.06", "--set", "statistics.start=0.0", "--set", "statistics.interval=0.01"]


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("measured") / "c1"
    r = cli("run", "condition-1", "--out", str(out), "--no-progress", *SETS)
    assert r.returncode == 0, r.stderr
    return out


def test_a_profile_of_known_msep(run_dir, tmp_path):
    profiles = pd.read_csv(run_dir / "profiles.csv")
    datum = Case.from_toml(run_dir / "case.toml").datum
    assert datum == pytest.approx(0.006)  # h_d 10 mm − 4 mm: the heights below are above it
    rows = profiles[(profiles["y_m"] > datum) & np.isfinite(profiles["u_ms"])].iloc[::3]
    # "measured" = the run's u at its own grid heights, 10 % lower: every point's relative
    # error is 1/0.9 − 1, so MSEP = 100 (1/9)² = 1.2346 %
    measured = pd.DataFrame({"y_m": rows["y_m"] - datum, "u_ms": 0.9 * rows["u_ms"], "tau_pa": rows["tau_pa"]})
    extra = pd.DataFrame({"y_m": [0.5], "u_ms": [0.3], "tau_pa": [np.nan]})  # far above the surface
    path = tmp_path / "lab.csv"
    path.write_text("# a lab profile\n" + pd.concat([measured, extra]).to_csv(index=False))
    r = cli("report", str(run_dir), "--measured", str(path))
    assert r.returncode == 0, r.stderr
    numbers = json.loads((run_dir / "report" / "measured.json").read_text())
    assert numbers["velocity_msep_pct"] == pytest.approx(100 / 81, rel=1e-9)
    assert (numbers["points"], numbers["points_outside"]) == (len(measured), 1)
    page = (run_dir / "report" / "index.html").read_text()
    assert "MSEP against the measured profile lab.csv" in page and "measured_profile.png" in page


@pytest.mark.parametrize(
    "text, message",
    [
        ("y_m,velocity\n0.01,0.2\n", "the header lacks u_ms"),
        ("y_m,u_ms,colour\n0.01,0.2,red\n", "unknown column colour"),
        ("y_m,u_ms\n0.01,0.2\n0.02,fast\n", r"data line 2: u_ms \('fast'\) is not a number"),
        ("y_m,u_ms\n0.01,0.2\n", "at least 2 heights"),
        ("y_m,u_ms\n0.01,0.2\n0.01,0.3\n", "y_m repeats a height"),
    ],
)
def test_a_malformed_measured_file_gets_a_clear_error(run_dir, tmp_path, text, message):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    r = cli("report", str(run_dir), "--measured", str(path))
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and re.search(message, lines[0]), r.stderr


def test_report_compare_draws_and_measures_another_run(run_dir, tmp_path):
    from flumesph.validation import run_agreement

    other = tmp_path / "c1-slower"
    r = cli("run", "condition-1", "--out", str(other), "--no-progress", *SETS, "--set", "bed.drag_coefficient=1.2")
    assert r.returncode == 0, r.stderr
    r = cli("report", str(run_dir), "--compare", str(other))
    assert r.returncode == 0, r.stderr
    got = json.loads((run_dir / "report" / "compare.json").read_text())
    want = run_agreement(other, run_dir)
    assert {k: got[k] for k in want} == want and got["u_mean_diff_pct"] != 0.0
    assert "u profile against c1-slower" in (run_dir / "report" / "index.html").read_text()
    # against itself: no difference
    cli("report", str(run_dir), "--compare", str(run_dir))
    same = json.loads((run_dir / "report" / "compare.json").read_text())
    assert (same["u_mean_diff_pct"], same["u_profile_rms_pct"], same["tau_profile_rms_pct"]) == (0.0, 0.0, 0.0)
