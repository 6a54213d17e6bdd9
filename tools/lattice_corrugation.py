"""The lattice friction bound of docs/research.md, "Lattice friction over the drag bed": on a
square lattice of spacing Δx, a uniform pressure P pushes a particle with the symmetric pressure
term, −Σ_b m_b (2P/ρ²) ∇W_ab; from the rows above it the push is vertical only when the rows sit
straight over one another. As they slide by an offset s the push leans, and its x-part, over
the vertical part, is at most the ratio printed here (Wendland C2, the three rows within
reach). Rows locked at that lean carry a shear stress of that ratio times P, the hydrostatic
ρg(H − y), against the ρ g S₀ (H − y) the flow needs: a share ratio / S₀.

    python tools/lattice_corrugation.py [H_OVER_DX …]   (default 1.5)
"""
import sys

import numpy as np


def dw(q: np.ndarray) -> np.ndarray:
    """Wendland C2's dW/dq in 2D, up to the constant 7/(4π h²) and 1/h."""
    return np.where(q < 2.0, -5.0 * q * (1.0 - 0.5 * q) ** 3, 0.0)


def lean(h_over_dx: float) -> float:
    rows = (1, 2, 3)
    xs = np.arange(-10, 11)

    def push(s: float) -> tuple[float, float]:
        fx = fy = 0.0
        for k in rows:
            x = xs + s
            r = np.hypot(x, k)
            f = dw(r / h_over_dx) / r
            fx, fy = fx + float(np.sum(f * x)), fy + float(np.sum(f * k))
        return fx, fy

    vertical = abs(push(0.0)[1])
    return max(abs(push(s)[0]) for s in np.linspace(0.0, 1.0, 201)) / vertical


if __name__ == "__main__":
    for h in [float(a) for a in sys.argv[1:]] or [1.5]:
        r = lean(h)
        print(f"h = {h:g} Δx: largest lean {r:.2e}; as a share of the stress a flow at S₀ needs: "
              + ", ".join(f"{r / s:.0%} at S₀ = {s:g}" for s in (0.004, 0.003, 0.002, 0.001)))
