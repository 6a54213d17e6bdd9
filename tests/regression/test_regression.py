"""Tiny cases (hundreds of particles, tens of steps) against their stored outputs.

Each case runs through `Simulation.run` with every schedule firing (time series,
statistics, gauges, snapshots, checkpoint), and everything it writes that is a number is
compared with tests/regression/data/CASE.npz. A refactoring that leaves the arithmetic
alone passes; a changed term fails. Regenerate the stored outputs, after a change that
is meant to move them, with `pytest tests/regression --regen-regression`, and say why in
the commit.

The tolerance is 1e-9 of each array's largest magnitude: the same build gives the same
bits, and another CPU's SIMD width or FMA can move the last bits of a sum, which over
tens of steps stays many orders below 1e-9; a change of any term moves the fields by far
more (a 0.1 % change of one coefficient moves the outputs by ~1e-3 of their scale).
Variances and covariances are differences of second moments, E[u²] − E[u]², so their
rounding floor is set by E[u²], not by their own size: they (and the squares of the RMS
values) are held to 1e-9 of U², U the largest particle speed.
"""
import json
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from flumesph import Case, Simulation

DATA = Path(__file__).parent / "data"
RTOL = 1e-9

SCHEDULES = {"output.timeseries_interval": 2e-4, "statistics.interval": 2e-4, "surface.interval": 2e-4, "output.snapshot_interval": 1e-3}

CASES = {
    # the validated defaults on a condition, and the paper's scheme one switch away
    "condition-1": ("condition-1", {"numerics.dx": 0.003, "domain.length": 0.06, "time.t_end": 1.5e-3, "statistics.start": 0.0, **SCHEDULES}),
    "condition-1-sphysics": ("condition-1", {"numerics.scheme": "sphysics", "numerics.dx": 0.003, "domain.length": 0.06, "time.t_end": 4e-4, "statistics.start": 0.0, **SCHEDULES}),
    "condition-1-mixed": ("condition-1", {"numerics.precision": "mixed", "numerics.dx": 0.003, "domain.length": 0.06, "time.t_end": 1.5e-3, "statistics.start": 0.0, **SCHEDULES}),
    "still-water": ("still-water", {"numerics.dx": 0.004, "domain.length": 0.04, "domain.fluid_blocks": [{"x": [0.0, 0.04], "y": [0.0, 0.03]}], "time.t_end": 1.5e-3, **SCHEDULES}),
    "poiseuille": ("poiseuille", {"time.t_end": 0.02}),
    "incline": ("incline", {"time.t_end": 2e-3, **SCHEDULES}),
    # the spheres as wall particles in place of the drag term
    "condition-1-resolved": ("condition-1", {"bed.model": "resolved", "numerics.dx": 0.003, "domain.length": 0.05, "time.t_end": 1.5e-3, "statistics.start": 0.0, **SCHEDULES}),
}


def outputs(out: Path, sim: Simulation) -> dict[str, np.ndarray]:
    """Every number a run writes, as named float arrays (wall time and rates left out)."""
    arrays: dict[str, np.ndarray] = {}
    for k, v in sim.particles().items():
        arrays[f"particles/{k}"] = np.asarray(v, dtype=float)
    summary = json.loads((out / "summary.json").read_text())
    for k, v in sorted(summary.items()):
        if k in ("wall_time_s", "particle_steps_per_s") or isinstance(v, bool) or not isinstance(v, (int, float, list)):
            continue
        try:
            arrays[f"summary/{k}"] = np.atleast_1d(np.asarray(v, dtype=float))
        except (TypeError, ValueError):
            continue
    for name in ("timeseries.csv", "profiles.csv"):
        path = out / name
        if path.exists():
            table = np.genfromtxt(path, delimiter=",", names=True)
            for col in table.dtype.names or ():
                arrays[f"{name}/{col}"] = np.atleast_1d(table[col]).astype(float)
    for name in ("stats.nc", "surface.nc"):
        path = out / name
        if path.exists():
            with xr.open_dataset(path) as ds:
                for var in sorted(ds.data_vars):
                    if np.issubdtype(ds[var].dtype, np.number):
                        arrays[f"{name}/{var}"] = np.atleast_1d(ds[var].values).astype(float)
    return arrays


def run_case(name: str, tmp_path: Path) -> dict[str, np.ndarray]:
    preset, overrides = CASES[name]
    case = Case.preset(preset).with_overrides({"numerics.threads": 1, **overrides})
    out = tmp_path / name
    sim = Simulation(case, out=out)
    sim.run(progress=False)
    assert 10 <= sim.steps <= 400, f"{name}: {sim.steps} steps; keep the regression cases at tens of steps"
    return outputs(out, sim)


@pytest.mark.parametrize("name", sorted(CASES))
def test_outputs_match_the_stored_ones(name, tmp_path, request):
    got = run_case(name, tmp_path)
    stored = DATA / f"{name}.npz"
    if request.config.getoption("--regen-regression"):
        DATA.mkdir(exist_ok=True)
        np.savez_compressed(stored, **{k.replace("/", "|"): v for k, v in got.items()})
        pytest.skip(f"regenerated {stored.name}")
    assert stored.exists(), f"no stored outputs for {name}: run pytest tests/regression --regen-regression"
    with np.load(stored) as f:
        want = {k.replace("|", "/"): f[k] for k in f.files}
    assert sorted(got) == sorted(want), f"outputs added {sorted(set(got) - set(want))}, gone {sorted(set(want) - set(got))}"
    speed = float(max(np.max(np.abs(want["particles/u"])), np.max(np.abs(want["particles/v"]))))
    bad = []
    for k in sorted(want):
        a, b = got[k], want[k]
        second_moment = any(tag in k.rsplit("/", 1)[-1] for tag in ("var", "cov", "rms"))
        if "rms" in k.rsplit("/", 1)[-1]:
            a, b = a * a, b * b
        if a.shape != b.shape:
            bad.append(f"{k}: shape {a.shape} against stored {b.shape}")
            continue
        finite = np.isfinite(b)
        if not np.array_equal(np.isfinite(a), finite):
            bad.append(f"{k}: NaN or inf at other places")
            continue
        scale = float(np.max(np.abs(b[finite]))) if finite.any() else 0.0
        if second_moment:
            scale = max(scale, speed * speed)
        err = float(np.max(np.abs(a[finite] - b[finite]))) if finite.any() else 0.0
        if err > RTOL * max(scale, math.ulp(1.0)):
            bad.append(f"{k}: differs by {err:.3g} (scale {scale:.3g})")
    assert not bad, f"{name}:\n" + "\n".join(bad)
