"""docs/figures/table1_defaults.png: the sweep report's Table 1 figure (simulated against
measured U with the 95 % intervals and the column model, and h_w) over the runs of
examples/sweeps/table1.toml found in a directory (the names match reference-runs/defaults):

    python tools/table1_figure.py reference-runs/defaults docs/figures/table1_defaults.png
"""
import sys
from pathlib import Path

from flumesph.sweep import load_sweep, read_records, table
from flumesph.report import matplotlib_pyplot
from flumesph.sweep_report import table1_figure

runs, path = Path(sys.argv[1]), Path(sys.argv[2])
sweep = load_sweep(Path(__file__).parent / "sweeps" / "table1.toml")
df = table(sweep, read_records(sweep, runs))
df = df[df["status"] == "completed"]
print(f"{len(df)} finished runs: {', '.join(df.index)}")
table1_figure(df, matplotlib_pyplot(), path)
