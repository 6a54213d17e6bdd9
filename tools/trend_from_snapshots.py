"""The resolved intensities of a run whose statistics predate the trend-free variances
(flumesph.statistics: variances about each probe's linear trend), with the trend taken out
after the fact from its snapshots.

At each height the x-mean u of the fluid particles within Δx of it, in each snapshot of the
window, gives the slope b(y) of a least-squares line in time; the line's own variance over a
window sampled uniformly over T is b² T²/12, and u_rms² − b² T²/12 is what the probes' own
detrending would have left (the flow is uniform in x, so the x-mean trend is each probe's).
Prints the outer-region ratios to Nezu & Nakagawa before and after, as the bed table's
columns (validation.bed_model_row).

    python tools/trend_from_snapshots.py RUN_DIR [RUN_DIR ...]
"""
import glob
import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from flumesph import Case, analysis as an
from flumesph.output import read_vtp
from flumesph.validation import flow_scales

for d in map(Path, sys.argv[1:]):
    case, s = Case.from_toml(d / "case.toml"), json.loads((d / "summary.json").read_text())
    prof = pd.read_csv(d / "profiles.csv")
    t0, t1, dx = s["statistics_start_s"], s["t_end_s"], case["numerics.dx"]
    snaps = [read_vtp(Path(f)) for f in sorted(glob.glob(str(d / "snapshots" / "*.vtp")))]
    snaps = [p for p in snaps if t0 - 1e-9 <= p["time"] <= t1 + 1e-9]
    y = prof["y_m"].to_numpy()
    t = np.array([p["time"] for p in snaps])
    ubar = np.full((len(snaps), len(y)), np.nan)
    for k, p in enumerate(snaps):
        fluid = p["is_wall"] == 0
        py, pu = p["points"][fluid, 1], p["velocity"][fluid, 0]
        order = np.argsort(py)
        py, pu = py[order], pu[order]
        c = np.concatenate([[0.0], np.cumsum(pu)])
        lo, hi = np.searchsorted(py, y - dx), np.searchsorted(py, y + dx)
        n = hi - lo
        ubar[k] = np.where(n > 0, (c[hi] - c[lo]) / np.maximum(n, 1), np.nan)
    slope = np.polyfit(t - t.mean(), np.nan_to_num(ubar), 1)[0]
    trend_var = slope**2 * (t1 - t0) ** 2 / 12.0
    raw = prof["u_rms_ms"].to_numpy()
    detrended = np.sqrt(np.clip(raw**2 - trend_var, 0.0, None))
    _, H, u_star = flow_scales(case, s)
    before, after = (an.outer_intensity_ratio(y, r, u_star, H, "u") for r in (raw, detrended))
    mid = (y / H > 0.2) & (y / H < 0.8) & np.isfinite(raw)
    print(f"{d}: {len(snaps)} snapshots over {t0:.1f}-{t1:.1f} s; trend of u over 0.2 < y/H < 0.8: {slope[mid].mean():+.4f} m/s² "
          f"(its own r.m.s. {np.sqrt(trend_var[mid]).mean():.4f} m/s); u_rms / N&N {before:.3f} -> {after:.3f} with the trend out")
