"""The `flumesph` command (contract in docs/design.md):

    flumesph presets
    flumesph run CASE [--out DIR] [--set KEY=VALUE ...] [--resume] [--force]
    flumesph report DIR [--measured FILE.csv] [--compare OTHER_DIR]
    flumesph validate [--quick]
    flumesph bench [--case CASE] [--steps N]
    flumesph column CASE [--set KEY=VALUE ...] [--points N]
    flumesph calibrate [REFERENCE.csv] [--parameter unit_width|drag_coefficient] [--json]
    flumesph sweep SWEEP.toml [--scheduler ADDRESS] [--workers N] [--threads-per-run K] [--out DIR]

Exit status: 0 success, 2 bad input (case, arguments, run directory), 3 blow-up,
130 interrupted (Ctrl-C / SIGTERM), 1 anything unexpected; `sweep` exits 3 when a run did
not complete (each run's error is in DIR/sweep.csv).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import tomllib
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .analysis import stress_at_level
from .bench import bench
from .calibrate import calibrate, read_reference, table1, text
from .case import Case
from .column import end_time, solve_case
from .errors import CaseError, CheckpointError, FlumesphError, InstabilityError, OutputError
from .presets import PRESETS
from .report import write_report
from .resources import estimate, long_run_warning
from .simulation import Simulation
from .sweep import is_sweep_directory, load_sweep, run_sweep
from .sweep_report import write_sweep_report
from .validation import run_validation, table_markdown

EXIT_BAD_INPUT = 2
EXIT_UNSTABLE = 3
EXIT_INTERRUPTED = 130


def parse_value(text: str) -> Any:
    """A --set value: a TOML literal (number, bool, string, array, inline table), else a bare string."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except (tomllib.TOMLDecodeError, RecursionError):
        return text


def parse_sets(items: Sequence[str]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for item in items:
        if "=" not in item:
            raise CaseError(f'--set "{item}" must look like KEY=VALUE, e.g. --set numerics.dx=0.002')
        k, v = item.split("=", 1)
        out[k.strip()] = parse_value(v.strip())
    return out


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="flumesph", description="2D SPH of shallow turbulent flow over a rough bed.")
    sub = p.add_subparsers(dest="command", required=True)
    sub.add_parser("presets", help="list built-in cases")
    r = sub.add_parser("run", help="run a case (preset name or TOML file)")
    r.add_argument("case")
    r.add_argument("--out", help="run directory (default runs/NAME)")
    r.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE", help="override a case field, e.g. numerics.dx=0.002")
    r.add_argument("--resume", action="store_true", help="continue from the last checkpoint of the run directory (CASE may be the directory itself); time.t_end and output intervals may be changed with --set")
    r.add_argument("--force", action="store_true", help="overwrite an existing run directory")
    r.add_argument("--no-progress", action="store_true", help="no progress bar")
    c = sub.add_parser("column", help="the steady 1D column-model profile of a flume case, as JSON")
    c.add_argument("case")
    c.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE")
    c.add_argument("--points", type=int, default=101, help="profile points in the JSON (default 101)")
    cal = sub.add_parser("calibrate", help="fit the one global drag constant with the column model (least worst error in U)")
    cal.add_argument("reference", nargs="?", help="CSV of measured conditions: name,water_depth_m,bed_slope,mean_velocity_ms,sphere_diameter_m,roughness_height_m (default: Table 1)")
    cal.add_argument("--parameter", default="unit_width", choices=("unit_width", "drag_coefficient"), help="which constant to fit: bed.unit_width b (default) or bed.drag_coefficient C_d; the drag sees C_d/b")
    cal.add_argument("--json", action="store_true", help="print one JSON object (parameter, value, errors_pct, worst_error_pct, floor_pct, ...)")
    sw = sub.add_parser("sweep", help="many runs on Dask: a grid or a list of overrides of one base case")
    sw.add_argument("sweep", help="the sweep file (TOML: base, then [grid] or [[runs]]; docs/user-guide.md)")
    sw.add_argument("--scheduler", help="address of a running Dask scheduler, e.g. tcp://10.0.0.5:8786 (default: a local cluster)")
    sw.add_argument("--workers", type=int, help="local cluster: worker processes, one run each at a time (default: cores / threads per run)")
    sw.add_argument("--threads-per-run", type=int, default=1, help="solver threads of each run (numerics.threads; default 1)")
    sw.add_argument("--out", help="where the run directories and the tables go (default runs/SWEEP-NAME)")
    sw.add_argument("--no-progress", action="store_true", help="no progress line")
    sw.add_argument("--no-report", action="store_true", help="do not write DIR/report at the end")
    rep = sub.add_parser("report", help="write DIR/report/index.html")
    rep.add_argument("dir")
    rep.add_argument("--compare", metavar="OTHER_DIR", help="another run directory to draw beside this run (U(t), u and tau profiles) and to measure it against (U, profile RMS), e.g. the drag model's run of a resolved-bed condition")
    rep.add_argument("--measured", metavar="FILE.csv", help="a measured profile to set the run (or each run of a sweep) against: columns y_m (above the datum), u_ms, and optionally tau_pa, u_rms_ms, v_rms_ms")
    v = sub.add_parser("validate", help="run the validation set and print the table")
    v.add_argument("--quick", action="store_true", help="Δx = 3 mm from the column profile, 1 s per condition (about 10 min here)")
    v.add_argument("--out", default="runs/validate", help="where the runs and the tables go (default runs/validate)")
    v.add_argument("--no-progress", action="store_true")
    b = sub.add_parser("bench", help="throughput as JSON")
    b.add_argument("--case", default="flume")
    b.add_argument("--steps", type=int, default=500, help="steps per timed segment (default 500)")
    b.add_argument("--repeats", type=int, default=3, help="timed segments per thread count; the best is reported (default 3)")
    b.add_argument("--threads", default="1,2", help="comma-separated thread counts (default 1,2)")
    b.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE")
    return p


def _cmd_presets(_: argparse.Namespace) -> int:
    width = max(len(n) for n in PRESETS)
    for name, preset in PRESETS.items():
        print(f"{name:<{width}}  {preset.description}")
    return 0


def _resume(args: argparse.Namespace):
    spec = Path(args.case)
    if args.out:
        out = Path(args.out)
    elif spec.is_dir():
        out = spec
    else:
        out = Path("runs") / Case.load(args.case).name
    case = None if spec.is_dir() and not args.out else Case.load(args.case)
    sim = Simulation.load(out, case=case, overrides=parse_sets(args.sets) if args.sets else None)
    return sim, out


def _duration(seconds: float) -> str:
    """A wall time in words: s, min or h."""
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.1f} min"
    return f"{seconds / 3600:.1f} h"


def _cmd_run(args: argparse.Namespace) -> int:
    if args.resume:
        if args.force:
            raise CaseError("--resume and --force do not go together: --force starts the run directory afresh")
        sim, out = _resume(args)
        case = sim.case
        for warning in sim.resume_warnings:
            print(f"warning: {warning}", file=sys.stderr)
        print(f"{case.name}: resuming at t = {sim.time:.6g} s (step {sim.steps}) in {out}, to t = {end_time(case):g} s", file=sys.stderr)
    else:
        case = Case.load(args.case)
        if args.sets:
            case = case.with_overrides(parse_sets(args.sets))
        for note in case.notes:
            print(f"note: {note}", file=sys.stderr)
        for warning in case.warnings:
            print(f"warning: {warning}", file=sys.stderr)
        out = Path(args.out) if args.out else Path("runs") / case.name
        sim = Simulation(case, out=out, force=args.force)
        print(f"{case.name}: {sim.n_fluid} fluid + {sim.n_wall} wall particles, to t = {end_time(case):g} s -> {out}", file=sys.stderr)
    long_run = long_run_warning(case, estimate(case), from_time=sim.time)
    if long_run:
        print(f"warning: {long_run}", file=sys.stderr)
    try:  # Simulation.run stops on Ctrl-C or SIGTERM with a checkpoint, then raises KeyboardInterrupt
        expected = sim.expected_wall_time()
        if expected is not None:
            cap = ""
            if "soonest_total_s" in expected:  # time.stop = "converged": between its soonest stop and the cap
                cap = (f" at most, from {_duration(expected['soonest_total_s'])} (time.stop = \"converged\" ends it between "
                       f"t = {expected['soonest_stop_s']:.3g} and {end_time(case):g} s)")
            print(
                f"expected wall time: {_duration(expected['total_s'])}{cap}; {expected['steps']:,.0f} steps at "
                f"{expected['particle_steps_per_s']:.3g} particle-steps/s measured here",
                file=sys.stderr,
            )
        summary = sim.run(progress=not args.no_progress)
    except KeyboardInterrupt:
        if sim.status == "created":  # stopped while the estimate ran: the start is the checkpoint
            sim.checkpoint()
        print(
            f"\ninterrupted at t = {sim.time:.4f} s (step {sim.steps}); outputs and a checkpoint are in {out}\n"
            f"continue with: flumesph run {out} --resume",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED
    print(json.dumps({k: summary[k] for k in ("case", "steps", "t_end_s", "wall_time_s", "particle_steps_per_s", "depth_averaged_velocity_ms")}, indent=1))
    print(out)
    return 0


def _cmd_bench(args: argparse.Namespace) -> int:
    case = Case.load(args.case)
    if args.sets:
        case = case.with_overrides(parse_sets(args.sets))
    try:
        threads = tuple(int(t) for t in args.threads.split(","))
    except ValueError:
        raise CaseError(f'--threads "{args.threads}" must be comma-separated integers, e.g. 1,2') from None
    print(json.dumps(bench(case, steps=args.steps, threads=threads, repeats=args.repeats), indent=2))
    return 0


def _cmd_column(args: argparse.Namespace) -> int:
    case = Case.load(args.case)
    if args.sets:
        case = case.with_overrides(parse_sets(args.sets))
    for warning in case.warnings:
        print(f"warning: {warning}", file=sys.stderr)
    if args.points < 2:
        raise CaseError(f"--points ({args.points}) must be at least 2")
    if case["bed.model"] != "drag":
        # the column has no sphere section to resolve: its bed is the drag term over the layer
        print(f'note: bed.model = "{case["bed.model"]}": the column model has the drag model\'s bed (the drag term over the whole roughness layer), not the resolved spheres', file=sys.stderr)
    try:
        sol = solve_case(case)
    except ValueError as e:
        raise CaseError(str(e)) from None
    y = np.linspace(0.0, sol.y_m[-1], args.points)
    out = {
        "case": case.name,
        "depth_averaged_velocity_ms": sol.depth_averaged_velocity_ms,
        "surface_velocity_ms": sol.surface_velocity_ms,
        "datum_m": sol.datum_m,
        "depth_m": float(sol.y_m[-1]),
        "water_depth_mm": 1e3 * (float(sol.y_m[-1]) - sol.datum_m),
        "bed_shear_stress_pa": stress_at_level(sol.y_m, sol.tau_pa, case.roughness_top),
        "y_m": y.tolist(),
        "u_ms": np.interp(y, sol.y_m, sol.u_ms).tolist(),
        "tau_pa": np.interp(y, sol.y_m, sol.tau_pa).tolist(),
        "nu_t_m2s": np.interp(y, sol.y_m, sol.nu_t_m2s).tolist(),
    }
    ref = case["reference.mean_velocity"]
    if ref > 0:
        out["reference_velocity_ms"] = ref
        out["velocity_error_pct"] = 100.0 * (sol.depth_averaged_velocity_ms / ref - 1.0)
    print(json.dumps(out, indent=1))
    return 0


def _cmd_validate(args: argparse.Namespace) -> int:
    rows = run_validation(Path(args.out), quick=args.quick, progress=not args.no_progress)
    print(table_markdown(rows))
    print(f"tables: {Path(args.out) / 'validation.csv'}, {Path(args.out) / 'validation.md'}")
    return 0


def _cmd_calibrate(args: argparse.Namespace) -> int:
    refs = read_reference(args.reference) if args.reference else table1()
    result = calibrate(refs, args.parameter)
    print(json.dumps(result, indent=1) if args.json else text(result, refs))
    return 0


def _cmd_sweep(args: argparse.Namespace) -> int:
    sweep = load_sweep(args.sweep)
    out = Path(args.out) if args.out else Path("runs") / sweep.name
    try:
        df = run_sweep(sweep, out, scheduler=args.scheduler, workers=args.workers, threads_per_run=args.threads_per_run, progress=not args.no_progress)
    except KeyboardInterrupt:
        print(f"\ninterrupted; the finished runs and the others' checkpoints are in {out}\ncontinue with the same command: the finished runs are skipped, the others resume", file=sys.stderr)
        return EXIT_INTERRUPTED
    if not args.no_report:
        print(write_sweep_report(out), file=sys.stderr)
    bad = df[~df["status"].isin(["completed"])]
    print(f"{out / 'sweep.csv'}: {len(df) - len(bad)} of {len(df)} runs completed")
    for name, row in bad.iterrows():
        print(f"{name}: {row['status']}: {row['error']}", file=sys.stderr)
    print(out)
    return EXIT_UNSTABLE if len(bad) else 0


def _cmd_report(args: argparse.Namespace) -> int:
    if is_sweep_directory(args.dir):
        if args.compare:
            raise CaseError(f"--compare is for a run directory; {args.dir} is a sweep (its report overlays its own runs)")
        print(write_sweep_report(args.dir, measured=args.measured))
        return 0
    print(write_report(args.dir, measured=args.measured, compare=args.compare))
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    commands = {
        "presets": _cmd_presets,
        "run": _cmd_run,
        "bench": _cmd_bench,
        "column": _cmd_column,
        "report": _cmd_report,
        "validate": _cmd_validate,
        "sweep": _cmd_sweep,
        "calibrate": _cmd_calibrate,
    }
    try:
        return commands[args.command](args)
    except (CaseError, OutputError) as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except InstabilityError as e:
        print(f"error: {e}", file=sys.stderr)
        if e.hint:
            print(f"hint: {e.hint}", file=sys.stderr)
        return EXIT_UNSTABLE
    except KeyboardInterrupt:
        print("\ninterrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except CheckpointError as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except FlumesphError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    except BrokenPipeError:  # the reader left early (`flumesph column CASE | head`): no traceback
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1


if __name__ == "__main__":
    sys.exit(main())
