"""The table of docs/validation.md "The 8 conditions with the defaults" from run directories:

    python examples/conditions_table.py reference-runs/defaults/condition-*

Each directory needs case.toml, summary.json and profiles.csv (a finished run, or the small
outputs that reference-runs/defaults.sh keeps). Runs whose summary lacks the still-water σ
floor get it computed here (10-30 s each)."""
import sys
from pathlib import Path

from flumesph.report import Run, _with_still_sigma
from flumesph.validation import condition_row, defaults_markdown

rows = []
for d in sys.argv[1:]:
    run = Run(Path(d))
    if run.summary.get("status") != "completed":
        print(f"{d}: not finished ({run.summary.get('status')}, t = {run.summary.get('t_end_s', 0):.2f} s), left out", file=sys.stderr)
        continue
    row = condition_row(d)
    if row["still_sigma_mm"] is None and (run.dir / "surface.nc").exists():
        _with_still_sigma(run)
        row["still_sigma_mm"] = run.summary.get("surface_sigma_still_tank_mm")
    rows.append(row)
print(defaults_markdown(rows), end="")
