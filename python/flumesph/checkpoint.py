"""Checkpoint files of a run: DIR/checkpoint/checkpoint_<steps>.npz.

One NumPy .npz archive (no pickle) per checkpoint, holding
- `core`: the solver's complete state as bytes (`_core.Solver.save_state`, see
  crates/flumesph-core/src/checkpoint.rs);
- `meta`: JSON of the Python-side state: output schedule, time-series rows, snapshot list,
  wall time, statistics time series (JSON keeps ints as ints and floats bit-exact);
- `stat_*`: the statistics accumulator arrays.
- `checksum`: SHA-256 (hex) of every other array's name, dtype, shape and bytes, so a file
  damaged where the zip format does not look (or that unzips whole but was altered) is
  caught too.
Written to a temporary file, flushed, fsynced and renamed (output.write_atomic), so a
checkpoint is complete or absent even under SIGKILL; the last two are kept, and reading
falls back to the older one if the newer cannot be read (a truncated copy, a full disk),
naming the one it skipped and keeping it as `checkpoint_<steps>.npz.damaged`.
"""
from __future__ import annotations

import hashlib
import io
import json
import zipfile
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from .errors import CheckpointError
from .output import write_atomic



class Checkpointable(Protocol):
    """What a checkpoint reads and restores (`simulation.Simulation` is one): the steps
    taken, the case's name, and the whole state as a dict. A protocol, so that the
    checkpoint format sits below the run loop that uses it."""

    @property
    def steps(self) -> int: ...

    @property
    def case(self) -> Any: ...

    def state_dict(self) -> dict[str, Any]: ...

    def load_state_dict(self, state: dict[str, Any]) -> None: ...

FORMAT = 1


def write_checkpoint(sim: Checkpointable, directory: Path, keep: int = 2) -> Path:
    state = sim.state_dict()
    stats, gauges = state["statistics"], state["gauges"]
    meta = {
        "format": FORMAT,
        "case": sim.case.name,
        "steps": state["steps"],
        "next": state["next"],
        "wall_time_s": state["wall_time_s"],
        "timeseries": state["timeseries"]["rows"],
        "snapshots": state["snapshots"],
        "gauges_t": None if gauges is None else gauges["t"],
        "still_sigma": state["still_sigma"],
        "statistics": None if stats is None else {k: stats[k] for k in ("t", "u_da", "surface", "samples", "start")},
    }
    arrays = {"core": np.frombuffer(state["core"], dtype=np.uint8), "meta": np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8)}
    if gauges is not None:
        arrays["gauges_elevation"] = gauges["elevation"]
    if stats is not None:
        arrays["stat_n"] = stats["n"]
        for k, v in stats["sums"].items():
            arrays[f"stat_{k}"] = v
    arrays["checksum"] = np.frombuffer(_checksum(arrays).encode(), dtype=np.uint8)
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    path = directory / f"checkpoint_{sim.steps:012d}.npz"
    directory.mkdir(parents=True, exist_ok=True)
    write_atomic(path, buf.getvalue())
    for old in sorted(directory.glob("checkpoint_*.npz"))[:-keep]:
        old.unlink(missing_ok=True)
    return path


def _checksum(arrays: dict[str, np.ndarray]) -> str:
    h = hashlib.sha256()
    for name in sorted(arrays):
        if name == "checksum":
            continue
        a = np.ascontiguousarray(arrays[name])
        h.update(f"{name}|{a.dtype.str}|{a.shape}|".encode())
        h.update(a.tobytes())
    return h.hexdigest()


def _read(path: Path) -> dict:
    """The state dict (as `Simulation.state_dict`) held by one checkpoint file."""
    if path.stat().st_size == 0:
        raise CheckpointError("an empty file (zero length)")
    with np.load(path, allow_pickle=False) as archive:
        # every member read whole here: the zip's CRC-32 of each is checked on the way
        z = {k: archive[k] for k in archive.files}
    if "checksum" in z:  # checkpoints before the checksum have none
        if z["checksum"].tobytes().decode("ascii", "replace") != _checksum(z):
            raise CheckpointError("its checksum does not match its contents: the file was altered or damaged")
    for key in ("core", "meta"):
        if key not in z:
            raise CheckpointError(f"no '{key}' record: not a flumesph checkpoint")
    meta = json.loads(z["meta"].tobytes().decode())
    if meta.get("format") != FORMAT:
        raise CheckpointError(f"{path}: checkpoint format {meta.get('format')} is not {FORMAT}")
    sums = {k[5:]: z[k].copy() for k in z if k.startswith("stat_") and k != "stat_n"}
    stats = None
    if meta["statistics"] is not None and "stat_n" in z:
        stats = {**meta["statistics"], "n": z["stat_n"].copy(), "sums": sums}
    gauges = None
    if meta.get("gauges_t") is not None and "gauges_elevation" in z:
        gauges = {"t": meta["gauges_t"], "elevation": z["gauges_elevation"].copy()}
    return {
        "core": z["core"].tobytes(),
        "steps": meta["steps"],
        "next": meta["next"],
        "wall_time_s": meta["wall_time_s"],
        "snapshots": meta["snapshots"],
        "still_sigma": meta.get("still_sigma"),
        "timeseries": {"rows": meta["timeseries"]},
        "statistics": stats,
        "gauges": gauges,
    }


def _restore(sim: Checkpointable, path: Path) -> None:
    sim.load_state_dict(_read(path))


def read_latest(sim: Checkpointable, directory: Path) -> tuple[Path, list[str]]:
    """Restores `sim` from the newest readable checkpoint in `directory`; returns its path
    and one warning for each newer checkpoint it skipped (kept as `<name>.damaged`). A
    CheckpointError if none reads; then no file is moved."""
    for stale in directory.glob(".checkpoint_*.tmp"):  # left by a kill during a write
        stale.unlink(missing_ok=True)
    files = sorted(directory.glob("checkpoint_*.npz"), reverse=True)
    if not files:
        raise CheckpointError(f"no checkpoint in {directory}: the run stopped before its first checkpoint; start it again without --resume")
    errors: list[tuple[Path, str]] = []
    for f in files:
        try:
            _restore(sim, f)
        except CheckpointError as e:
            if "different case" in str(e):  # also another version: the config digest differs
                raise CheckpointError(f"{f}: {e}") from None
            errors.append((f, str(e)))
            continue
        except Exception as e:  # noqa: BLE001 - a damaged archive fails in zipfile, zlib, numpy or json, each its own way
            errors.append((f, _why(e)))
            continue
        warnings = []
        for bad, why in errors:
            kept = bad.with_name(bad.name + ".damaged")
            bad.replace(kept)  # out of the rotation, which would otherwise keep it as the newest
            warnings.append(f"skipped {bad} ({why}); resumed from the older {f.name} at t = {sim.time:.6g} s; the damaged file is kept as {kept.name}")
        return f, warnings
    listing = "; ".join(f"{f.name}: {why}" for f, why in errors)
    raise CheckpointError(f"no readable checkpoint in {directory} ({listing}); nothing was changed: restore a checkpoint, or start the run again without --resume")


def _why(e: Exception) -> str:
    text = str(e).strip().splitlines()[0] if str(e).strip() else ""
    kind = "truncated or not a zip archive" if isinstance(e, (zipfile.BadZipFile, EOFError)) else "damaged"
    return f"{kind}: {type(e).__name__}{': ' + text if text else ''}"
