"""The `flumesph` command in a subprocess, for the tests that go through the CLI."""
import subprocess
import sys


def run_cli(*args, timeout=300, **kw):
    """`python -m flumesph ARGS` with its output captured as text (a CompletedProcess);
    keyword arguments (cwd, env, …) go to subprocess.run."""
    return subprocess.run([sys.executable, "-m", "flumesph", *args], capture_output=True, text=True, timeout=timeout, **kw)


def stderr_lines(r):
    return [l for l in r.stderr.splitlines() if l.strip()]


def one_error_line(r):
    """The one `error: …` line a refused command prints, with exit status 2 and no traceback."""
    lines = stderr_lines(r)
    assert r.returncode == 2, r.stderr
    assert len(lines) == 1 and lines[0].startswith("error: "), r.stderr
    assert "Traceback" not in r.stderr
    return lines[0]
