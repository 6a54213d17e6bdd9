"""Your own measured profiles: `flumesph report DIR --measured FILE.csv`.

The CSV has one row per measured height, units in the column names:

    y_m,u_ms,tau_pa,u_rms_ms,v_rms_ms
    0.002,0.121,1.21,0.031,0.020

- `y_m` (required): height above the measurement datum y₀, m: the level water depth and U
  are measured from (h_d − bed.datum_below_top over a sphere bed, the flume bed otherwise),
  as in the paper's profiles.
- `u_ms` (required): the mean streamwise velocity, m/s.
- `tau_pa`, `u_rms_ms`, `v_rms_ms` (optional): total shear stress, Pa, and the r.m.s.
  streamwise and vertical velocity fluctuations, m/s.
Lines starting with # are comments. The run's profile is interpolated linearly to the
measured heights; heights outside the run's profile are left out of the MSEP and counted.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .analysis import msep
from .errors import OutputError
from .figures import save_figure
from .output import read_user_csv

REQUIRED = ("y_m", "u_ms")
OPTIONAL = ("tau_pa", "u_rms_ms", "v_rms_ms")


def read_measured(path: str | Path) -> dict[str, np.ndarray]:
    """The columns of a measured-profile CSV as arrays sorted by height (see the module
    docs); OutputError naming the line, the column and the value otherwise."""
    path = Path(path)
    rows = read_user_csv(path, REQUIRED, OPTIONAL, "measured profile", OutputError)
    header = list(rows[0][1]) if rows else list(REQUIRED)
    cols: dict[str, list[float]] = {c: [] for c in header}
    for i, row in rows:
        for c in header:
            raw = row.get(c) or ""
            if raw == "" and c in OPTIONAL:
                cols[c].append(math.nan)
                continue
            try:
                v = float(raw)
            except ValueError:
                raise OutputError(f"{path}: data line {i}: {c} ({raw!r}) is not a number") from None
            if not math.isfinite(v):
                raise OutputError(f"{path}: data line {i}: {c} ({raw}) must be finite")
            cols[c].append(v)
    if len(cols["y_m"]) < 2:
        raise OutputError(f"{path}: a measured profile needs at least 2 heights, it has {len(cols['y_m'])}")
    y = np.array(cols["y_m"])
    if np.any(np.diff(np.sort(y)) == 0):
        raise OutputError(f"{path}: y_m repeats a height ({float(np.sort(y)[np.argmax(np.diff(np.sort(y)) == 0)]):g} m); give one row per height")
    order = np.argsort(y)
    return {c: np.array(v)[order] for c, v in cols.items()}


def compare(profiles, datum: float, measured: dict[str, np.ndarray]) -> dict[str, float | int]:
    """MSEP of the run's u(y) (profiles.csv, y from the flume bed) against the measured u at
    the measured heights (above the datum), %: msep_pct, points (used), outside (left out)."""
    y_run = profiles["y_m"].to_numpy() - datum
    u_run = profiles["u_ms"].to_numpy()
    ok = np.isfinite(u_run)
    y_run, u_run = y_run[ok], u_run[ok]
    inside = (measured["y_m"] >= y_run.min()) & (measured["y_m"] <= y_run.max()) & (measured["u_ms"] != 0)
    if inside.sum() == 0:
        return {"msep_pct": math.nan, "points": 0, "outside": int(len(inside))}
    u_at = np.interp(measured["y_m"][inside], y_run, u_run)
    return {"msep_pct": msep(u_at, measured["u_ms"][inside]), "points": int(inside.sum()), "outside": int((~inside).sum())}


def figure(profiles, datum: float, measured: dict[str, np.ndarray], plt, path, label: str = "this run"):
    """u (and τ, u_rms, v_rms where measured) against height above the datum: the run's
    profile as a line, the measurements as points."""
    extra = [c for c in OPTIONAL if c in measured and np.isfinite(measured[c]).any()]
    fig, axes = plt.subplots(1, 1 + len(extra), figsize=(4.2 * (1 + len(extra)), 4.2), sharey=True, squeeze=False)
    y_run = 1e3 * (profiles["y_m"].to_numpy() - datum)
    labels = {"u_ms": "u, m/s", "tau_pa": "τ, Pa", "u_rms_ms": "u_rms, m/s", "v_rms_ms": "v_rms, m/s"}
    for ax, c in zip(axes[0], ["u_ms", *extra]):
        if c in profiles:
            ax.plot(profiles[c], y_run, "-", label=label)
        if c == "u_ms" and "column_u_ms" in profiles:
            ax.plot(profiles["column_u_ms"], y_run, "--", lw=0.9, label="column model")
        ax.plot(measured[c], 1e3 * measured["y_m"], "o", mfc="none", label="measured")
        ax.set_xlabel(labels[c])
    axes[0][0].set_ylabel("height above the datum y₀, mm")
    axes[0][0].legend(fontsize=7)
    fig.suptitle("against the measured profile")
    return save_figure(fig, path)
