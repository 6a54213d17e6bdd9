"""Replays time.stop = "converged" on a finished run's time series: when the rule would have
ended the run, the U and 95 % uncertainty it would have reported, and whether that interval
covers the whole run's U (docs/validation.md, "Stop when converged").

    python tools/stop_rule.py reference-runs/defaults/condition-1-60s reference-runs/defaults/condition-8-60s

The statistics window starts where the run's did; the series is timeseries.csv's
depth-averaged velocity and surface elevation, which are the statistics samples when
output.timeseries_interval equals statistics.interval (the condition presets: 0.05 s).
"""
from __future__ import annotations

import sys

import numpy as np

from flumesph.column import min_window
from flumesph.rundir import read_case, read_csv, read_summary
from flumesph.statistics import uncertainty95, window_is_steady


def replay(run: str, tolerance: float | None = None) -> dict:
    case = read_case(run).with_overrides({"time.stop": "converged"})
    s = read_summary(run)
    ts = read_csv(run, "timeseries.csv")
    t, u, eta = (np.asarray(ts[k], float) for k in ("time_s", "depth_averaged_velocity_ms", "surface_elevation_m"))
    tol = tolerance if tolerance is not None else case["statistics.tolerance"]
    start, need = s["statistics_start_s"], min_window(case)
    datum = case.datum
    w_all = t >= start
    full = float(u[w_all].mean())
    for k in np.flatnonzero(w_all)[4::5]:
        w = w_all & (t <= t[k])
        uu, hh = uncertainty95(t[w], u[w]), uncertainty95(t[w], eta[w] - datum)
        steady = window_is_steady(u[w], uu["span_s"], uu["drift_pct_per_s"], case["statistics.steady_tolerance"], case["statistics.drift_tolerance"])
        if uu["span_s"] >= need and steady and uu["u95"] <= tol * uu["mean"] and hh["u95"] <= tol * hh["mean"]:
            return {"run": run, "stop_s": float(t[k]), "u_ms": uu["mean"], "u95_ms": uu["u95"], "ci95_ms": uu["ci95"], "run_end_s": float(t[-1]), "run_u_ms": full,
                    "covers": abs(full - uu["mean"]) <= uu["u95"], "ci_alone_covers": abs(full - uu["mean"]) <= uu["ci95"]}
    return {"run": run, "stop_s": None, "run_end_s": float(t[-1]), "run_u_ms": full}


if __name__ == "__main__":
    for run in sys.argv[1:]:
        r = replay(run)
        print({k: (round(v, 5) if isinstance(v, float) else v) for k, v in r.items()})
