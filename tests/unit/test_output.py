"""Output safety (issue 6): a write failure such as a full disk stops the run with a clear
OutputError, and every file in the run directory is complete or absent."""
import errno
import json

import pytest

import flumesph.output as output
from flumesph import Case, OutputError, Simulation


def test_full_disk_stops_the_run_cleanly(tmp_path, monkeypatch):
    case = Case.preset("incline").with_overrides({"time.t_end": 0.01, "output.timeseries_interval": 0.0005, "output.snapshot_interval": 0.001, "output.checkpoint_interval": 0.0})
    out = tmp_path / "run"
    sim = Simulation(case, out=out)
    calls = {"n": 0}
    real_fsync = output.os.fsync

    def fsync(fd):
        calls["n"] += 1
        if calls["n"] > 12:
            raise OSError(errno.ENOSPC, "No space left on device")
        real_fsync(fd)

    monkeypatch.setattr(output.os, "fsync", fsync)
    with pytest.raises(OutputError, match="No space left on device"):
        sim.run()
    monkeypatch.setattr(output.os, "fsync", real_fsync)
    files = [p for p in out.rglob("*") if p.is_file()]
    assert files and not [p for p in files if p.name.endswith(".tmp")], "temporary files are removed"
    for p in files:
        data = p.read_bytes()
        if p.suffix == ".vtp":
            assert data.rstrip().endswith(b"</VTKFile>"), p
        elif p.suffix == ".json":
            json.loads(data)
        elif p.suffix in (".csv", ".toml", ".pvd"):
            assert data.endswith(b"\n"), p


def test_existing_run_directory_is_not_overwritten(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    (out / "keep.txt").write_text("mine")
    with pytest.raises(OutputError, match="already exists"):
        Simulation(Case.preset("incline"), out=out)
    assert (out / "keep.txt").read_text() == "mine"
