"""Replays time.stop = "converged" on a finished run's time series: when the rule would have
ended the run, the U and 95 % uncertainty it would have reported, and whether that interval
covers the whole run's window U (docs/validation.md, "Stop when converged").

    python tools/stop_rule.py reference-runs/defaults/condition-{1,2,3,4,5,6,7,8}
    python tools/stop_rule.py --start steady reference-runs/defaults/condition-{1,2,3,4,5,6,7,8}
    python tools/stop_rule.py --tolerance 0.01 reference-runs/defaults/condition-1-60s

By default the statistics window starts where the run's did; with `--start steady` it opens
as statistics.start = "steady" would open it (the first sample whose trailing half of
statistics.min_window passes the steady test, `flumesph.statistics.trailing_is_steady`). The
series is timeseries.csv's depth-averaged velocity and surface elevation, which are the
statistics samples when output.timeseries_interval equals statistics.interval (the condition
presets: 0.05 s); the rule is checked every 5 samples, as a run checks it.
"""
from __future__ import annotations

import argparse

import numpy as np

from flumesph.column import min_window, opening_span
from flumesph.rundir import read_case, read_csv, read_summary
from flumesph.statistics import trailing_is_steady, uncertainty95, window_is_steady


def replay(run: str, tolerance: float | None = None, start: str = "run") -> dict:
    case = read_case(run).with_overrides({"time.stop": "converged"})
    s = read_summary(run)
    ts = read_csv(run, "timeseries.csv")
    t, u, eta = (np.asarray(ts[k], float) for k in ("time_s", "depth_averaged_velocity_ms", "surface_elevation_m"))
    tol = tolerance if tolerance is not None else case["statistics.tolerance"]
    need, datum = min_window(case), case.datum
    run_start = s["statistics_start_s"]
    full = float(u[t >= run_start].mean())
    out = {"run": run, "run_start_s": run_start, "run_end_s": float(t[-1]), "run_u_ms": full}
    if start == "steady":
        span, st, dt = opening_span(case), case["statistics.steady_tolerance"], case["statistics.drift_tolerance"]
        opened = next((float(t[k]) for k in range(len(t)) if trailing_is_steady(t[: k + 1], u[: k + 1], span, st, dt)), None)
        if opened is None:
            return {**out, "start_s": None, "stop_s": None}
        w_all = t >= opened
    else:
        opened, w_all = run_start, t >= run_start
    out["start_s"] = opened
    for k in np.flatnonzero(w_all)[4::5]:
        w = w_all & (t <= t[k])
        uu, hh = uncertainty95(t[w], u[w]), uncertainty95(t[w], eta[w] - datum)
        steady = window_is_steady(u[w], uu["span_s"], uu["drift_pct_per_s"], case["statistics.steady_tolerance"], case["statistics.drift_tolerance"])
        if uu["span_s"] >= need and steady and uu["u95"] <= tol * uu["mean"] and hh["u95"] <= tol * hh["mean"]:
            return {**out, "stop_s": float(t[k]), "u_ms": uu["mean"], "u95_ms": uu["u95"], "ci95_ms": uu["ci95"],
                    "covers": abs(full - uu["mean"]) <= uu["u95"], "ci_alone_covers": abs(full - uu["mean"]) <= uu["ci95"]}
    return {**out, "stop_s": None}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--tolerance", type=float, help="statistics.tolerance (default: the case's)")
    ap.add_argument("--start", choices=("run", "steady"), default="run", help="where the window starts: the run's own start, or as statistics.start = \"steady\" opens it")
    args = ap.parse_args()
    print("| run | window from, s | stops at, s | of the run's end, s | U ± u95, m/s | the run's window U, m/s | difference | covered |")
    print("|---|---|---|---|---|---|---|---|")
    for run in args.runs:
        r = replay(run, args.tolerance, args.start)
        frm = "never" if r["start_s"] is None else f"{r['start_s']:.2f}"
        if r["stop_s"] is None:
            print(f"| {run} | {frm} | not converged | {r['run_end_s']:.2f} | – | {r['run_u_ms']:.5f} | – | – |")
        else:
            print(f"| {run} | {frm} | {r['stop_s']:.2f} | {r['run_end_s']:.2f} | {r['u_ms']:.5f} ± {r['u95_ms']:.5f} | {r['run_u_ms']:.5f} | "
                  f"{100 * (r['u_ms'] / r['run_u_ms'] - 1):+.2f} % | {'yes' if r['covers'] else 'no'} |")


if __name__ == "__main__":
    main()
