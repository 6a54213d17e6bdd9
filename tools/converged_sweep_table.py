"""The Table 1 sweep that stops when each U is known (examples/sweeps/table1_converged.toml,
reference-runs/table1-converged.sh) against the fixed-window runs of the same conditions
(docs/performance.md, "Sweeps"): per run, why it stopped, its window, U ± u95 against the fixed
window's U, whether that interval covers it, and its wall time against the expected one.

    python tools/converged_sweep_table.py runs/table1-converged reference-runs/defaults
"""
from __future__ import annotations

import sys
from pathlib import Path

from flumesph.rundir import read_summary


def main(sweep_dir: str, fixed_dir: str) -> None:
    print("| run | stop | window, s | U ± u95, m/s | fixed window U, m/s (window) | difference | covered | wall s | expected s (cap) | particle-steps/s |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    total = 0.0
    for run in sorted(Path(sweep_dir).glob("condition-*")):
        if not (run / "summary.json").exists():
            print(f"| {run.name} | starting | | | | | | | | |")
            continue
        s = read_summary(run)
        f = read_summary(Path(fixed_dir) / run.name)
        u, u95, fu = s.get("depth_averaged_velocity_ms"), s.get("depth_averaged_velocity_u95_ms"), f["depth_averaged_velocity_ms"]
        total += s["wall_time_s"]
        if s["status"] != "completed" or u is None:
            print(f"| {run.name} | {s['status']} at t = {s['t_end_s']:.2f} s | | | {fu:.5f} | | | {s['wall_time_s']:.0f} | {s.get('expected_wall_time_s') or 0:.0f} | {s.get('particle_steps_per_s') or 0:.3g} |")
            continue
        start = s["statistics_start_s"]
        print(f"| {run.name} | {s['stop_reason']}{'' if s['converged'] else ' (not converged)'} | {start:.2f}-{s['t_end_s']:.2f} | {u:.5f} ± {u95:.5f} | "
              f"{fu:.5f} ({f['statistics_start_s']:.2f}-{f['t_end_s']:.2f}) | {100 * (u / fu - 1):+.2f} % | {'yes' if abs(u - fu) <= u95 else 'no'} | "
              f"{s['wall_time_s']:.0f} | {s['expected_wall_time_s']:.0f} | {s['particle_steps_per_s']:.3g} |")
    print(f"\nthe runs' own wall times, summed: {total:.0f} s")


if __name__ == "__main__":
    main(*sys.argv[1:3])
