"""Bad input of any kind gives one clear line and exit 2; one run per directory; each
message once (a case too big for the machine: test_resources.py)."""
import json
import os
import signal
import subprocess
import sys
import time

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from flumesph import Case, CaseError, Simulation
from flumesph.errors import OutputError
from flumesph.output import RunLock

from flumesph_cli import one_error_line, run_cli as cli, stderr_lines

TINY = ["--set", "domain.length=0.03", "--set", "domain.depth=0.012", "--set", "numerics.dx=0.002"]


# any bytes in --------------------------------------------------------------------------
@pytest.mark.parametrize(
    "raw,first_line",
    [
        (b"\xff\xfe[\x00d\x00", "is UTF-16 text (it starts with a UTF-16 byte-order mark); save the case file as UTF-8"),
        (b"\x80\x81 = 1\n", "is not UTF-8 text (byte 0 is 0x80); a TOML case file must be UTF-8"),
        (b"name = 'a'\n\x00\x01\x02", "holds a NUL byte (byte 11), so it is a binary file, not a TOML case file"),
        (b"domain = 5\n", "domain (5) is a section, not a value: must be a table [domain] of fields such as kind, length"),
        (b"[[numerics]]\ndx = 0.002\n", "numerics ([{'dx': 0.002}]) is a section, not a value"),
        (b"[numerics.dx]\nvalue = 0.002\n", "numerics.dx ({'value': 0.002}) is a table, not a value: must be a number in (0, 1]"),
        (b"[numerics]\ndx = 1" + b"0" * 400 + b"\n", "is not finite: must be a number in (0, 1]"),
        (b"name = " + b"[" * 5000 + b"]" * 5000 + b"\n", "arrays or tables nested too deeply for a case file"),
        (b"# " + b"x" * (1 << 20) + b"\n", "is too large for a case file (at most 1048576 bytes)"),
        (b"\xef\xbb\xbf[numerics]\ndx = -1\n", "numerics.dx (-1.0 m) is out of range"),  # a UTF-8 BOM is fine
    ],
)
def test_any_case_file_gives_one_clear_line_and_status_2(tmp_path, raw, first_line):
    path = tmp_path / "case.toml"
    path.write_bytes(raw)
    assert first_line in one_error_line(cli("run", str(path), "--out", str(tmp_path / "out")))
    with pytest.raises(CaseError, match="."):
        Case.from_toml(path)
    assert not (tmp_path / "out").exists()


def test_set_values_of_any_shape_give_one_clear_line(tmp_path):
    out = ["--out", str(tmp_path / "x")]
    line = one_error_line(cli("run", "flume", "--set", "numerics.dx=" + "[" * 3000, *out))
    assert line.startswith('error: numerics.dx ("[[[[') and line.endswith("is not a number: must be a number in (0, 1]")
    assert one_error_line(cli("run", "flume", "--set", "domain=5", *out)) == (
        "error: domain (5) is a section, not a value: must be a table [domain] of fields such as kind, length"
    )
    assert "domain.depth (-1.0 m) is out of range" in one_error_line(cli("run", "flume", "--set", "domain={depth=-1}", *out))


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(raw=st.binary(max_size=300))
def test_random_bytes_give_a_case_or_a_case_error(tmp_path, raw):
    path = tmp_path / "fuzz.toml"
    path.write_bytes(raw)
    try:
        Case.from_toml(path)
    except CaseError as e:
        assert str(e)


@settings(max_examples=300, deadline=None)
@given(text=st.text(max_size=200))
def test_random_utf8_text_gives_a_case_or_a_case_error(text):
    try:
        Case.from_toml_string(text)
    except CaseError as e:
        assert str(e)


# one run per directory ----------------------------------------------------------------
def test_a_second_run_on_a_busy_directory_is_refused_and_a_killed_runs_lock_blocks_nothing(tmp_path):
    out = tmp_path / "run"
    args = ["run", "flume", "--out", str(out), "--no-progress", *TINY, "--set", "time.t_end=100", "--set", "output.checkpoint_interval=0.2"]
    proc = subprocess.Popen([sys.executable, "-m", "flumesph", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        end = time.time() + 60
        while not list((out / "checkpoint").glob("checkpoint_*.npz")):
            assert proc.poll() is None and time.time() < end, "no checkpoint appeared"
            time.sleep(0.05)
        expected = f"error: run directory {out} is in use by another run (pid {proc.pid} on "
        for second in (cli(*args, "--force"), cli("run", str(out), "--resume", "--no-progress")):
            line = one_error_line(second)
            assert line.startswith(expected) and line.endswith("wait for it to end or stop it, or choose another --out"), line
        with pytest.raises(OutputError, match="in use by another run"):
            Simulation.load(out)
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.communicate()
    assert (out / RunLock.NAME).exists()  # left behind by the killed run
    r = cli("run", str(out), "--resume", "--no-progress", "--set", "time.t_end=0.002")
    assert r.returncode == 0, r.stderr


def test_the_lock_keeps_other_processes_out_while_a_simulation_lives_and_is_shared_within_one(tmp_path, tiny_flume):
    out = tmp_path / "run"
    sim = Simulation(tiny_flume, out=out)
    assert "in use by another run (pid %d " % os.getpid() in one_error_line(cli("run", str(out), "--resume", "--no-progress"))
    sim.advance_to(0.001)
    sim.checkpoint()
    with Simulation.load(out) as again:  # this process may load a run it holds
        assert again.time == sim.time
    assert "in use by another run" in one_error_line(cli("run", str(out), "--resume", "--no-progress"))  # still held by sim
    sim.run()  # a finished run lets go of its directory
    r = cli("run", str(out), "--resume", "--no-progress", "--set", f"time.t_end={2 * tiny_flume['time.t_end']}")
    assert r.returncode == 0, r.stderr


# output paths ---------------------------------------------------------------------------
def test_out_naming_a_file_or_a_path_under_a_file_is_refused(tmp_path):
    f = tmp_path / "notes.txt"
    f.write_text("mine")
    for force in ([], ["--force"]):
        assert one_error_line(cli("run", "poiseuille", "--out", str(f), *force)) == (
            f"error: --out {f} is an existing file, not a directory; choose a directory for the run"
        )
    assert f.read_text() == "mine"  # --force does not delete a user's file
    assert one_error_line(cli("run", "poiseuille", "--out", str(f / "run"))) == (
        f"error: --out {f / 'run'} lies under {f}, which is a file, not a directory"
    )
    with pytest.raises(OutputError, match="is an existing file"):
        Simulation(Case.preset("poiseuille"), out=f, force=True)




# every message once -------------------------------------------------------------------
def test_the_instability_message_and_its_hint_come_once_each(tmp_path):
    r = cli("run", "poiseuille", "--out", str(tmp_path / "r"), "--no-progress", "--set", "numerics.dt_min=0.5")
    assert r.returncode == 3, r.stderr
    lines = stderr_lines(r)
    assert lines[0].startswith("poiseuille: 400 fluid + 240 wall particles")
    assert lines[1].startswith("error: instability at t = ") and "particle" in lines[1] and "dt_min" not in lines[1]
    assert lines[2] == "hint: the time step fell below numerics.dt_min = 5e-1 s; lower numerics.cfl or raise fluid.sound_speed"
    assert len(lines) == 3
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert summary["status"] == "unstable" and summary["error"].startswith("instability at t = ")


def test_a_run_stopped_by_another_error_says_failed_and_why(tmp_path):
    case = Case.preset("flume").with_overrides({"domain.length": 0.03, "domain.depth": 0.012, "numerics.dx": 0.002, "time.t_end": 0.05})
    sim = Simulation(case, out=tmp_path / "r")

    def full_disk():
        raise OSError(28, "No space left on device")

    sim._snapshot = full_disk  # the first snapshot falls due at t = 0
    with pytest.raises(OSError):
        sim.run()
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert (summary["status"], summary["error"]) == ("failed", "OSError: [Errno 28] No space left on device")
    ok = Simulation(case, out=tmp_path / "ok")
    assert ok.run()["error"] is None


def test_a_bad_case_and_an_interrupted_run_say_each_thing_once(tmp_path):
    assert len(stderr_lines(cli("run", "flume", "--set", "numerics.cfl=2", "--out", str(tmp_path / "b")))) == 1
    out = tmp_path / "r"
    # SIGINT at its default in the child, as at a terminal: a suite started in the background of
    # a non-interactive shell (`make test &`) hands down SIGINT ignored, and the Ctrl-C would be lost
    proc = subprocess.Popen(
        [sys.executable, "-m", "flumesph", "run", "flume", "--out", str(out), "--no-progress", *TINY, "--set", "time.t_end=100"],
        stderr=subprocess.PIPE, text=True, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    first = proc.stderr.readline()
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    lines = [first.strip()] + [l for l in proc.communicate()[1].splitlines() if l.strip()]
    assert proc.returncode == 130
    assert lines[0].startswith("flume: ") and lines[1].startswith("interrupted at t = ") and lines[1].endswith(f"outputs and a checkpoint are in {out}")
    assert lines[2] == f"continue with: flumesph run {out} --resume"
    assert len(lines) == 3, lines
