"""What the statistics and the surface gauges read from a run: the time, the particle
arrays and the core's Shepard probe. `Simulation` is one; a test may pass another."""
from __future__ import annotations

from typing import Protocol

import numpy as np


class FlowState(Protocol):
    @property
    def time(self) -> float:
        """Simulated time, s."""

    def particles(self) -> dict[str, np.ndarray]:
        """x, y (m), u, v (m/s), rho, p, mass, is_wall, … as in `Simulation.particles`."""

    def probe(self, x, y) -> dict[str, np.ndarray]:
        """Shepard-interpolated fields at points (m), as in `Simulation.probe`."""
