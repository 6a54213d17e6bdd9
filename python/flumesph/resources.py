"""What a case will ask of the machine, estimated from the case alone before anything is
allocated: particles, memory, steps and wall time. `Simulation` refuses a case whose
memory cannot fit; the command line warns when a run will take more than a day."""
from __future__ import annotations

import math
import os
import resource
from dataclasses import dataclass

from .case import Case
from .column import end_time
from .errors import CaseError

# Peak address space the solver adds per particle (fluid + wall), bytes. Measured on
# condition 1 with mdbc (ghost nodes included), the column start and 1-2 threads:
# VmPeak grows by 0.92 kB per particle at 4.2·10⁵ particles (1.1 kB at 1.5·10⁵), the
# resident set by 0.60 kB (docs/user-guide.md, "How big a case fits").
BYTES_PER_PARTICLE = 1100.0
# What the solver adds whatever its size, bytes: 71 MB measured on one thread (pools,
# stacks), and each further thread reserves an allocator arena (VmSize +1.0 kB per
# particle at 1.5·10⁵ particles on two threads against one).
FIXED_BYTES = 100e6
BYTES_PER_EXTRA_THREAD = 160e6
# Throughput used for the wall-time estimate, by integrator (one force evaluation per Verlet
# step, two per predictor-corrector step): `flumesph bench --case condition-1` on one thread
# of the AMD EPYC VM in f64 (median of the best readings), validated (Verlet) 3.08·10⁶ and
# sphysics (predictor-corrector) 1.63·10⁶ particle-steps/s; a second thread adds 0.72 and
# 0.85 of that (5.30·10⁶ and 3.01·10⁶ on two; docs/performance.md).
PARTICLE_STEPS_PER_S = {"verlet": 3.1e6, "predictor-corrector": 1.6e6}
SECOND_THREAD_GAIN = {"verlet": 0.72, "predictor-corrector": 0.85}
DAY_S = 86400.0


@dataclass(frozen=True)
class Estimate:
    n_fluid: int
    n_wall: int
    dt_s: float  # the time step the CFL bound gives at rest, s
    steps: int
    memory_bytes: float
    threads: int
    wall_s: float  # at PARTICLE_STEPS_PER_S of its integrator

    @property
    def particles(self) -> int:
        return self.n_fluid + self.n_wall


def _cells(length: float, dx: float) -> int:
    return max(1, round(length / dx))


def particle_counts(case: Case) -> tuple[int, int]:
    """(fluid, wall) particles the core's geometry lays out for `case` (geometry.rs)."""
    dx, layers, kind = case["numerics.dx"], case["numerics.wall_layers"], case["domain.kind"]
    nx = _cells(case["domain.length"], dx)
    if kind == "flume":
        return nx * _cells(case["domain.depth"], dx), layers * nx
    if kind == "channel":
        return nx * _cells(case["domain.height"], dx), 2 * layers * nx
    ny = _cells(case["domain.height"], dx)
    fluid = sum(
        max(0, round(b["x"][1] / dx) - round(b["x"][0] / dx)) * max(0, round(b["y"][1] / dx) - round(b["y"][0] / dx))
        for b in case["domain.fluid_blocks"]
    )
    # per layer k (odd layers staggered by Δx/2): a bottom row of nx + k + 1 points and two
    # sides of ny + 1 points, one fewer each on odd layers; layer 0 shares its two corners
    wall = sum(nx + k + 1 - k % 2 + 2 * (ny + 1 - k % 2) for k in range(layers)) - 2
    return fluid, wall


def estimate(case: Case) -> Estimate:
    n_fluid, n_wall = particle_counts(case)
    h, c0, nu = case.h, case["fluid.sound_speed"], case["fluid.viscosity"]
    dt = case["numerics.cfl"] * h / c0
    if nu > 0:
        dt = min(dt, 0.125 * h * h / nu)
    steps = math.ceil(end_time(case) / dt)
    threads = case["numerics.threads"] or (os.cpu_count() or 1)
    integrator = case["numerics.integrator"]
    rate = PARTICLE_STEPS_PER_S[integrator] * (1.0 + SECOND_THREAD_GAIN[integrator] * (threads - 1))
    n = n_fluid + n_wall
    memory = FIXED_BYTES + BYTES_PER_EXTRA_THREAD * (threads - 1) + BYTES_PER_PARTICLE * n
    return Estimate(n_fluid, n_wall, dt, steps, memory, threads, n * steps / rate)


def available_memory() -> tuple[float, str]:
    """(bytes, what limits them): the least of the memory the kernel can still give
    (MemAvailable), a cgroup limit, and the address space an `ulimit -v` leaves."""
    limits: list[tuple[float, str]] = []
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    limits.append((1024.0 * int(line.split()[1]), "memory available on this machine"))
    except OSError:
        pass
    try:
        with open("/sys/fs/cgroup/memory.max") as f:
            text = f.read().strip()
        if text != "max":
            with open("/sys/fs/cgroup/memory.current") as f:
                used = int(f.read().strip())
            limits.append((float(int(text) - used), "memory left under this cgroup's limit"))
    except (OSError, ValueError):
        pass
    soft, _ = resource.getrlimit(resource.RLIMIT_AS)
    if soft != resource.RLIM_INFINITY:
        size = 0.0
        try:
            with open("/proc/self/status") as f:
                for line in f:
                    if line.startswith("VmSize:"):
                        size = 1024.0 * int(line.split()[1])
        except OSError:
            pass
        limits.append((float(soft) - size, "address space left under this process's limit (ulimit -v)"))
    if not limits:
        return math.inf, "no known limit"
    return min(limits)


def _gb(b: float) -> str:
    return f"{b / 1e9:.3g} GB"


def check_fits(case: Case) -> Estimate:
    """The case's estimate; a CaseError if its memory cannot fit in what is available."""
    est = estimate(case)
    avail, what = available_memory()
    if est.memory_bytes > avail:
        raise CaseError(
            f"numerics.dx ({case['numerics.dx']:g} m) lays out about {est.particles:.3g} particles, which need about "
            f"{_gb(est.memory_bytes)} of memory; {_gb(max(avail, 0.0))} is the {what}: "
            "make numerics.dx larger or the domain smaller"
        )
    return est


def long_run_warning(case: Case, est: Estimate, from_time: float = 0.0) -> str | None:
    """One line when the run from `from_time` (s) to its end will take more than a day at
    the measured throughput."""
    left = max(0.0, 1.0 - from_time / end_time(case))
    wall, steps = est.wall_s * left, est.steps * left
    if wall <= DAY_S:
        return None
    return (
        f"{case.name} will take about {wall / DAY_S:.3g} days: {est.particles:.3g} particles × {steps:.3g} steps "
        f"at about {PARTICLE_STEPS_PER_S[case['numerics.integrator']]:.2g} particle-steps/s per thread on {est.threads} thread(s)"
    )
