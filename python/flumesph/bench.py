"""`flumesph bench`: throughput of the solver on a named case, as particle-steps per
second for each thread count, with per-stage timings."""
from __future__ import annotations

import os
import platform
import time
from typing import Any

from .case import Case
from .simulation import PRECISION, Simulation


def bench(case: Case, steps: int = 500, threads: tuple[int, ...] = (1, 2), warmup: int = 20) -> dict[str, Any]:
    results: dict[str, Any] = {
        "case": case.name,
        "steps": steps,
        "precision": PRECISION,
        "cpu": platform.processor() or platform.machine(),
        "cpu_count": os.cpu_count(),
        "particle_steps_per_s": {},
        "ms_per_step": {},
        "stages_s": {},
    }
    for t in threads:
        sim = Simulation(case.with_overrides({"numerics.threads": t}))
        sim._solver.step(warmup)
        before = sim.stage_times()
        start = time.perf_counter()
        sim._solver.step(steps)
        elapsed = time.perf_counter() - start
        after = sim.stage_times()
        n = sim.n_fluid + sim.n_wall
        results["n_particles"] = n
        results["n_fluid"] = sim.n_fluid
        results["particle_steps_per_s"][str(t)] = n * steps / elapsed
        results["ms_per_step"][str(t)] = 1e3 * elapsed / steps
        stages = {k: after[k] - before[k] for k in after if k != "neighbour_builds"}
        stages["other"] = elapsed - sum(stages.values())
        stages["neighbour_builds"] = after["neighbour_builds"] - before["neighbour_builds"]
        results["stages_s"][str(t)] = stages
    return results
