"""Sweeps: many runs of one base case on Dask's distributed scheduler (docs/user-guide.md,
"Sweeps").

A sweep file names a base case and either a grid (every combination of the listed values)
or a list of runs, each a set of overrides (the keys of `--set`):

    base = "condition-3"             # a preset or a case file (relative to the sweep file)
    [set]                            # optional: overrides for every run
    "time.t_end" = 4.0
    [grid]                           # every combination; "base" may be swept too
    "bed.drag_coefficient" = [0.7, 0.8, 0.9]
    "numerics.dx" = [0.0015, 0.002]
    # or, in place of [grid]:
    # [[runs]]
    # name = "coarse"                # optional; default: the overrides, key=value,...
    # "numerics.dx" = 0.003

Every run's case is built and checked before anything starts. Each run is an ordinary run
directory DIR/NAME; running the sweep again skips the finished runs and resumes the others
from their checkpoints. A run that fails is recorded with its error in DIR/sweep.csv and
DIR/sweep.nc (one row per run: its swept values and its summary numbers) and does not stop
the others.
"""
from __future__ import annotations

import itertools
import json
import math
import os
import re
import sys
import time
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from .case import _flatten, Case, decode_case_bytes
from .column import end_time, solve_case, soonest_stop
from .errors import CaseError, InstabilityError, OutputError
from .output import write_atomic
from .presets import PRESETS
from .resources import estimate
from .simulation import Simulation

TOP_KEYS = ("base", "name", "description", "set", "grid", "runs")
UNITS = (("_pct_per_s", "%/s"), ("_ms", "m/s"), ("_mm", "mm"), ("_pct", "%"), ("_pa", "Pa"), ("_s", "s"), ("_m", "m"), ("_m2s", "m^2/s"))


@dataclass(frozen=True)
class PlannedRun:
    """One run of a sweep: its directory name, base case and overrides (the swept values,
    then the sweep's [set] table)."""

    name: str
    base: str
    swept: dict[str, Any]
    overrides: dict[str, Any]

    def case(self, threads: int | None = None) -> Case:
        extra = {} if threads is None else {"numerics.threads": threads}
        return Case.load(self.base).with_overrides({**self.overrides, **extra})


@dataclass
class Sweep:
    path: Path
    name: str
    runs: list[PlannedRun]
    parameters: list[str] = field(default_factory=list)  # the swept keys, in file order ("base" too)
    description: str = ""

    PLAN = "sweep.json"

    def write_plan(self, directory: Path) -> None:
        """DIR/sweep.json: the runs as planned (bases resolved), which the report reads."""
        plan = {"sweep": str(self.path), "name": self.name, "description": self.description, "parameters": self.parameters,
                "runs": [{"name": r.name, "base": r.base, "swept": r.swept, "overrides": r.overrides} for r in self.runs]}
        write_atomic(Path(directory) / self.PLAN, json.dumps(plan, indent=1))

    @classmethod
    def read_plan(cls, directory: Path) -> "Sweep":
        try:
            plan = json.loads((Path(directory) / cls.PLAN).read_text())
        except (OSError, json.JSONDecodeError) as e:
            raise CaseError(f"{directory} holds no readable sweep plan ({cls.PLAN}): {e}") from None
        runs = [PlannedRun(r["name"], r["base"], r["swept"], r["overrides"]) for r in plan["runs"]]
        return cls(Path(plan["sweep"]), plan["name"], runs, plan["parameters"], plan["description"])


def _text(v: Any) -> str:
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, float):
        return repr(v) if abs(v) >= 1e-4 or v == 0 else f"{v:g}"
    return str(v)


def _base_label(base: str) -> str:
    return Path(base).stem if base.endswith(".toml") else base


def run_name(swept: Mapping[str, Any]) -> str:
    """The directory name of a run: its swept values as key=value pairs joined by commas
    (a value's characters outside [A-Za-z0-9._+-] become _)."""
    parts = []
    for k, v in swept.items():
        value = _base_label(str(v)) if k == "base" else _text(v)
        parts.append(value if k == "base" else f"{k}={value}")
    return re.sub(r"[^A-Za-z0-9._+=,-]", "_", ",".join(parts))


def _overrides(table: Mapping[str, Any], where: str) -> dict[str, Any]:
    try:
        return _flatten(table)
    except CaseError as e:
        raise CaseError(f"{where}: {e}") from None


def _resolve_base(base: Any, where: str, folder: Path) -> str:
    if not isinstance(base, str) or not base:
        raise CaseError(f'{where}: base ({base!r}) must be a preset name (see `flumesph presets`) or a case file, e.g. base = "condition-3"')
    if base in PRESETS:
        return base
    path = Path(base) if Path(base).is_absolute() else folder / base
    if base.endswith(".toml") or path.exists():
        if not path.is_file():
            raise CaseError(f"{where}: base case file {path} does not exist")
        return str(path.resolve())
    try:
        Case.preset(base)
    except CaseError as e:  # the unknown-preset error with its suggestion
        raise CaseError(f"{where}: {e}") from None
    return base


def load_sweep(path: str | Path) -> Sweep:
    """The sweep of a sweep file, every run's case built and checked (CaseError naming the
    run and the field otherwise)."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as e:
        raise CaseError(f"cannot read sweep file {path}: {e.strerror}") from None
    try:
        data = tomllib.loads(decode_case_bytes(raw, str(path)))
    except tomllib.TOMLDecodeError as e:
        raise CaseError(f"{path}: malformed TOML: {e}") from None
    unknown = [k for k in data if k not in TOP_KEYS]
    if unknown:
        raise CaseError(f"{path}: unknown sweep key \"{unknown[0]}\"; a sweep file holds {', '.join(TOP_KEYS)} (case fields go in [set], [grid] or [[runs]])")
    if ("grid" in data) == ("runs" in data):
        raise CaseError(f"{path}: a sweep file needs exactly one of [grid] (every combination) and [[runs]] (a list of override sets)")
    folder = path.parent
    if not isinstance(data.get("set", {}), dict):
        raise CaseError(f"{path}: set must be a table [set] of case fields")
    common = _overrides(data.get("set", {}), f"{path}: [set]")
    base = data.get("base")
    planned: list[tuple[str | None, str, dict[str, Any]]] = []  # (name, base, swept)
    parameters: list[str] = []
    if "grid" in data:
        grid = data["grid"]
        if not isinstance(grid, dict) or not grid:
            raise CaseError(f'{path}: [grid] must be a table of case fields, each with a list of values, e.g. "numerics.dx" = [0.0015, 0.002]')
        axes = _overrides(grid, f"{path}: [grid]")
        for k, values in axes.items():
            if not isinstance(values, list) or not values:
                raise CaseError(f"{path}: [grid] {k} ({values!r}) must be a non-empty list of values, e.g. {k} = [{_text(values)}]")
        parameters = list(axes)
        if "base" not in axes and base is None:
            raise CaseError(f'{path}: base is missing: name the case the grid varies, e.g. base = "condition-3"')
        for combo in itertools.product(*axes.values()):
            swept = dict(zip(axes, combo))
            planned.append((None, swept.get("base", base), swept))
    else:
        runs = data["runs"]
        if not isinstance(runs, list) or not runs or not all(isinstance(r, dict) for r in runs):
            raise CaseError(f'{path}: runs must be a list of tables [[runs]], each of case fields, e.g. [[runs]] "numerics.dx" = 0.003')
        for i, r in enumerate(runs):
            r = dict(r)
            name = r.pop("name", None)
            run_base = r.pop("base", base)
            if run_base is None:
                raise CaseError(f'{path}: run {i + 1} has no base: give base = "…" at the top or in the run')
            if name is not None and (not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9._+=,-]+", name)):
                raise CaseError(f"{path}: run {i + 1}: name ({name!r}) must be a non-empty string of letters, digits and . _ + = , -")
            swept = _overrides(r, f"{path}: run {i + 1}")
            if "base" in r or run_base != base:
                swept = {"base": run_base, **swept}
            planned.append((name, run_base, swept))
            parameters += [k for k in swept if k not in parameters]
    for where, keys in ((f"{path}: [set]", common), *((f"{path}: run {name or run_name(swept) or i + 1}", swept) for i, (name, _, swept) in enumerate(planned))):
        if "numerics.threads" in keys:
            raise CaseError(f"{where}: numerics.threads is set by flumesph sweep --threads-per-run (each run's solver threads), not in the sweep file")
    out: list[PlannedRun] = []
    for i, (name, run_base, swept) in enumerate(planned):
        label = name or run_name(swept) or f"run-{i + 1:03d}"
        where = f"{path}: run {label}"
        resolved = _resolve_base(run_base, where, folder)
        overrides = {k: v for k, v in swept.items() if k != "base"}
        run = PlannedRun(label, resolved, swept, {**common, **overrides})
        try:
            run.case().to_dict()
        except CaseError as e:
            raise CaseError(f"{where}: {e}") from None
        out.append(run)
    names = [r.name for r in out]
    dup = next((n for n in names if names.count(n) > 1), None)
    if dup is not None:
        raise CaseError(f"{path}: two runs are named {dup}: give each [[runs]] its own name")
    return Sweep(path, str(data.get("name", path.stem)), out, parameters, str(data.get("description", "")))


# the work of one run, on a worker -------------------------------------------------------
def _same_case(directory: Path, case: Case) -> bool:
    try:
        stored = Case.from_toml(directory / "case.toml").to_dict()
    except CaseError:
        return False
    here = case.to_dict()
    for d in (stored, here):
        d.get("numerics", {}).pop("threads", None)
    return stored == here


def run_one(name: str, base: str, overrides: Mapping[str, Any], directory: str, threads: int) -> dict[str, Any]:
    """Runs (or resumes, or skips when finished) one run of a sweep in `directory`; returns
    its record: name, status (completed, unstable, failed, interrupted), error, summary,
    skipped (finished before), resumed (from a checkpoint), host, wall_s. Never raises for a failure of the run itself."""
    t0 = time.perf_counter()
    d = Path(directory)
    record: dict[str, Any] = {"name": name, "status": "failed", "error": None, "summary": None, "skipped": False, "resumed": False, "host": os.uname().nodename}
    sim = None
    try:
        case = Case.load(base).with_overrides({**overrides, "numerics.threads": threads})
        summary_path = d / "summary.json"
        if summary_path.exists() and _same_case(d, case):
            summary = json.loads(summary_path.read_text())
            if summary.get("status") == "completed":
                record.update(status="completed", skipped=True, summary=summary)
                return record
        has_checkpoint = (d / "checkpoint").is_dir() and any((d / "checkpoint").glob("checkpoint_*.npz"))
        if has_checkpoint:
            sim = Simulation.load(d, case=case)
            record["resumed"] = True
        else:
            sim = Simulation(case, out=d, force=True)
        sim.expected_wall_time()  # measured on the worker: summary.json's expected_wall_time_s
        record.update(status="completed", summary=sim.run())
    except KeyboardInterrupt:
        record.update(status="interrupted", error="interrupted", summary=sim.summary if sim is not None else None)
    except InstabilityError as e:
        record.update(status="unstable", error=str(e), summary=sim.summary if sim is not None else None)
    except Exception as e:  # recorded, so that the other runs go on
        record.update(status="failed", error=f"{type(e).__name__}: {e}", summary=sim.summary if sim is not None else None)
    finally:
        record["wall_s"] = time.perf_counter() - t0
    return record


# the table --------------------------------------------------------------------------------
def units_of(column: str) -> str:
    for suffix, unit in UNITS:
        if column.endswith(suffix):
            return unit
    return ""


def table(sweep: Sweep, records: Mapping[str, Mapping[str, Any]]):
    """One row per run (pandas DataFrame, index `run`): status, error, the swept values, the
    column model's U and the summary's numbers (with their confidence intervals)."""
    import pandas as pd

    rows = []
    for run in sweep.runs:
        rec = records.get(run.name, {})
        row: dict[str, Any] = {"run": run.name, "status": rec.get("status", "queued"), "error": rec.get("error"), "resumed": bool(rec.get("resumed", False)), "skipped": bool(rec.get("skipped", False))}
        case = run.case()
        for k in sweep.parameters:
            row[k] = _base_label(str(run.swept.get(k, run.base))) if k == "base" else run.swept.get(k, case[k])
        if case.sphere_bed and case["bed.drag"]:
            try:
                row["column_velocity_ms"] = solve_case(case).depth_averaged_velocity_ms
            except ValueError:
                row["column_velocity_ms"] = math.nan
        summary = rec.get("summary") or {}
        for k, v in summary.items():
            if k in ("case", "status", "error"):
                continue
            if isinstance(v, (int, float, bool, str)) or v is None:
                row[k] = math.nan if v is None else v
        if "column_velocity_ms" in row and isinstance(summary.get("depth_averaged_velocity_ms"), float):
            row["column_velocity_error_pct"] = 100.0 * (summary["depth_averaged_velocity_ms"] / row["column_velocity_ms"] - 1.0)
        row["directory"] = run.name
        rows.append(row)
    return pd.DataFrame(rows).set_index("run")


def write_tables(sweep: Sweep, records: Mapping[str, Mapping[str, Any]], out: Path) -> None:
    """DIR/sweep.csv (pandas) and DIR/sweep.nc (xarray, dimension `run`, units as
    attributes), written whole each time, through a temporary file."""
    import xarray as xr

    df = table(sweep, records)
    tmp = out / "sweep.csv.tmp"
    df.to_csv(tmp)
    tmp.replace(out / "sweep.csv")
    ds = xr.Dataset(coords={"run": ("run", df.index.to_numpy(dtype=str))})
    for col in df.columns:
        values = df[col]
        if values.dtype == object or values.dtype == bool:
            if values.map(lambda v: isinstance(v, bool)).all():
                data = values.to_numpy(dtype=np.int8)
            else:
                data = values.map(lambda v: "" if v is None or (isinstance(v, float) and math.isnan(v)) else str(v)).to_numpy(dtype=str)
        else:
            data = values.to_numpy()
        ds[col] = ("run", data)
        ds[col].attrs["units"] = units_of(col)
        if col in sweep.parameters:
            ds[col].attrs["long_name"] = f"swept: {col}"
    ds.attrs.update(sweep=str(sweep.path), name=sweep.name, description=sweep.description, parameters=",".join(sweep.parameters))
    tmp = out / "sweep.nc.tmp"
    ds.to_netcdf(tmp)
    tmp.replace(out / "sweep.nc")


def read_records(sweep: Sweep, out: Path) -> dict[str, dict[str, Any]]:
    """The records a former sweep into `out` left: each run directory's summary.json, the
    errors of DIR/sweep.csv for those without one."""
    import pandas as pd

    records: dict[str, dict[str, Any]] = {}
    old = pd.read_csv(out / "sweep.csv", index_col="run") if (out / "sweep.csv").exists() else None
    for run in sweep.runs:
        path = out / run.name / "summary.json"
        if path.exists():
            try:
                summary = json.loads(path.read_text())
            except json.JSONDecodeError:
                continue
            records[run.name] = {"status": summary.get("status"), "error": summary.get("error"), "summary": summary}
        elif old is not None and run.name in old.index and isinstance(old.loc[run.name, "error"], str):
            records[run.name] = {"status": old.loc[run.name, "status"], "error": old.loc[run.name, "error"], "summary": None}
    return records


# the client ---------------------------------------------------------------------------------
def available_cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def _soonest_share(case: Case) -> float:
    """The share of a run's flow time that time.stop = "converged" needs at the soonest (1 for
    a run that goes to time.t_end)."""
    if case["time.stop"] != "converged" or case["domain.kind"] != "flume":
        return 1.0
    t_end = end_time(case)
    return soonest_stop(case) / t_end if t_end > 0 else 1.0


def longest_first(runs: Sequence[PlannedRun], work: Mapping[str, float]) -> list[PlannedRun]:
    """The runs in the order a sweep starts them: the longest expected wall time first (ties
    in file order), so that on fewer workers than runs the last to start are the short ones
    and the workers finish close together."""
    return sorted(runs, key=lambda r: -work[r.name])


def plan_workers(workers: int | None, threads_per_run: int, cores: int | None = None) -> int:
    """Local cluster size: `workers` (default cores // threads_per_run); CaseError when
    workers × threads per run would oversubscribe the cores."""
    cores = cores or available_cores()
    if threads_per_run < 1:
        raise CaseError(f"--threads-per-run ({threads_per_run}) must be at least 1")
    if workers is None:
        workers = max(1, cores // threads_per_run)
    if workers < 1:
        raise CaseError(f"--workers ({workers}) must be at least 1")
    if workers * threads_per_run > cores:
        raise CaseError(
            f"--workers {workers} × --threads-per-run {threads_per_run} = {workers * threads_per_run} threads would oversubscribe the {cores} cores here; "
            f"use at most {max(1, cores // threads_per_run)} workers of {threads_per_run} thread(s)"
        )
    return workers


def run_sweep(
    sweep: Sweep,
    out: str | Path,
    *,
    scheduler: str | None = None,
    workers: int | None = None,
    threads_per_run: int = 1,
    progress: bool = True,
    log=sys.stderr,
) -> "Any":
    """Runs every run of `sweep` under `out` on Dask (a local cluster of `workers` processes,
    or the scheduler at `scheduler`) and returns the table (see `table`); the tables are
    rewritten as each run ends."""
    from distributed import Client, LocalCluster, wait

    out = Path(out)
    if out.exists() and not out.is_dir():
        raise OutputError(f"--out {out} is a file, not a directory for the sweep's runs")
    if scheduler is None:
        n = plan_workers(workers, threads_per_run)
    elif workers is not None:
        raise CaseError("--workers is for the local cluster; with --scheduler the workers are the ones started for that scheduler")
    if threads_per_run < 1:
        raise CaseError(f"--threads-per-run ({threads_per_run}) must be at least 1")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise OutputError(f"cannot make the sweep directory {out}: {e.strerror}") from None
    if scheduler is None:
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0", silence_logs=50)
        client = Client(cluster)
    else:
        cluster = None
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, ValueError, TypeError) as e:
            raise CaseError(f"--scheduler {scheduler}: cannot reach a Dask scheduler there ({e}); start one with `dask scheduler` and give its address, e.g. tcp://HOST:8786") from None
    sweep.write_plan(out)
    records = read_records(sweep, out)
    try:
        link = getattr(client, "dashboard_link", None)
        print(f"{sweep.name}: {len(sweep.runs)} runs on {'a local cluster of ' + str(len(client.scheduler_info()['workers'])) + ' workers' if cluster else 'the scheduler at ' + scheduler}"
              f" × {threads_per_run} thread(s) -> {out}" + (f"\ndashboard: {link}" if link else ""), file=log)
        cases = {r.name: r.case(threads_per_run) for r in sweep.runs}
        work = {name: estimate(c).wall_s for name, c in cases.items()}
        workers = max(1, len(client.scheduler_info()["workers"]))
        soonest = {name: work[name] * _soonest_share(c) for name, c in cases.items()}
        converging = " (time.stop = \"converged\": from about " + f"{sum(soonest.values()) / workers / 60:.0f} min)" if soonest != work else ""
        print(f"expected: about {sum(work.values()) / workers / 60:.0f} min of wall time over {workers} worker(s){converging} (at the benchmark throughput of resources.py; "
              "each run measures its own on its worker, summary.json expected_wall_time_s)", file=log)
        futures = {}
        order = longest_first(sweep.runs, work)
        for rank, r in enumerate(order):
            # Dask starts the highest priority first: the longest runs, so the workers' queues end together
            fut = client.submit(run_one, r.name, r.base, r.overrides, str((out / r.name).resolve()), threads_per_run,
                                key=f"flumesph-run-{r.name}-{time.time_ns()}", pure=False, priority=len(order) - rank)
            futures[fut] = r.name
        pending = set(futures)
        bar = None
        if progress:
            from tqdm import tqdm

            bar = tqdm(total=sum(work.values()), unit="s", unit_scale=False, bar_format="{desc} |{bar}| ETA {remaining}", file=log, dynamic_ncols=True)
        done = failed = 0
        last_write = 0.0
        while pending:
            try:
                finished, pending = wait(pending, timeout=1.0, return_when="FIRST_COMPLETED")
            except TimeoutError:  # none ended within the second: refresh the line
                finished = set()
            for fut in finished:
                name = futures[fut]
                try:
                    rec = fut.result()
                except Exception as e:  # a killed worker (KilledWorker) or a lost connection
                    rec = {"name": name, "status": "failed", "error": f"{type(e).__name__}: {e}", "summary": None}
                records[name] = rec
                if rec["status"] == "completed":
                    done += 1
                else:
                    failed += 1
                    print(f"\n{name}: {rec['status']}: {rec['error']}", file=log)
                if bar is not None:
                    bar.update(work[name])
            if finished or time.perf_counter() - last_write > 30.0:
                write_tables(sweep, records, out)
                last_write = time.perf_counter()
            if bar is not None:
                try:
                    processing = {k for keys in client.processing().values() for k in keys}
                except Exception:
                    processing = set()
                running = sum(1 for f in pending if f.key in processing)
                bar.set_description_str(f"queued {len(pending) - running}, running {running}, done {done}, failed {failed}", refresh=True)
        if bar is not None:
            bar.close()
    except KeyboardInterrupt:
        write_tables(sweep, records, out)
        raise
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    write_tables(sweep, records, out)
    return table(sweep, records)


def is_sweep_directory(directory: str | Path) -> bool:
    return (Path(directory) / Sweep.PLAN).is_file() and not (Path(directory) / "case.toml").exists()
