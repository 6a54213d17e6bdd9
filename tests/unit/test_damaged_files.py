"""Damaged run directories (issue 34): a checkpoint, stats.nc, surface.nc, summary.json,
profiles.csv, timeseries.csv or case.toml truncated at several lengths, overwritten with
random bytes, or emptied. `--resume` falls back to the newest checkpoint that reads whole
and says which it skipped; `report`, `report --compare` and the sweep report name the
damaged file on one `error:` line (exit 2, no traceback) or leave the run out and say so;
and nothing a run wrote is changed by a failed resume or report."""
import hashlib
import io
import json
import shutil
from contextlib import redirect_stderr
from pathlib import Path

import numpy as np
import pytest

from flumesph import Case, Simulation
from flumesph.cli import main
from flumesph.output import RunLock

from flumesph_cli import one_error_line, run_cli, stderr_lines

# Each way of damaging a file, as (name, function of the file's bytes). A text file cut at a
# line boundary is indistinguishable from a shorter whole file, so cuts are moved one byte
# off a newline.
def _cut(frac):
    def cut(data: bytes) -> bytes:
        n = max(1, int(len(data) * frac))
        while n > 1 and data[n - 1:n] == b"\n":
            n -= 1
        return data[:n]
    return cut


def _random(data: bytes) -> bytes:
    out = np.random.default_rng(7).integers(0, 256, len(data), dtype=np.uint8).tobytes()
    return out if out[-1:] != b"\n" else out[:-1] + b"x"


DAMAGES = {
    "cut-to-a-tenth": _cut(0.1),
    "cut-in-half": _cut(0.5),
    "cut-near-the-end": lambda d: _cut(1.0)(d[:-2]),
    "random-bytes": _random,
    "zero-length": lambda d: b"",
}

RUN_FILES = ("stats.nc", "surface.nc", "summary.json", "profiles.csv", "timeseries.csv", "case.toml")


def tiny_condition() -> Case:
    """Condition 1 cut to ~200 particles, with every output the report reads."""
    return Case.preset("condition-1").with_overrides({
        "numerics.dx": 0.003, "domain.length": 0.03, "numerics.threads": 1, "time.t_end": 0.03,
        "statistics.start": 0.0, "statistics.interval": 0.002, "surface.interval": 0.002,
        "output.timeseries_interval": 0.002, "output.snapshot_interval": 0.03, "output.checkpoint_interval": 1e6,
    })


@pytest.fixture(scope="module")
def finished_run(tmp_path_factory):
    """A finished run with two checkpoints (half-way and final)."""
    out = tmp_path_factory.mktemp("damaged") / "run"
    sim = Simulation(tiny_condition(), out=out)
    sim.advance_to(0.015)
    sim.checkpoint()
    sim.run(progress=False)
    checkpoints = sorted((out / "checkpoint").glob("checkpoint_*.npz"))
    assert len(checkpoints) == 2
    for name in RUN_FILES:
        assert (out / name).exists(), name
    return out


def copy_run(src: Path, dst: Path) -> Path:
    shutil.copytree(src, dst)
    return dst


def digests(run: Path) -> dict[str, str]:
    """Every file the run wrote (the report's own folder left out), by content."""
    return {p.relative_to(run).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(run.rglob("*")) if p.is_file() and "report" not in p.relative_to(run).parts and p.name != RunLock.NAME}


def cli_in_process(*args) -> tuple[int, list[str]]:
    """`flumesph ARGS` through cli.main in this process: exit status and stderr lines. An
    exception the CLI does not turn into a message escapes, and fails the test."""
    err = io.StringIO()
    with redirect_stderr(err):
        code = main(list(args))
    return code, [l for l in err.getvalue().splitlines() if l.strip()]


@pytest.mark.parametrize("damage", sorted(DAMAGES))
def test_resume_skips_a_damaged_newest_checkpoint_for_the_older_one(finished_run, tmp_path, damage):
    run = copy_run(finished_run, tmp_path / "run")
    older, newest = sorted((run / "checkpoint").glob("checkpoint_*.npz"))
    newest.write_bytes(DAMAGES[damage](newest.read_bytes()))
    r = run_cli("run", str(run), "--resume", "--no-progress")
    assert r.returncode == 0, r.stderr
    assert "Traceback" not in r.stderr
    warnings = [l for l in stderr_lines(r) if l.startswith("warning: ")]
    assert len(warnings) == 1 and newest.name in warnings[0] and older.name in warnings[0], r.stderr
    # the damaged file is kept aside, out of the rotation; the run finished again from 0.015 s
    assert (run / "checkpoint" / (newest.name + ".damaged")).exists()
    summary = json.loads((run / "summary.json").read_text())
    assert summary["t_end_s"] == pytest.approx(0.03, abs=1e-3)


def test_a_checkpoint_that_unzips_but_was_altered_fails_its_checksum(finished_run, tmp_path):
    # An array of the archive rewritten with a valid zip member: the zip's own CRC is right,
    # only the checksum knows.
    run = copy_run(finished_run, tmp_path / "run")
    older, newest = sorted((run / "checkpoint").glob("checkpoint_*.npz"))
    with np.load(newest) as z:
        arrays = {k: z[k] for k in z.files}
    arrays["stat_n"] = arrays["stat_n"] + 1
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    newest.write_bytes(buf.getvalue())
    sim = Simulation.load(run)
    assert len(sim.resume_warnings) == 1 and "checksum" in sim.resume_warnings[0]
    sim._lock.release()


@pytest.mark.parametrize("damage", ["cut-in-half", "random-bytes", "zero-length"])
def test_resume_with_every_checkpoint_damaged_says_so_and_changes_nothing(finished_run, tmp_path, damage):
    run = copy_run(finished_run, tmp_path / "run")
    for f in (run / "checkpoint").glob("checkpoint_*.npz"):
        f.write_bytes(DAMAGES[damage](f.read_bytes()))
    before = digests(run)
    line = one_error_line(run_cli("run", str(run), "--resume", "--no-progress"))
    assert "no readable checkpoint" in line
    assert digests(run) == before


@pytest.mark.parametrize("damage", sorted(DAMAGES))
@pytest.mark.parametrize("name", RUN_FILES)
def test_report_on_a_damaged_file_names_it_on_one_line(finished_run, tmp_path, name, damage):
    run = copy_run(finished_run, tmp_path / "run")
    path = run / name
    path.write_bytes(DAMAGES[damage](path.read_bytes()))
    before = digests(run)
    code, lines = cli_in_process("report", str(run))
    assert code == 2 and len(lines) == 1 and lines[0].startswith("error: "), lines
    assert name in lines[0] and "cannot be read" in lines[0], lines
    assert digests(run) == before


def test_report_through_the_command_line_and_compare_name_the_damaged_file(finished_run, tmp_path):
    run = copy_run(finished_run, tmp_path / "run")
    other = copy_run(finished_run, tmp_path / "other")
    (other / "profiles.csv").write_bytes(_cut(0.5)((other / "profiles.csv").read_bytes()))
    assert run_cli("report", str(run)).returncode == 0
    line = one_error_line(run_cli("report", str(run), "--compare", str(other)))
    assert str(other / "profiles.csv") in line
    (run / "stats.nc").write_bytes(b"")
    line = one_error_line(run_cli("report", str(run)))
    assert "stats.nc" in line and "empty" in line


def test_the_sweep_report_leaves_out_a_damaged_run_and_says_so(tmp_path):
    body = '''base = "condition-1"
[set]
"domain.length" = 0.03
"numerics.dx" = 0.003
"time.t_end" = 0.02
"statistics.start" = 0.0
"statistics.interval" = 0.005
[grid]
"bed.drag_coefficient" = [0.7, 0.9]
'''
    (tmp_path / "s.toml").write_text(body)
    out = tmp_path / "out"
    r = run_cli("sweep", str(tmp_path / "s.toml"), "--out", str(out), "--no-progress")
    assert r.returncode == 0, r.stderr
    runs = sorted(p for p in out.iterdir() if (p / "summary.json").exists())
    assert len(runs) == 2
    damaged = runs[0] / "stats.nc"
    damaged.write_bytes(_random(damaged.read_bytes()))
    code, lines = cli_in_process("report", str(out))
    assert code == 0, lines
    page = (out / "report" / "index.html").read_text()
    assert "Left out of this report" in page and "stats.nc" in page
    assert (runs[1] / "report" / "index.html").exists()


@pytest.mark.parametrize("name", ["stats.nc", "surface.nc", "profiles.csv", "timeseries.csv"])
def test_a_report_without_one_of_its_files_says_so_at_the_top(finished_run, tmp_path, name):
    run = copy_run(finished_run, tmp_path / "run")
    (run / name).unlink()
    code, lines = cli_in_process("report", str(run))
    assert code == 0 and not [l for l in lines if l.startswith("error")], lines
    page = (run / "report" / "index.html").read_text()
    top = page[page.index("<body"):page.index('<ul class="headline">')]
    assert f"Not in {run}: {name}." in top


@pytest.mark.parametrize("damage", ["cut-in-half", "random-bytes", "zero-length"])
def test_report_on_a_damaged_last_snapshot_names_it(finished_run, tmp_path, damage):
    run = copy_run(finished_run, tmp_path / "run")
    last = sorted((run / "snapshots").glob("particles_*.vtp"))[-1]
    last.write_bytes(DAMAGES[damage](last.read_bytes()))
    code, lines = cli_in_process("report", str(run))
    assert code == 2 and len(lines) == 1 and last.name in lines[0] and "cannot be read" in lines[0], lines
