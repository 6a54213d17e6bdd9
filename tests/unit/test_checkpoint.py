"""Checkpoint and resume (issue 6): a run killed with SIGKILL at any moment, including in
the middle of writing a checkpoint, and resumed, ends bit-identical to the same run
uninterrupted: time series, profiles, snapshots and the summary (less wall times)."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from flumesph import Case, CheckpointError, Simulation
from flumesph.output import RunLock

from flumesph_cli import run_cli

SETS = [
    "numerics.dx=0.003", 'initial.velocity="column"', "numerics.threads=1", "time.t_end=0.04",
    "output.timeseries_interval=0.002", "output.snapshot_interval=0.01", "statistics.interval=0.004",
    "statistics.start=0.016", "output.checkpoint_interval=0",
]


def cli(*args, check=True):
    r = run_cli(*args)
    if check and r.returncode != 0:
        raise AssertionError(f"flumesph {' '.join(args)} → {r.returncode}\n{r.stderr}")
    return r


def run_args(out):
    args = ["run", "condition-1", "--out", str(out), "--no-progress"]
    for s in SETS:
        args += ["--set", s]
    return args


def wait_for_checkpoint(out: Path, proc, timeout=60.0):
    """Until the run has written a checkpoint (a kill before that leaves nothing to resume)."""
    end = time.time() + timeout
    while not list((out / "checkpoint").glob("checkpoint_*.npz")):
        assert proc.poll() is None, "the run ended before its first checkpoint"
        assert time.time() < end, "no checkpoint appeared"
        time.sleep(0.05)


def deterministic(out: Path) -> dict:
    """Every output of a run directory that must not depend on interruptions."""
    summary = json.loads((out / "summary.json").read_text())
    for k in ("wall_time_s", "particle_steps_per_s", "expected_wall_time_s", "expected_soonest_wall_time_s"):
        summary.pop(k)
    files = {p.relative_to(out).as_posix(): p.read_bytes() for p in sorted(out.rglob("*")) if p.is_file() and "checkpoint" not in p.parts and p.name != RunLock.NAME}
    files.pop("summary.json")
    return {"summary": summary, **files}


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    out = tmp_path_factory.mktemp("ref") / "run"
    cli(*run_args(out))
    return deterministic(out)


def test_kill_anywhere_then_resume_is_bit_identical(tmp_path, reference):
    out = tmp_path / "run"
    kills = 0
    proc = subprocess.Popen([sys.executable, "-m", "flumesph", *run_args(out)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    for delay in (0.5, 0.2, 0.35):  # SIGKILL at arbitrary moments of successive attempts
        wait_for_checkpoint(out, proc)
        time.sleep(delay)
        if proc.poll() is not None:
            break
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        kills += 1
        proc = subprocess.Popen([sys.executable, "-m", "flumesph", "run", str(out), "--resume", "--no-progress"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    assert proc.wait() == 0
    assert kills >= 1, "the run finished before the first kill: lengthen it"
    assert deterministic(out) == reference


def test_kill_during_a_checkpoint_write(tmp_path, reference):
    """SIGKILL between writing the temporary file and renaming it, at the third
    checkpoint: the half-written file is ignored and the previous checkpoint is used."""
    out = tmp_path / "run"
    code = (
        "import os, signal, sys\n"
        "import flumesph.checkpoint as ck\n"
        "n = [0]\n"
        "orig = ck.write_atomic\n"
        "def dying(path, data):\n"
        "    n[0] += 1\n"
        "    if n[0] == 3:\n"
        "        tmp = path.parent / ('.' + path.name + '.x.tmp')\n"
        "        tmp.write_bytes(data[: len(data) // 2])\n"
        "        os.kill(os.getpid(), signal.SIGKILL)\n"
        "    orig(path, data)\n"
        "ck.write_atomic = dying\n"
        "from flumesph.cli import main\n"
        f"sys.exit(main({run_args(out)!r}))\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True)
    assert r.returncode == -signal.SIGKILL
    assert list((out / "checkpoint").glob(".*.tmp")), "the kill should leave a partial file"
    cli("run", str(out), "--resume", "--no-progress")
    assert not list((out / "checkpoint").glob(".*.tmp"))
    assert deterministic(out) == reference


def test_ctrl_c_writes_a_checkpoint_and_says_how_to_resume(tmp_path, reference):
    out = tmp_path / "run"
    proc = subprocess.Popen([sys.executable, "-m", "flumesph", *run_args(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))  # as at a terminal (test_reliability)
    wait_for_checkpoint(out, proc)
    time.sleep(0.3)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate()
    assert proc.returncode == 130, err
    assert f"flumesph run {out} --resume" in err
    assert json.loads((out / "summary.json").read_text())["status"] == "interrupted"
    assert list((out / "checkpoint").glob("checkpoint_*.npz"))
    cli("run", str(out), "--resume", "--no-progress")
    assert deterministic(out) == reference


def test_resume_refuses_a_different_case_but_may_extend_the_run(tmp_path):
    out = tmp_path / "run"
    cli(*run_args(out))
    r = cli("run", str(out), "--resume", "--set", "numerics.cfl=0.2", check=False)
    assert r.returncode == 2 and "numerics.cfl" in r.stderr and "only time.t_end" in r.stderr
    cli("run", str(out), "--resume", "--no-progress", "--set", "time.t_end=0.05")
    assert json.loads((out / "summary.json").read_text())["t_end_s"] >= 0.05
    sim = Simulation.load(out)
    assert sim.time >= 0.05 and sim.case["time.t_end"] == 0.05


def test_a_finished_run_whose_snapshots_were_deleted_extends_and_indexes_what_is_there(tmp_path):
    import shutil

    out = tmp_path / "run"
    cli(*run_args(out))
    shutil.rmtree(out / "snapshots")  # a user making room
    cli("run", str(out), "--resume", "--no-progress", "--set", "time.t_end=0.06")
    assert json.loads((out / "summary.json").read_text())["status"] == "completed"
    written = sorted(p.name for p in (out / "snapshots").glob("*.vtp"))
    assert written
    pvd = (out / "snapshots" / "particles.pvd").read_text()
    assert sorted(pvd.count(n) for n in written) == [1] * len(written)
    assert pvd.count('file="') == len(written)  # only the files that exist


def test_load_errors_are_clear(tmp_path):
    with pytest.raises(CheckpointError, match="not a run directory"):
        Simulation.load(tmp_path)
    out = tmp_path / "run"
    sim = Simulation(Case.preset("incline").with_overrides({"time.t_end": 0.001}), out=out)
    sim.advance_to(0.0005)
    with pytest.raises(CheckpointError, match="no checkpoint"):
        Simulation.load(out)
    sim.checkpoint()
    good = sorted((out / "checkpoint").glob("*.npz"))
    good[-1].write_bytes(b"garbage")
    with pytest.raises(CheckpointError, match="no readable checkpoint"):
        Simulation.load(out)


def test_api_checkpoint_round_trip(tmp_path):
    case = Case.preset("incline").with_overrides({"time.t_end": 0.004, "output.timeseries_interval": 0.0005})
    a = Simulation(case, out=tmp_path / "a")
    a.advance_to(0.002)
    a.checkpoint()
    b = Simulation.load(tmp_path / "a")
    assert (b.time, b.steps) == (a.time, a.steps)
    a.advance_to(0.004)
    b.advance_to(0.004)
    pa, pb = a.particles(), b.particles()
    for k in ("x", "y", "u", "v", "rho", "p"):
        assert np.array_equal(pa[k], pb[k]), k


def test_a_resumed_run_takes_the_thread_count_and_pair_loop_asked_and_keeps_its_bits(tmp_path):
    case = Case.preset("incline").with_overrides({"time.t_end": 0.004, "numerics.threads": 1, "output.timeseries_interval": 0.0005})
    a = Simulation(case, out=tmp_path / "a")
    a.advance_to(0.002)
    a.checkpoint()
    a._lock.release()
    b = Simulation.load(tmp_path / "a", overrides={"numerics.threads": 2, "numerics.pair_loop": "portable"})
    assert (b._solver.threads, b.case["numerics.threads"]) == (2, 2)
    assert b.summary["pair_loop"] == "f64, blocks of 4 neighbours (portable)"
    ref = Simulation(case)
    ref.advance_to(0.004)
    b.advance_to(0.004)
    for k in ("x", "y", "u", "v", "rho", "p"):
        assert np.array_equal(b.particles()[k], ref.particles()[k]), k
