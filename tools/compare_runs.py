"""How far a run's time-averaged profiles lie from a reference run of the same case
(issue 5's whole-job target: depth-averaged velocity, velocity profile and shear-stress
profile within 2 %): `flumesph.validation.run_agreement` on the two folders.

Usage: python tools/compare_runs.py REFERENCE_RUN RUN [RUN ...]
"""
import sys
from pathlib import Path

from flumesph.validation import run_agreement

ref, *others = map(Path, sys.argv[1:])
for run in others:
    a = run_agreement(ref, run)
    print(f"{run} vs {ref}: U {a['u_mean_diff_pct']:+.2f} %, u profile RMS {a['u_profile_rms_pct']:.2f} % of U, "
          f"tau profile RMS {a['tau_profile_rms_pct']:.2f} % of tau_b")
