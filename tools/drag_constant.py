"""The one global drag constant b (bed.unit_width; the drag sees C_d/b) against Table 1:
the column model's U for the 8 conditions at several b, and the b that makes the worst error
least (docs/validation.md, "The drag constant"):

    python tools/drag_constant.py [B ...]

About 1 s per value of b."""
import sys

import numpy as np

from flumesph import Case
from flumesph.column import solve_case
from flumesph.presets import TABLE1


def errors(b: float) -> np.ndarray:
    """Column-model U against Table 1, %, for conditions 1-8 with bed.unit_width = b."""
    out = []
    for n in range(1, 9):
        case = Case.preset(f"condition-{n}").with_overrides({"bed.unit_width": b})
        out.append(100 * (solve_case(case).depth_averaged_velocity_ms / float(TABLE1[n]["mean_velocity_ms"]) - 1))
    return np.array(out)


widths = [float(b) for b in sys.argv[1:]] or [round(b, 3) for b in np.arange(0.40, 0.481, 0.01)]
print("| b, m | " + " | ".join(str(n) for n in range(1, 9)) + " | worst |")
print("|---" * 10 + "|")
worst = {}
for b in widths:
    e = errors(b)
    worst[b] = float(np.abs(e).max())
    print(f"| {b:g} | " + " | ".join(f"{v:+.2f}" for v in e) + f" | {worst[b]:.2f} |")
best = min(worst, key=worst.get)
print(f"\nleast worst error: b = {best:g} m ({worst[best]:.2f} %)")
