"""The table of docs/validation.md "The resolved bed": the drag model and the resolved bed
side by side, from run directories (finished runs, or the small outputs that
reference-runs/defaults.sh keeps):

    python examples/bed_models_table.py reference-runs/defaults/condition-{1,1-resolved}

Runs whose summary lacks the still-water σ floor get it computed here (10-30 s each)."""
import sys
from pathlib import Path

from flumesph.report import Run, _with_still_sigma
from flumesph.validation import bed_model_row, bed_models_markdown

rows = []
for d in sys.argv[1:]:
    run = Run(Path(d))
    if run.summary.get("status") != "completed":
        print(f"{d}: not finished ({run.summary.get('status')}, t = {run.summary.get('t_end_s', 0):.2f} s), left out", file=sys.stderr)
        continue
    row = bed_model_row(d)
    if row["still_sigma_mm"] is None and (run.dir / "surface.nc").exists():
        _with_still_sigma(run)
        row["still_sigma_mm"] = run.summary.get("surface_sigma_still_tank_mm")
    rows.append(row)
print(bed_models_markdown(rows), end="")
