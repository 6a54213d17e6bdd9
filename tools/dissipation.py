"""Numerical dissipation against exact solutions: the Taylor-Green vortex's decay rate and a
standing wave's period and amplitude loss, for the schemes asked (docs/research.md,
"Numerical dissipation").

    python tools/dissipation.py taylor-green --re 100 1000 --n 50 100 --scheme validated low-dissipation
    python tools/dissipation.py standing-wave --dx 0.005 0.0025 --scheme validated low-dissipation

Each run's timeseries.csv goes under --out (default reference-runs/dissipation/); one line per
run is printed, and appended as JSON to OUT/results.jsonl.
"""
from __future__ import annotations

import argparse
import json
import math
import shutil
import time
from pathlib import Path

import flumesph
from flumesph.dissipation import energy_decay, numerical_viscosity_taylor_green, standing_wave, taylor_green_exact_rate


def _value(text: str):
    """A --set value as TOML would read it: a number, true/false, or the string."""
    if text in ("true", "false"):
        return text == "true"
    try:
        return float(text)
    except ValueError:
        return text


KEEP = ("case.toml", "summary.json", "timeseries.csv")


def run(case: flumesph.Case, out: Path):
    """Runs the case into `out` and keeps only what the tables read (KEEP)."""
    t0 = time.perf_counter()
    sim = flumesph.Simulation(case, out=out, force=True)
    sim.run()
    wall = time.perf_counter() - t0
    for path in out.iterdir():
        if path.name not in KEEP:
            shutil.rmtree(path) if path.is_dir() else path.unlink()
    ts = sim.timeseries
    return ts.column("time_s"), ts.column("kinetic_energy_j_per_m"), wall, sim


def record(args, row: dict) -> None:
    """Prints the run's row and appends it to OUT/results.jsonl."""
    print(json.dumps(row), flush=True)
    with open(Path(args.out) / "results.jsonl", "a") as f:
        f.write(json.dumps(row) + "\n")


def overrides(args, base: dict) -> dict:
    """`base` with every --set KEY=VALUE on top."""
    over = dict(base)
    for kv in args.set:
        k, v = kv.split("=", 1)
        over[k] = _value(v)
    return over


def taylor_green(args) -> None:
    for scheme in args.scheme:
        for re in args.re:
            for n in args.n:
                over = overrides(args, {"numerics.scheme": scheme, "numerics.dx": 1.0 / n, "fluid.viscosity": 1.0 / re, "time.t_end": args.t_end, "numerics.threads": args.threads})
                case = flumesph.Case.preset("taylor-green").with_overrides(over)
                name = f"tg-{scheme}-re{re}-n{n}" + ("".join("-" + s.replace("numerics.", "").replace("=", "") for s in args.set))
                t, e, wall, sim = run(case, Path(args.out) / name)
                d = energy_decay(t, e, taylor_green_exact_rate(1.0 / re, 1.0))
                row = {"case": name, "scheme": scheme, "re": re, "n": n, "rate_per_s": d.rate_per_s, "ci95_per_s": d.ci95_per_s, "exact_per_s": d.exact_per_s,
                       "ratio": d.ratio, "nu_num_m2s": numerical_viscosity_taylor_green(d, 1.0), "ke_end_over_exact": float(e[-1] / e[0] / math.exp(-d.exact_per_s * t[-1])),
                       "steps": sim.steps, "wall_s": wall, "particle_steps_per_s": sim.steps * n * n / wall}
                record(args, row)


def wave(args) -> None:
    for scheme in args.scheme:
        for dx in args.dx:
            over = overrides(args, {"numerics.scheme": scheme, "numerics.dx": dx, "time.t_end": args.t_end, "numerics.threads": args.threads})
            case = flumesph.Case.preset("standing-wave").with_overrides(over)
            name = f"wave-{scheme}-dx{dx * 1e3:g}mm" + ("".join("-" + s.replace("numerics.", "").replace("=", "") for s in args.set))
            t, e, wall, sim = run(case, Path(args.out) / name)
            fit = standing_wave(t, e, case["domain.length"], case["domain.depth"], case["fluid.viscosity"], case["domain.gravity"])
            row = {"case": name, "scheme": scheme, "dx_m": dx, "period_s": fit.period_s, "airy_period_s": fit.airy_period_s, "period_error": fit.period_error,
                   "amplitude_kept_per_period": fit.amplitude_kept_per_period, "viscous_kept_per_period": fit.viscous_kept_per_period,
                   "nu_num_m2s": fit.numerical_viscosity_m2s, "peaks": fit.peaks, "steps": sim.steps, "wall_s": wall}
            record(args, row)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("which", choices=("taylor-green", "standing-wave"))
    ap.add_argument("--scheme", nargs="+", default=["validated"])
    ap.add_argument("--re", nargs="+", type=int, default=[100, 1000])
    ap.add_argument("--n", nargs="+", type=int, default=[50, 100])
    ap.add_argument("--dx", nargs="+", type=float, default=[0.0025])
    ap.add_argument("--t-end", type=float, default=None)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--set", action="append", default=[], help="KEY=VALUE added to every run")
    ap.add_argument("--out", default="reference-runs/dissipation")
    args = ap.parse_args()
    Path(args.out).mkdir(parents=True, exist_ok=True)
    if args.which == "taylor-green":
        args.t_end = args.t_end or 1.0
        taylor_green(args)
    else:
        args.t_end = args.t_end or 3.6
        wave(args)


if __name__ == "__main__":
    main()
