"""`flumesph sweep` (sweep.py; its report: test_sweep_report.py): the sweep file and its errors, the local
cluster end to end, a failing run beside finished ones, a resume after a killed sweep, and a
separately started scheduler and worker on loopback."""
import json
import os
import re
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
import xarray as xr

from flumesph import CaseError
from flumesph.resources import estimate
from flumesph.sweep import load_sweep, longest_first, plan_workers, run_name

from flumesph_cli import run_cli as cli

TINY = """
[set]
"domain.length" = 0.03
"domain.depth" = 0.012
"numerics.dx" = 0.002
"time.t_end" = {t_end}
"output.checkpoint_interval" = {checkpoint}
"statistics.start" = 0.0
"statistics.interval" = 0.01
"""


def sweep_file(tmp_path, body, t_end=0.04, checkpoint=600.0, base='base = "flume"\n', name="s.toml"):
    path = tmp_path / name
    path.write_text(base + TINY.format(t_end=t_end, checkpoint=checkpoint) + body)
    return path


# the sweep file -------------------------------------------------------------------------
def test_a_grid_is_every_combination_in_file_order(tmp_path):
    s = load_sweep(sweep_file(tmp_path, '[grid]\n"bed.drag_coefficient" = [0.7, 0.9]\nfluid.sound_speed = [15.0, 20.0, 25.0]\n'))
    assert s.parameters == ["bed.drag_coefficient", "fluid.sound_speed"]
    assert len(s.runs) == 6
    assert s.runs[1].name == "bed.drag_coefficient=0.7,fluid.sound_speed=20.0"
    assert s.runs[1].case()["fluid.sound_speed"] == 20.0 and s.runs[1].case()["numerics.dx"] == 0.002  # [set] under every run


def test_a_list_may_name_its_runs_and_give_each_its_base(tmp_path):
    body = '[[runs]]\nname = "coarse"\n"numerics.dx" = 0.003\n[[runs]]\nbase = "condition-2"\n'
    s = load_sweep(sweep_file(tmp_path, body))
    assert [r.name for r in s.runs] == ["coarse", "condition-2"]
    assert s.runs[1].case().name == "condition-2" and s.runs[0].case()["numerics.dx"] == 0.003
    assert s.parameters == ["numerics.dx", "base"]
    assert run_name({"base": str(tmp_path / "my case.toml"), "x.y": "a b"}) == "my_case,x.y=a_b"


@pytest.mark.parametrize(
    "body, message",
    [
        ('[grid]\n"bed.drag_coefficient" = [0.7, -1.0]\n', r"run bed.drag_coefficient=-1.0: bed.drag_coefficient \(-1.0\)"),
        ('[grid]\n"bed.drag_cofficient" = [0.7]\n', r'run bed.drag_cofficient=0.7: unknown case key "bed.drag_cofficient"; did you mean "bed.drag_coefficient"'),
        ('[grid]\n"numerics.dx" = []\n', r"\[grid\] numerics.dx \(\[\]\) must be a non-empty list"),
        ('[grid]\n"numerics.dx" = 0.002\n', r"must be a non-empty list of values"),
        ('[grid]\n"numerics.dx" = [0.002]\n[[runs]]\n"numerics.dx" = 0.003\n', "exactly one of"),
        ('', "exactly one of"),
        ('[[runs]]\nname = "a"\n[[runs]]\nname = "a"\n', "two runs are named a"),
        ('[[runs]]\nbase = "conditon-3"\n', r'run conditon-3: unknown preset "conditon-3"; did you mean "condition-3"'),
        ('[[runs]]\nbase = "missing.toml"\n', r"base case file .*missing.toml does not exist"),
    ],
)
def test_a_bad_sweep_file_names_the_run_and_the_field(tmp_path, body, message):
    with pytest.raises(CaseError, match=message):
        load_sweep(sweep_file(tmp_path, body))


def test_an_unknown_top_level_key_is_named(tmp_path):
    with pytest.raises(CaseError, match=r'unknown sweep key "grids"; a sweep file holds base, name, description, set, grid, runs'):
        load_sweep(sweep_file(tmp_path, '[grid]\n"numerics.dx" = [0.002]\n', base='base = "flume"\ngrids = 1\n'))


def test_the_cli_refuses_a_bad_sweep_before_anything_starts(tmp_path):
    r = cli("sweep", str(sweep_file(tmp_path, '[grid]\n"numerics.cfl" = [0.1, 2.0]\n')), "--out", str(tmp_path / "o"))
    assert r.returncode == 2
    assert r.stderr.startswith("error: ") and "run numerics.cfl=2.0: numerics.cfl" in r.stderr
    assert not (tmp_path / "o").exists()


def test_bad_arguments_get_one_clear_line_each(tmp_path):
    path = sweep_file(tmp_path, '[grid]\n"fluid.sound_speed" = [15.0]\n')
    (tmp_path / "afile").write_text("")
    port = _free_port()  # nothing listens there
    for args, message in [
        (["--out", str(tmp_path / "afile")], "is a file, not a directory"),
        (["--scheduler", f"tcp://127.0.0.1:{port}", "--out", str(tmp_path / "o1")], f"--scheduler tcp://127.0.0.1:{port}: cannot reach a Dask scheduler there"),
        (["--scheduler", f"tcp://127.0.0.1:{port}", "--workers", "2", "--out", str(tmp_path / "o2")], "--workers is for the local cluster"),
        (["--threads-per-run", "0", "--out", str(tmp_path / "o3")], r"--threads-per-run \(0\) must be at least 1"),
    ]:
        r = cli("sweep", str(path), "--no-progress", *args)
        lines = r.stderr.strip().splitlines()
        assert r.returncode == 2 and len(lines) == 1 and lines[0].startswith("error: ") and re.search(message, lines[0]), (args, r.stderr)
    threads = sweep_file(tmp_path, '[grid]\n"numerics.threads" = [1, 2]\n', name="t.toml")
    with pytest.raises(CaseError, match=r"run numerics.threads=1: numerics.threads is set by flumesph sweep --threads-per-run"):
        load_sweep(threads)


def test_workers_times_threads_may_not_oversubscribe_the_cores():
    assert plan_workers(None, 1, cores=2) == 2 and plan_workers(None, 2, cores=2) == 1
    with pytest.raises(CaseError, match=r"--workers 2 × --threads-per-run 2 = 4 threads would oversubscribe the 2 cores here; use at most 1 workers"):
        plan_workers(2, 2, cores=2)


# running --------------------------------------------------------------------------------
def wait_for_checkpoints(out, names, timeout=120.0):
    """Until each run directory out/NAME holds a checkpoint (AssertionError after `timeout`)."""
    def checkpointed():
        return all(any((out / n / "checkpoint").glob("checkpoint_*.npz")) for n in names)

    deadline = time.time() + timeout
    while time.time() < deadline and not checkpointed():
        time.sleep(0.2)
    assert checkpointed(), f"no checkpoint in each of {names} after {timeout} s"


def test_a_local_cluster_of_two_runs_four_cases_and_records_a_failing_one(tmp_path):
    body = '[[runs]]\n"bed.drag_coefficient" = 0.7\n[[runs]]\n"bed.drag_coefficient" = 0.9\n[[runs]]\n"fluid.sound_speed" = 20.0\n[[runs]]\nname = "blows-up"\n"numerics.dt_min" = 0.5\n'
    out = tmp_path / "out"
    r = cli("sweep", str(sweep_file(tmp_path, body)), "--workers", "2", "--out", str(out), "--no-progress")
    assert r.returncode == 3, r.stderr  # one run did not complete
    assert "2 workers" in r.stderr and "blows-up: unstable: instability at t = " in r.stderr
    df = pd.read_csv(out / "sweep.csv", index_col="run")
    assert list(df.index) == ["bed.drag_coefficient=0.7", "bed.drag_coefficient=0.9", "fluid.sound_speed=20.0", "blows-up"]
    assert list(df["status"]) == ["completed"] * 3 + ["unstable"]
    assert df.loc["blows-up", "error"].startswith("instability at t = ")
    assert df.loc["bed.drag_coefficient=0.7", "bed.drag_coefficient"] == 0.7 and df.loc["fluid.sound_speed=20.0", "bed.drag_coefficient"] == 0.8
    for name in df.index[:3]:  # each an ordinary run directory, its numbers in the row
        summary = json.loads((out / name / "summary.json").read_text())
        assert (df.loc[name, "steps"], df.loc[name, "t_end_s"]) == (summary["steps"], pytest.approx(summary["t_end_s"], rel=1e-15))
        assert (out / name / "report" / "index.html").exists()
    ds = xr.open_dataset(out / "sweep.nc")
    assert ds.sizes["run"] == 4 and ds["depth_averaged_velocity_ms"].attrs["units"] == "m/s" and ds["wall_time_s"].attrs["units"] == "s"
    page = (out / "report" / "index.html").read_text()
    assert '<a href="../bed.drag_coefficient=0.7/report/index.html">' in page and "unstable" in page
    assert (out / "report" / "profiles.png").exists() and (out / "report" / "against_0.png").exists()
    assert "Any number against any parameter" in page and '"run": ["bed.drag_coefficient=0.7"' in page
    # the same sweep again: the three finished runs are skipped, the failing one fails again
    again = cli("sweep", str(tmp_path / "s.toml"), "--workers", "1", "--out", str(out), "--no-progress", "--no-report")
    assert again.returncode == 3
    df2 = pd.read_csv(out / "sweep.csv", index_col="run")
    assert list(df2["skipped"]) == [True, True, True, False]
    assert (df2["steps"].iloc[:3] == df["steps"].iloc[:3]).all()


def start_two_runs(tmp_path, **popen):
    """A sweep of two 1-s tiny runs on 2 workers, checkpointing every 0.3 s of wall time, once
    both have a checkpoint: (process, sweep file, DIR, run names)."""
    path = sweep_file(tmp_path, '[grid]\n"bed.drag_coefficient" = [0.7, 0.9]\n', t_end=1.0, checkpoint=0.3)
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "flumesph", "sweep", str(path), "--workers", "2", "--out", str(out), "--no-progress", "--no-report"], **popen)
    names = ["bed.drag_coefficient=0.7", "bed.drag_coefficient=0.9"]
    wait_for_checkpoints(out, names)
    return proc, path, out, names


def test_a_killed_sweep_resumes_its_runs_from_their_checkpoints(tmp_path):
    proc, path, out, names = start_two_runs(tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    os.killpg(proc.pid, signal.SIGKILL)  # the client, its cluster and the workers at once
    proc.wait()
    assert not (out / names[0] / "summary.json").exists() or json.loads((out / names[0] / "summary.json").read_text())["status"] != "completed"
    r = cli("sweep", str(path), "--workers", "2", "--out", str(out), "--no-progress", "--no-report")
    assert r.returncode == 0, r.stderr
    df = pd.read_csv(out / "sweep.csv", index_col="run")
    assert list(df["status"]) == ["completed"] * 2 and list(df["resumed"]) == [True, True]
    assert (df["t_end_s"] >= 1.0).all()


def test_a_killed_worker_costs_its_run_only_the_steps_since_its_checkpoint(tmp_path):
    import psutil

    proc, _, out, _ = start_two_runs(tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    workers = [c for c in psutil.Process(proc.pid).children() if "spawn_main" in " ".join(c.cmdline())]
    assert len(workers) == 2
    workers[0].kill()  # the scheduler gives its run to a worker again, which resumes it
    stdout, stderr = proc.communicate(timeout=300)
    assert proc.returncode == 0, stderr
    df = pd.read_csv(out / "sweep.csv", index_col="run")
    assert list(df["status"]) == ["completed"] * 2 and df["resumed"].sum() == 1 and (df["t_end_s"] >= 1.0).all()


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_sweep_on_a_separately_started_scheduler_and_worker(tmp_path):
    port = _free_port()
    scheduler = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    worker = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", f"tcp://127.0.0.1:{port}", "--nthreads", "1", "--nworkers", "1", "--no-dashboard"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        out = tmp_path / "out"
        r = cli("sweep", str(sweep_file(tmp_path, '[grid]\n"fluid.sound_speed" = [15.0, 20.0]\n')), "--scheduler", f"tcp://127.0.0.1:{port}", "--out", str(out), "--no-progress", "--no-report")
        assert r.returncode == 0, r.stderr
        assert f"the scheduler at tcp://127.0.0.1:{port}" in r.stderr
        df = pd.read_csv(out / "sweep.csv", index_col="run")
        assert list(df["status"]) == ["completed", "completed"]
    finally:
        for p in (worker, scheduler):
            p.terminate()
            p.wait(timeout=30)


def test_the_shipped_sweep_files_load():
    files = sorted((Path(__file__).resolve().parents[2] / "examples" / "sweeps").glob("*.toml"))
    runs = {f.stem: len(load_sweep(f).runs) for f in files}
    assert runs == {"fig01_smagorinsky_cs": 5, "fig02_best_cs": 40, "fig07_initial_velocity": 4, "fig12_resolution": 4, "fig13_smagorinsky": 4, "table1": 8, "table1_converged": 8, "table1_quick": 8}


def test_the_longest_runs_start_first(tmp_path):
    plan = load_sweep(Path(__file__).resolve().parents[2] / "examples" / "sweeps" / "table1.toml")
    work = {r.name: estimate(r.case(1)).wall_s for r in plan.runs}
    order = [r.name for r in longest_first(plan.runs, work)]
    assert order[0] == "condition-8" and order[-1] == "condition-1"  # the deepest flume first, the shallowest last
    assert [work[n] for n in order] == sorted(work.values(), reverse=True)
    same = longest_first(plan.runs, {r.name: 1.0 for r in plan.runs})
    assert [r.name for r in same] == [r.name for r in plan.runs]  # ties keep the file's order
