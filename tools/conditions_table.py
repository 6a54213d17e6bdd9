"""The tables of docs/validation.md from run directories (finished runs, or the small outputs
that reference-runs/defaults.sh keeps):

    python tools/conditions_table.py reference-runs/defaults/condition-*
        "The 8 conditions with the defaults"
    python tools/conditions_table.py --beds reference-runs/defaults/condition-1 reference-runs/resolved-3mm/*
        "The resolved bed": the bed models side by side

Each directory needs case.toml, summary.json and profiles.csv. Runs whose summary lacks the
still-water σ floor get it computed here (10-30 s each)."""
import sys
from pathlib import Path

from flumesph.report import Run, with_still_sigma
from flumesph.validation import bed_model_row, bed_models_markdown, condition_row, defaults_markdown

args = sys.argv[1:]
beds = "--beds" in args
row_of, markdown = (bed_model_row, bed_models_markdown) if beds else (condition_row, defaults_markdown)
rows = []
for d in (a for a in args if a != "--beds"):
    run = Run(Path(d))
    if run.summary.get("status") != "completed":
        print(f"{d}: not finished ({run.summary.get('status')}, t = {run.summary.get('t_end_s', 0):.2f} s), left out", file=sys.stderr)
        continue
    row = row_of(d)
    if row["still_sigma_mm"] is None and (run.dir / "surface.nc").exists():
        with_still_sigma(run)
        row["still_sigma_mm"] = run.summary.get("surface_sigma_still_tank_mm")
    rows.append(row)
print(markdown(rows), end="")
