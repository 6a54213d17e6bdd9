"""Checkpoint files of a run: DIR/checkpoint/checkpoint_<steps>.npz.

One NumPy .npz archive (no pickle) per checkpoint, holding
- `core`: the solver's complete state as bytes (`_core.Solver.save_state`, see
  crates/flumesph-core/src/checkpoint.rs);
- `meta`: JSON of the Python-side state: output schedule, time-series rows, snapshot list,
  wall time, statistics time series (JSON keeps ints as ints and floats bit-exact);
- `stat_*`: the statistics accumulator arrays.
Written to a temporary file, flushed, fsynced and renamed (output.write_atomic), so a
checkpoint is complete or absent even under SIGKILL; the last two are kept, and reading
falls back to the older one if the newer cannot be read.
"""
from __future__ import annotations

import io
import json
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .errors import CheckpointError
from .output import write_atomic

if TYPE_CHECKING:
    from .simulation import Simulation

FORMAT = 1


def _meta(sim: "Simulation") -> dict:
    st = sim.statistics
    return {
        "format": FORMAT,
        "case": sim.case.name,
        "steps": sim.steps,
        "next": sim._next,
        "wall_time_s": sim.wall_time_s,
        "timeseries": [list(r) for r in sim.timeseries.rows],
        "snapshots": [list(s) for s in sim._snapshots],
        "gauges_t": None if sim.gauges is None else sim.gauges.t,
        "still_sigma": sim.still_sigma,
        "statistics": None if st is None else {"t": st.t, "u_da": st.u_da, "surface": st.surface, "samples": st.samples, "start": st.start},
    }


def write_checkpoint(sim: "Simulation", directory: Path, keep: int = 2) -> Path:
    directory.mkdir(parents=True, exist_ok=True)
    arrays = {"core": np.frombuffer(sim._solver.save_state(), dtype=np.uint8), "meta": np.frombuffer(json.dumps(_meta(sim)).encode(), dtype=np.uint8)}
    if sim.gauges is not None:
        arrays["gauges_elevation"] = sim.gauges.array()
    if sim.statistics is not None:
        arrays["stat_n"] = sim.statistics.n
        for k, v in sim.statistics.sums.items():
            arrays[f"stat_{k}"] = v
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    path = directory / f"checkpoint_{sim.steps:012d}.npz"
    write_atomic(path, buf.getvalue())
    for old in sorted(directory.glob("checkpoint_*.npz"))[:-keep]:
        old.unlink(missing_ok=True)
    return path


def _restore(sim: "Simulation", path: Path) -> None:
    with np.load(path, allow_pickle=False) as z:
        meta = json.loads(z["meta"].tobytes().decode())
        if meta.get("format") != FORMAT:
            raise CheckpointError(f"{path}: checkpoint format {meta.get('format')} is not {FORMAT}")
        core = z["core"].tobytes()
        stats = {k[5:]: z[k].copy() for k in z.files if k.startswith("stat_")}
        gauges = z["gauges_elevation"].copy() if "gauges_elevation" in z.files else None
    sim._solver.load_state(core)
    sim._next = {k: float(v) for k, v in meta["next"].items()}
    sim.wall_time_s = meta["wall_time_s"]
    sim.timeseries.rows = [tuple(r) for r in meta["timeseries"]]
    sim._snapshots = [(float(t), str(n)) for t, n in meta["snapshots"]]
    sim.still_sigma = meta.get("still_sigma")
    if sim.gauges is not None and gauges is not None:
        sim.gauges.t = [float(t) for t in meta["gauges_t"]]
        sim.gauges.elevation = list(gauges)
    st = sim.statistics
    if st is not None and meta["statistics"] is not None:
        m = meta["statistics"]
        st.t, st.u_da, st.surface, st.samples, st.start = list(m["t"]), list(m["u_da"]), list(m["surface"]), int(m["samples"]), float(m["start"])
        st.n = stats.pop("n")
        st.sums = stats
    sim.status = "resumed"


def read_latest(sim: "Simulation", directory: Path) -> Path:
    """Restores `sim` from the newest readable checkpoint in `directory`; returns its path."""
    for stale in directory.glob(".checkpoint_*.tmp"):  # left by a kill during a write
        stale.unlink(missing_ok=True)
    files = sorted(directory.glob("checkpoint_*.npz"), reverse=True)
    if not files:
        raise CheckpointError(f"no checkpoint in {directory}: the run stopped before its first checkpoint; start it again without --resume")
    errors = []
    for f in files:
        try:
            _restore(sim, f)
            return f
        except CheckpointError as e:
            if "different case" in str(e):  # also another version: the config digest differs
                raise CheckpointError(f"{f}: {e}") from None
            errors.append(f"{f.name}: {e}")
        except (OSError, ValueError, KeyError, json.JSONDecodeError) as e:
            errors.append(f"{f.name}: {e}")
    raise CheckpointError(f"no readable checkpoint in {directory} ({'; '.join(errors)})")
