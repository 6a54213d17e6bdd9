"""flumesph.sweep_report through `flumesph sweep`: the report of a sweep over conditions,
with Table 1 and each condition's best fit."""
import pandas as pd
import pytest

from flumesph_cli import run_cli as cli


def test_a_sweep_over_conditions_draws_table_1_and_each_conditions_best_fit(tmp_path):
    body = '''base = "condition-1"
[set]
"domain.length" = 0.03
"numerics.dx" = 0.003
"time.t_end" = 0.06
"statistics.start" = 0.0
"statistics.interval" = 0.01
"turbulence.model" = "smagorinsky"
[grid]
base = ["condition-1", "condition-3"]
"turbulence.smagorinsky_cs" = [1.0, 3.0]
'''
    (tmp_path / "fig2.toml").write_text(body)
    out = tmp_path / "out"
    r = cli("sweep", str(tmp_path / "fig2.toml"), "--out", str(out), "--no-progress")
    assert r.returncode == 0, r.stderr
    df = pd.read_csv(out / "sweep.csv", index_col="run")
    assert list(df.index) == ["condition-1,turbulence.smagorinsky_cs=1.0", "condition-1,turbulence.smagorinsky_cs=3.0", "condition-3,turbulence.smagorinsky_cs=1.0", "condition-3,turbulence.smagorinsky_cs=3.0"]
    assert list(df["reference_velocity_ms"]) == [0.28, 0.28, 0.26, 0.26]
    assert df["column_velocity_ms"].notna().all()
    fits = pd.read_csv(out / "report" / "best_fit.csv", index_col="base")
    for base, group in df.groupby("base"):
        assert fits.loc[base, "turbulence.smagorinsky_cs"] == group.loc[group["velocity_msep_pct"].idxmin(), "turbulence.smagorinsky_cs"]
    assert fits.loc["condition-3", "bed_slope"] == 0.002 and fits.loc["condition-1", "water_depth_m"] == pytest.approx(0.040)
    assert (out / "report" / "measured.png").exists() and (out / "report" / "best_fit.png").exists()
