"""`Simulation`: runs a case's solver and calls samplers, writers and the progress bar on
their schedules. The Python layer never loops over particles; the core does."""
from __future__ import annotations

import contextlib
import math
import shutil
import signal
import threading
import time as _time
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from . import _core
from .analysis import fluctuations
from .case import Case
from .checkpoint import read_latest, write_checkpoint
from .column import end_time, min_window, solve_case, soonest_stop, statistics_start
from .errors import CaseError, CheckpointError, InstabilityError, OutputError
from .output import prepare_run_directory, profiles_csv, pvd_text, RunLock, TimeSeries, vtp_bytes, write_atomic, write_json, write_netcdf_atomic
from .resources import check_fits
from .statistics import FlumeStatistics
from .surface import SurfaceGauges



def core_initial(case: Case) -> dict[str, Any]:
    """The initial velocity as the core reads it (geometry::InitialVelocity)."""
    v = case["initial.velocity"]
    if v == "rest":
        return {"kind": "rest"}
    if v == "column":
        col = solve_case(case)
        return {"kind": "profile", "y": col.y_m.tolist(), "u": col.u_ms.tolist()}
    if v == "profile":
        return {"kind": "profile", "y": case["initial.profile_y"], "u": case["initial.profile_u"]}
    dx = case["numerics.dx"]
    length = max(1, round(case["domain.length"] / dx)) * dx  # as laid out
    if v == "taylor-green":
        return {"kind": "taylor-green", "u": case["initial.speed"], "length": length}
    if v == "standing-wave":
        return {"kind": "standing-wave", "amplitude": case["initial.wave_amplitude"], "wavelength": length, "depth": case["domain.depth"], "gravity": case["domain.gravity"]}
    return {"kind": "uniform", "u": float(v)}


class Simulation:
    """One run of a case. `out` (optional) is the run directory; an existing non-empty
    directory is refused unless `force=True`."""

    def __init__(self, case: Case, out: str | Path | None = None, *, force: bool = False, _resume: bool = False, _lock: RunLock | None = None):
        self.case = case
        self.resume_warnings: list[str] = []  # checkpoints skipped by `load`, as one line each
        self.estimate = check_fits(case)
        self._initial = core_initial(case)
        self._solver = _core.Solver(case.to_dict(), self._initial)  # the core reads the schema's sections (crates/flumesph-core/src/case.rs)
        self.expected_wall_s: float | None = None  # set by `expected_wall_time`
        self.expected_soonest_wall_s: float | None = None  # the same to the soonest converged stop
        self.stop_reason: str | None = None  # set by `run`: "converged" or "t_end"
        self.out = Path(out) if out is not None else None
        self.timeseries = TimeSeries()
        self.status = "created"
        self.error: str | None = None  # what stopped the run, where status is "unstable" or "failed"
        self.wall_time_s = 0.0
        self._snapshots: list[tuple[float, str]] = []
        # σ the surface gauges read on still water at this Δx (m), set when a run completes
        self.still_sigma: float | None = None
        self.statistics = FlumeStatistics(case) if case["domain.kind"] == "flume" else None
        self.gauges = SurfaceGauges(case) if self.statistics is not None and case["surface.gauges"] else None
        # output schedule: next simulated times of each output (saved in checkpoints)
        self._next = {
            "snap": self.time,
            "ts": self.time,
            "stat": self.time if self.statistics is not None else math.inf,
            "surf": self.statistics.start if self.gauges is not None else math.inf,
        }
        self._last_checkpoint = _time.perf_counter()
        self._lock = _lock
        if self.out is not None and not _resume:
            self._prepare_out(force)

    # run directory lock -------------------------------------------------------------------
    def close(self) -> None:
        """Lets go of the run directory (its lock is held from construction until `run()`
        returns, and again while `run()` runs), so another Simulation may load it."""
        if self._lock is not None:
            self._lock.release()

    def __enter__(self) -> "Simulation":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # checkpoints ------------------------------------------------------------------------
    CHECKPOINT_KEEP = 2

    def state_dict(self) -> dict[str, Any]:
        """Everything a resume needs: the core's state (bytes), the output schedule, the
        wall time, and the state of the time series, the snapshot list, the statistics and
        the gauges."""
        return {
            "core": self._solver.save_state(),
            "steps": self.steps,
            "next": dict(self._next),
            "wall_time_s": self.wall_time_s,
            "snapshots": [list(s) for s in self._snapshots],
            "still_sigma": self.still_sigma,
            "timeseries": self.timeseries.state_dict(),
            "statistics": None if self.statistics is None else self.statistics.state_dict(),
            "gauges": None if self.gauges is None else self.gauges.state_dict(),
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self._solver.load_state(state["core"])
        self._next = {k: float(v) for k, v in state["next"].items()}
        self.wall_time_s = state["wall_time_s"]
        self._snapshots = [(float(t), str(n)) for t, n in state["snapshots"]]
        self.still_sigma = state.get("still_sigma")
        self.timeseries.load_state_dict(state["timeseries"])
        if self.statistics is not None and state.get("statistics") is not None:
            self.statistics.load_state_dict(state["statistics"])
        if self.gauges is not None and state.get("gauges") is not None:
            self.gauges.load_state_dict(state["gauges"])
        self.status = "resumed"

    def checkpoint(self) -> Path | None:
        """Writes DIR/checkpoint/checkpoint_<steps>.npz (temporary file, flush, rename)
        holding the solver state and every accumulator, and keeps the last two. Returns
        its path (None without a run directory)."""
        if self.out is None:
            return None
        path = write_checkpoint(self, self.out / "checkpoint", keep=self.CHECKPOINT_KEEP)
        self._last_checkpoint = _time.perf_counter()
        return path

    # Fields that may change when a run is resumed: they do not touch the state already
    # computed (every thread count gives the same bits, so the thread settings are free too,
    # and so is the pair loop's instruction set: the same bits in f64).
    RESUMABLE_CHANGES = ("time.t_end", "output.snapshot_interval", "output.timeseries_interval", "output.checkpoint_interval", "numerics.threads", "numerics.adaptive_threads", "numerics.pair_loop")

    @classmethod
    def load(cls, directory: str | Path, *, case: Case | None = None, overrides: Mapping[str, Any] | None = None) -> "Simulation":
        """The Simulation of run directory `directory` at its last readable checkpoint;
        `run()` continues it, with outputs in the same directory. The case is the one in
        its case.toml, or `case` if given, with `overrides` (same keys as --set) on top;
        only RESUMABLE_CHANGES may differ from the stored case (CaseError otherwise), and a
        changed case is written to case.toml. A newer checkpoint that cannot be read is
        skipped for the older one and named in `resume_warnings`."""
        directory = Path(directory)
        if not (directory / "case.toml").exists():
            raise CheckpointError(f"{directory} is not a run directory (no case.toml)")
        lock = RunLock(directory).acquire()
        try:
            stored = Case.from_toml(directory / "case.toml")
            asked = case if case is not None else stored
            if overrides:
                asked = asked.with_overrides(overrides)
            changed = [k for k in stored.changed_fields(asked) if k not in cls.RESUMABLE_CHANGES]
            if changed:
                k = changed[0]
                raise CaseError(
                    f"--resume: {directory} holds a run of a different case ({k} = {stored[k]!r} there, {asked[k]!r} asked); "
                    f"only {', '.join(cls.RESUMABLE_CHANGES)} may change on resume"
                )
            # temporary files of writes cut short by a kill (the real files are complete or absent)
            for stale in [*directory.glob(".*.tmp"), *directory.glob("snapshots/.*.tmp")]:
                stale.unlink(missing_ok=True)
            (directory / "snapshots").mkdir(exist_ok=True)  # a user may have deleted the snapshots to save space
            # built for the case asked: it differs from the stored one only in what a resume may
            # change, and the checkpoint restores the state and the output schedule
            sim = cls(asked, out=directory, _resume=True, _lock=lock)
            _, sim.resume_warnings = read_latest(sim, directory / "checkpoint")
            if asked != stored:
                write_atomic(directory / "case.toml", asked.to_toml())
        except BaseException:
            lock.release()
            raise
        return sim

    # run directory --------------------------------------------------------------------
    def _prepare_out(self, force: bool) -> None:
        out = self.out
        assert out is not None
        prepare_run_directory(out)
        self._lock = RunLock(out).acquire()
        try:
            entries = [e for e in out.iterdir() if e.name != RunLock.NAME]
            if entries:
                if not force:
                    raise OutputError(f"run directory {out} already exists and is not empty; pass --force (force=True) to overwrite it, or choose another --out")
                for e in entries:
                    shutil.rmtree(e) if e.is_dir() and not e.is_symlink() else e.unlink()
            (out / "snapshots").mkdir(exist_ok=True)
            write_atomic(out / "case.toml", self.case.to_toml())
        except OSError as e:
            self._lock.release()
            if isinstance(e, OutputError):
                raise
            raise OutputError(f"cannot prepare run directory {out}: {e.strerror or e}") from None

    # state ------------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """Simulated time, s."""
        return self._solver.time

    @property
    def steps(self) -> int:
        return self._solver.steps

    @property
    def dt(self) -> float:
        return self._solver.dt

    @property
    def n_fluid(self) -> int:
        return self._solver.n_fluid

    @property
    def n_wall(self) -> int:
        return self._solver.n_wall

    def particles(self) -> dict[str, np.ndarray]:
        """Copies of x, y (m), u, v (m/s), rho (kg/m³), p (Pa), mass (kg), is_wall, id,
        nu_t (m²/s), tau_xy (SPS stress, Pa), div_r (∇·r, -)."""
        return self._solver.particles()

    def probe(self, x, y) -> dict[str, np.ndarray]:
        """Shepard-interpolated u, v (m/s), p (Pa), rho (kg/m³), tau_xy (total shear
        stress, Pa), nu_t (m²/s), plus the kernel sum `shepard` and ∇·r at points (m)."""
        x = np.ascontiguousarray(np.atleast_1d(np.asarray(x, dtype=np.float64)))
        y = np.ascontiguousarray(np.atleast_1d(np.asarray(y, dtype=np.float64)))
        x, y = np.broadcast_arrays(x, y)
        return self._solver.probe(np.ascontiguousarray(x), np.ascontiguousarray(y))

    def diagnostics(self) -> dict[str, Any]:
        return self._solver.diagnostics()

    def stage_times(self) -> dict[str, float]:
        return self._solver.stage_times()

    # stepping ---------------------------------------------------------------------------
    def advance_to(self, t: float) -> None:
        """Steps until the simulated time reaches t (s); the last step is not shortened,
        so `time` may pass t by less than one Δt. Writes nothing."""
        start = _time.perf_counter()
        self._in_core = True
        try:
            if self._stop_requested:
                raise KeyboardInterrupt
            self._solver.advance_to(float(t))
        finally:
            self._in_core = False
            self.wall_time_s += _time.perf_counter() - start

    _in_core = False
    _stop_requested = False

    @contextlib.contextmanager
    def _stop_safely(self):
        """During run(): Ctrl-C and SIGTERM stop the run only between two solver steps.
        A signal that arrives while outputs are being written is held until they are done,
        so a checkpoint never captures half-finished output bookkeeping."""
        if threading.current_thread() is not threading.main_thread():
            yield
            return

        def handler(signum, frame):
            self._stop_requested = True
            if self._in_core:
                raise KeyboardInterrupt

        old = {sig: signal.signal(sig, handler) for sig in (signal.SIGINT, signal.SIGTERM)}
        try:
            yield
        finally:
            for sig, h in old.items():
                signal.signal(sig, h)
            self._stop_requested = False

    def expected_wall_time(self, probe_s: float | None = None) -> dict[str, float] | None:
        """How long the rest of the run should take on this machine, measured rather than
        assumed: a throwaway solver of the same case and start is stepped for about `probe_s`
        of wall time (the median of four segments), and its particle-steps per second and Δt give the steps left to
        time.t_end (the cap, under time.stop = "converged") and their wall time; a flume with
        surface gauges adds its still-tank noise-floor run (`still_tank_sigma`) at the same
        rate, and the samplers' 1.2 % (docs/performance.md, "A run's time outside the
        solver"), and 3 s of tables, summary and imports. `probe_s` None: 2 % of the case-only
        estimate (resources.estimate), within 0.3-3 s. Returns the parts, s; `expected_wall_s`
        keeps the total for summary.json. None if the probe blows up: the run itself then
        reports the instability, with its outputs."""
        try:
            return self._expected_wall_time(probe_s)
        except InstabilityError:
            return None

    def _expected_wall_time(self, probe_s: float | None) -> dict[str, float]:
        if probe_s is None:
            probe_s = min(3.0, max(0.3, 0.02 * self.estimate.wall_s))
        probe = _core.Solver(self.case.to_dict(), self._initial)
        n = probe.n_fluid + probe.n_wall
        probe.step(10)  # the first neighbour list and the pools
        k, elapsed = 10, 0.0
        while elapsed < probe_s / 4 and k < 100_000:  # a segment of about a quarter of probe_s
            start = _time.perf_counter()
            probe.step(k)
            elapsed = _time.perf_counter() - start
            if elapsed < probe_s / 4:
                k *= 2
        rates = []
        for _ in range(4):  # the median of four such segments
            start = _time.perf_counter()
            probe.step(k)
            rates.append(n * k / (_time.perf_counter() - start))
        rate = float(np.median(rates))
        dt = probe.dt
        steps = max(0.0, end_time(self.case) - self.time) / dt
        stepping = n * steps / rate
        still = 0.0
        if self.gauges is not None and self.still_sigma is None:
            # the same flume cut to its still tank's length
            share = max(0.06, 20 * self.case["numerics.dx"]) / self.case["domain.length"]
            still = share * n * (STILL_TANK_DURATION_S / dt) / rate
        total = 1.012 * stepping + still + 3.0
        self.expected_wall_s = total
        out = {"total_s": total, "stepping_s": stepping, "still_tank_s": still, "particle_steps_per_s": rate, "dt_s": dt, "steps": steps}
        if self.case["time.stop"] == "converged" and self.statistics is not None:
            # the soonest the rule can end it (column.soonest_stop; a window already open counts from its start)
            t_end = end_time(self.case)
            opened = self.statistics.start if math.isfinite(self.statistics.start) else None
            soonest = soonest_stop(self.case) if opened is None else min(t_end, opened + min_window(self.case))
            soonest = max(self.time, soonest)
            share = (soonest - self.time) / (t_end - self.time) if t_end > self.time else 0.0
            out.update(soonest_stop_s=soonest, soonest_total_s=1.012 * stepping * share + still + 3.0)
            self.expected_soonest_wall_s = out["soonest_total_s"]
        return out

    def _schedules(self, t_end: float) -> list[tuple[str, float, Any]]:
        """(name in the saved schedule `_next`, interval in simulated s, action), in the
        order they run when due at the same time: samplers before writers."""
        out = [
            ("ts", self.case["output.timeseries_interval"] or t_end / 500, self._timeseries_row),
            ("snap", self.case["output.snapshot_interval"] or t_end / 20, self._snapshot),
        ]
        if self.gauges is not None:
            out.insert(0, ("surf", self.case["surface.interval"], lambda: self.gauges.sample(self)))
        if self.statistics is not None:
            out.insert(0, ("stat", self.case["statistics.interval"], self._sample_statistics))
        return out

    def _sample_statistics(self) -> None:
        opened = math.isfinite(self.statistics.start)
        self.statistics.sample(self)
        if not opened and math.isfinite(self.statistics.start) and self.gauges is not None:
            # statistics.start = "steady" has just opened the window: the gauges start with it
            self._next["surf"] = self.statistics.start

    def run(self, progress: bool = False) -> dict[str, Any]:
        """Runs to time.t_end with the output schedule; returns the summary. On Ctrl-C or
        a blow-up the outputs so far are written before the exception propagates."""
        t_end = end_time(self.case)
        ck_dt = self.case["output.checkpoint_interval"]
        schedules = self._schedules(t_end)
        nxt = self._next
        if self.out is not None:
            self._lock = (self._lock or RunLock(self.out)).acquire()
        bar = _progress_bar(t_end, self.time) if progress else None
        last_flush = _time.perf_counter()
        self.status, self.error = "running", None
        self.stop_reason = None
        reached_end = False
        # time.stop = "converged": the stop rule, checked every 5 statistics samples
        until_converged = self.case["time.stop"] == "converged" and self.statistics is not None
        check_every = 5 * self.case["statistics.interval"]
        next_check = self.time
        conv: dict[str, Any] | None = None
        try:
            with self._stop_safely():
                while True:
                    for name, interval, action in schedules:
                        if self.time >= nxt[name]:
                            action()
                            while nxt[name] <= self.time:
                                nxt[name] += interval
                    if until_converged and self.time >= next_check:
                        next_check = self.time + check_every
                        conv = self.statistics.convergence()
                    if bar is not None:
                        bar.n = min(self.time, t_end)
                        rate = self.steps / self.wall_time_s if self.wall_time_s > 0 else 0.0
                        text = f"{self.steps} steps, {rate:,.0f} steps/s"
                        if until_converged and not math.isfinite(self.statistics.start):
                            text += ", window opens when U is steady"
                        elif conv is not None and math.isfinite(conv["u95_fraction"]):
                            tol = self.case["statistics.tolerance"]
                            text += f", U ±{100 * conv['u95_fraction']:.2f} % (stop at ±{100 * tol:.2f} %)"
                            # the interval narrows as window^-½: the window it needs, at this run's
                            # pace, and never less than the minimum window
                            more = max(conv["window_s"] * ((conv["u95_fraction"] / tol) ** 2 - 1.0), min_window(self.case) - conv["window_s"])
                            pace = self.time / self.wall_time_s if self.wall_time_s > 0 else 0.0
                            if more > 0 and pace > 0:
                                text += f", ~{more / pace / 60:.1f} min to go"
                        bar.set_postfix_str(text, refresh=False)
                        bar.refresh()
                    if conv is not None and conv["converged"]:
                        self.stop_reason = "converged"
                        break
                    if self.time >= t_end:
                        self.stop_reason = "t_end"
                        break
                    # All outputs due at this time are done: a consistent point to save.
                    if self.out is not None and _time.perf_counter() - self._last_checkpoint >= ck_dt:
                        self.checkpoint()
                    self.advance_to(min(*(nxt[name] for name, _, _ in schedules), t_end))
                    if self.out is not None and _time.perf_counter() - last_flush > 10.0:
                        self._write_tables()
                        last_flush = _time.perf_counter()
            reached_end = True
        except KeyboardInterrupt:
            # The core stops between two steps, so the state is consistent: save it before
            # _finish adds the closing time-series row (a file output, not run state).
            self.status = "interrupted"
            self.checkpoint()
            self._finish()
            raise
        except InstabilityError as e:
            self.status, self.error = "unstable", str(e)
            self._finish()
            raise
        except Exception as e:
            # any other stop (a refused input found mid-run, a full disk): the summary says
            # so, not "running"
            self.status, self.error = "failed", f"{type(e).__name__}: {e}"
            try:
                self._finish()
            except Exception:
                pass
            raise
        finally:
            if bar is not None:
                bar.close()
            if not reached_end and self._lock is not None:
                self._lock.release()
        self.status = "completed"
        if self.gauges is not None and len(self.gauges.t) >= 10 and self.still_sigma is None:
            self.still_sigma = still_tank_sigma(self.case)
        if self._snapshots and self._snapshots[-1][0] != self.time:
            self._snapshot()
        try:
            self._finish()
            self.checkpoint()  # the final state, so a finished run can be extended (--resume with a later time.t_end)
        finally:
            if self._lock is not None:
                self._lock.release()
        return self.summary

    # outputs ----------------------------------------------------------------------------
    def _timeseries_row(self) -> None:
        diag = dict(self.diagnostics())
        if self.statistics is not None:
            diag["depth_averaged_velocity_ms"], diag["surface_elevation_m"] = self.statistics.measure(self.particles())
        else:
            diag["depth_averaged_velocity_ms"], diag["surface_elevation_m"] = diag["mean_u_ms"], float("nan")
        self.timeseries.add(diag)

    def profiles(self) -> dict[str, np.ndarray] | None:
        """Time-averaged profiles over the statistics window (flume), with the 1D column
        model's u at the same heights as `column_u_ms` (NaN where it does not apply)."""
        if self.statistics is None:
            return None
        prof = self.statistics.profiles()
        if prof is None:
            return None
        try:
            col = solve_case(self.case)
            prof["column_u_ms"] = np.interp(prof["y_m"], col.y_m, col.u_ms, right=np.nan)
        except (ValueError, RuntimeError):
            prof["column_u_ms"] = np.full_like(prof["y_m"], np.nan)
        return prof

    def _snapshot(self) -> None:
        if self.out is None:
            return
        name = f"particles_{len(self._snapshots):06d}.vtp"
        write_atomic(self.out / "snapshots" / name, vtp_bytes(self.particles(), self.time))
        self._snapshots.append((self.time, name))
        # the time index lists the snapshots that are there (earlier ones may have been deleted)
        kept = [(t, n) for t, n in self._snapshots if (self.out / "snapshots" / n).exists()]
        write_atomic(self.out / "snapshots" / "particles.pvd", pvd_text(kept))

    def _write_tables(self) -> None:
        if self.out is None:
            return
        write_atomic(self.out / "timeseries.csv", self.timeseries.csv())
        write_json(self.out / "summary.json", self.summary)
        prof = self.profiles()
        if prof is not None:
            write_atomic(self.out / "profiles.csv", profiles_csv(prof))
        ds = self.statistics.dataset() if self.statistics is not None else None
        if ds is not None:
            write_netcdf_atomic(self.out / "stats.nc", ds)
        if self.gauges is not None and self.gauges.t:
            write_netcdf_atomic(self.out / "surface.nc", self.gauges.dataset())

    def _finish(self) -> None:
        if self.out is not None:
            if not self.timeseries.rows or self.timeseries.rows[-1][1] != self.steps:
                self._timeseries_row()
            self._write_tables()

    @property
    def summary(self) -> dict[str, Any]:
        """The run's numbers (SI units in the key names); null where not computed."""
        n = self.n_fluid + self.n_wall
        out: dict[str, Any] = {
            "case": self.case.name,
            "status": self.status,
            "error": self.error,
            "n_fluid": self.n_fluid,
            "n_wall": self.n_wall,
            "steps": self.steps,
            "t_end_s": self.time,
            "wall_time_s": self.wall_time_s,
            # the estimate printed before the run (`expected_wall_time`; null if not made)
            "expected_wall_time_s": self.expected_wall_s,
            # under time.stop = "converged": the same estimate to the soonest the rule can end it
            # (null otherwise); the run's wall time is expected between the two
            "expected_soonest_wall_time_s": self.expected_soonest_wall_s,
            "particle_steps_per_s": n * self.steps / self.wall_time_s if self.wall_time_s > 0 else None,
            "threads": self._solver.threads,
            "active_threads": self._solver.active_threads,
            # steps on the adaptive pool's single-thread fallback since the start or the resume
            "fallback_steps": self._solver.fallback_steps,
            "precision": self.case["numerics.precision"],
            "pair_loop": _core.pair_loop(self.case["numerics.precision"], self.case["numerics.pair_loop"]),
            "integrator": self.case["numerics.integrator"],
            "boundary": self.case["numerics.boundary"],
            "density_diffusion": self.case["numerics.density_diffusion"],
            "stop": self.case["time.stop"],
            # why the run ended: "converged" (time.stop = "converged" met), "t_end" (the
            # end, or the cap reached unconverged), null while running or if stopped otherwise
            "stop_reason": self.stop_reason,
            "converged": None,
            "statistics_start_s": None,
            "depth_averaged_velocity_ms": None,
            "water_depth_mm": None,
            "surface_sigma_mm": None,
            "bed_shear_stress_pa": None,
            "fitted_ks_mm": None,
            "velocity_msep_pct": None,
            "steady_time_s": None,
            "mls_fallbacks": self._solver.mls_fallbacks,
        }
        if self.statistics is not None:
            out.update(self.statistics.summary())
            if self.gauges is not None and len(self.gauges.t) >= 2:
                out.update(self.gauges.summary(self.still_sigma))
        else:
            start = statistics_start(self.case)
            t = self.timeseries.column("time_s") if self.timeseries.rows else np.array([])
            u = self.timeseries.column("depth_averaged_velocity_ms") if self.timeseries.rows else np.array([])
            window = t >= start
            out["statistics_start_s"] = start
            out["depth_averaged_velocity_ms"] = float(np.mean(u[window])) if window.any() else None
        ref_u = self.case["reference.mean_velocity"]
        if ref_u > 0 and out["depth_averaged_velocity_ms"] is not None:
            out["reference_velocity_ms"] = ref_u
            out["velocity_error_pct"] = 100.0 * (out["depth_averaged_velocity_ms"] / ref_u - 1.0)
        ref_s = self.case["reference.surface_sigma"]
        if ref_s > 0 and out["surface_sigma_mm"] is not None:
            out["reference_surface_sigma_mm"] = 1e3 * ref_s
        ref_h = self.case["reference.depth"]
        if ref_h > 0 and out["water_depth_mm"] is not None:
            out["reference_depth_mm"] = 1e3 * ref_h
            out["depth_error_pct"] = 100.0 * (out["water_depth_mm"] / (1e3 * ref_h) - 1.0)
        return out


def _progress_bar(t_end: float, t0: float):
    from tqdm import tqdm

    return tqdm(
        total=t_end,
        initial=t0,
        unit="s",
        unit_scale=False,
        bar_format="{l_bar}{bar}| t = {n:.3f}/{total:.3f} s [{elapsed}<{remaining}{postfix}]",
        dynamic_ncols=True,
    )


STILL_TANK_DURATION_S = 0.2


def still_tank_sigma(case) -> float | None:
    """σ (m) that these gauges read on still water: the case's flume at rest, level, without
    bed drag or forcing, 0.06 m (at least 20 Δx) long, with the same Δx, depth and numerics,
    sampled every 5 ms over STILL_TANK_DURATION_S. That is the floor set by the lattice and the
    ∇·r search resolution (0.004-0.005 mm at Δx 1.5-3 mm). None for other domain kinds."""
    if case["domain.kind"] != "flume":
        return None
    dx = case["numerics.dx"]
    length = max(0.06, 20 * dx)
    still = case.with_overrides({
        "domain.length": length, "domain.slope": 0.0, "initial.velocity": "rest", "bed.drag": False, "bed.model": "drag",
        "body_force.x": 0.0, "body_force.y": 0.0, "time.t_end": STILL_TANK_DURATION_S, "statistics.start": 0.0,
        "surface.x_start": "auto", "surface.x_end": "auto", "surface.spacing": min(case["surface.spacing"], length / 10),
    })
    sim = Simulation(still)
    gauges = SurfaceGauges(still)
    for t in np.arange(0.02, STILL_TANK_DURATION_S + 1e-9, 0.005):
        sim.advance_to(float(t))
        gauges.sample(sim)
    return float(fluctuations(gauges.array()).std())
