"""`flumesph bench`: throughput of the solver on a named case, as particle-steps per
second for each thread count, with per-stage timings.

Each thread count runs a warm-up, then `repeats` timed segments of `steps` steps on the
same simulation. `particle_steps_per_s` is the best segment (the least disturbed by other
work on a shared machine: the usual convention for throughput), and
`particle_steps_per_s_median` the median, so the spread is visible.

`run_path_particle_steps_per_s` times one more segment of the same length through
`Simulation.advance_to`, the path `flumesph run` takes (a time target, and the 100 ms slices
between signal checks that the thread pool's measurements must survive). It should sit
within the spread of the rest. A large gap means that runs lose time the bench's
`step(n)` does not see, such as thread-pool trials that never complete under those slices
(docs/performance.md, "How it is measured")."""
from __future__ import annotations

import os
import platform
import statistics
import time
from typing import Any

from ._core import CPU_PAIR_LOOPS, pair_loop
from .case import Case
from .simulation import Simulation


def cpu_model() -> str:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def bench(case: Case, steps: int = 500, threads: tuple[int, ...] = (1, 2), warmup: int = 20, repeats: int = 3) -> dict[str, Any]:
    results: dict[str, Any] = {
        "case": case.name,
        "steps": steps,
        "repeats": repeats,
        "precision": case["numerics.precision"],
        "pair_loop": pair_loop(case["numerics.precision"], case["numerics.pair_loop"]),
        "cpu_pair_loops": CPU_PAIR_LOOPS,
        "integrator": case["numerics.integrator"],
        "boundary": case["numerics.boundary"],
        "density_diffusion": case["numerics.density_diffusion"],
        "sound_speed_ms": case["fluid.sound_speed"],
        "cpu": cpu_model(),
        "cpu_count": os.cpu_count(),
        "particle_steps_per_s": {},
        "particle_steps_per_s_median": {},
        "ms_per_step": {},
        "active_threads": {},
        "fallback_steps": {},
        "run_path_particle_steps_per_s": {},
        "stages_s": {},
    }
    for t in threads:
        sim = Simulation(case.with_overrides({"numerics.threads": t}))
        sim._solver.step(warmup)
        n = sim.n_fluid + sim.n_wall
        best: tuple[float, dict[str, float]] | None = None
        rates = []
        for _ in range(repeats):
            before = sim.stage_times()
            start = time.perf_counter()
            sim._solver.step(steps)
            elapsed = time.perf_counter() - start
            after = sim.stage_times()
            rates.append(n * steps / elapsed)
            stages = {k: after[k] - before[k] for k in after if k != "neighbour_builds"}
            stages["other"] = elapsed - sum(stages.values())
            stages["neighbour_builds"] = after["neighbour_builds"] - before["neighbour_builds"]
            if best is None or elapsed < best[0]:
                best = (elapsed, stages)
        assert best is not None
        results["n_particles"] = n
        results["n_fluid"] = sim.n_fluid
        results["particle_steps_per_s"][str(t)] = max(rates)
        results["particle_steps_per_s_median"][str(t)] = statistics.median(rates)
        results["ms_per_step"][str(t)] = 1e3 * best[0] / steps
        results["stages_s"][str(t)] = best[1]
        s0, start = sim.steps, time.perf_counter()
        sim.advance_to(sim.time + steps * sim.dt)
        results["run_path_particle_steps_per_s"][str(t)] = n * (sim.steps - s0) / (time.perf_counter() - start)
        results["active_threads"][str(t)] = sim._solver.active_threads
        results["fallback_steps"][str(t)] = sim._solver.fallback_steps
    return results
