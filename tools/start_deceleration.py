"""How fast a flume run leaves its column start: −dU/dt over stretches of its first seconds,
as a share of the forcing g sin θ (docs/research.md, "Lattice friction over the drag bed").
The column profile is in balance with the closure and the drag, so a deceleration from it is
a stress the numerics add; 0 is none, 1 a stress as large as the weight's pull.

    python tools/start_deceleration.py RUN_DIR [RUN_DIR …] [--spans 0.5-1.5 1-4 2-6]

A stretch the run has not reached is left blank. The last columns give the run's end: its
time, and how far the mean water surface has risen since the start, mm (still water keeps it;
particle rows that come apart raise it without any change in mass or density).
"""
from __future__ import annotations

import argparse

from flumesph.rundir import read_case, read_csv
from flumesph.validation import start_deceleration


def shares(run: str, ts, spans: list[tuple[float, float]]) -> list[float | None]:
    """flumesph.validation.start_deceleration over each span of the run's time series `ts`."""
    case = read_case(run)
    t, u = ts["time_s"].to_numpy(), ts["depth_averaged_velocity_ms"].to_numpy()
    return [start_deceleration(case, t, u, span) for span in spans]


def surface_rise(ts) -> tuple[float, float]:
    """The last time of the time series `ts`, s, and its mean surface there less at the start, mm."""
    eta = ts["surface_elevation_m"].to_numpy()
    return float(ts["time_s"].to_numpy()[-1]), 1000.0 * float(eta[-1] - eta[0])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--spans", nargs="+", default=["0.5-1.5", "1-4", "2-6"], help="stretches T0-T1, s")
    a = ap.parse_args()
    spans = [tuple(float(x) for x in s.split("-")) for s in a.spans]
    print("| run | " + " | ".join(f"{t0:g}-{t1:g} s" for t0, t1 in spans) + " | end, s | surface rise, mm |")
    print("|---|" + "---|" * (len(spans) + 2))
    for run in a.runs:
        ts = read_csv(run, "timeseries.csv")
        cells = [("" if v is None else f"{100 * v:+.1f} %") for v in shares(run, ts, spans)]
        t_end, rise = surface_rise(ts)
        print(f"| {run} | " + " | ".join(cells) + f" | {t_end:.1f} | {rise:+.2f} |")


if __name__ == "__main__":
    main()
