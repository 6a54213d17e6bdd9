"""flumesph.validation: the agreement of two runs' profiles on known inputs, and the rows of
the bed-model table read from real (tiny) run directories."""
import json
import math

import numpy as np
import pandas as pd
import pytest

from flumesph import Case, Simulation, analysis as an
from flumesph.validation import bed_model_row, bed_models_markdown, profile_agreement, start_deceleration


def test_profile_agreement_measures_what_it_names():
    """Two log-like profiles on the same bins: a 1 % faster copy reads +1 % in the mean and
    1 % RMS, a τ offset of 0.02 τ_b reads 2 %, bins without fluid in either run are left out,
    and profiles on other bins are refused."""
    y = np.linspace(0.0005, 0.05, 100)
    u = 0.05 * np.log1p(y / 1e-3)
    tau = 1.5 * (0.046 - y) / 0.046
    ref = {"y_m": y, "u_ms": np.where(y < 0.046, u, np.nan), "tau_pa": np.where(y < 0.046, tau, np.nan)}
    other = {"y_m": y, "u_ms": np.where(y < 0.045, 1.01 * u, np.nan), "tau_pa": np.where(y < 0.045, tau + 0.03, np.nan)}
    a = profile_agreement(ref, other, tau_b=1.5)
    both = y < 0.045
    assert a["u_mean_diff_pct"] == pytest.approx(1.0, rel=1e-9)
    assert a["u_profile_rms_pct"] == pytest.approx(100 * np.sqrt(np.mean((0.01 * u[both]) ** 2)) / u[both].mean(), rel=1e-9)
    assert a["tau_profile_rms_pct"] == pytest.approx(2.0, rel=1e-9)
    same = profile_agreement(ref, ref, tau_b=1.5)
    assert all(v == 0 for v in same.values())
    with pytest.raises(ValueError, match="different y bins"):
        profile_agreement(ref, {**other, "y_m": y + 1e-4}, tau_b=1.5)


TINY = {"numerics.dx": 0.003, "domain.length": 0.05, "time.t_end": 0.02, "statistics.start": 0.0, "statistics.interval": 1e-3,
        "surface.interval": 1e-3, "output.timeseries_interval": 1e-3, "output.snapshot_interval": 1.0, "numerics.threads": 1}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Condition 1 over each bed model, 0.02 s at 3 mm over two sphere diameters."""
    out = {}
    for bed in ("drag", "resolved"):
        d = tmp_path_factory.mktemp(bed)
        Simulation(Case.preset("condition-1").with_overrides({**TINY, "bed.model": bed}), out=d / "run").run(progress=False)
        out[bed] = d / "run"
    return out


def test_bed_model_row_reads_what_the_run_wrote(runs):
    """Each row names its bed, carries the summary's U, and its intensity ratios are the
    profiles' r.m.s. values over 0.2 < y/H < 0.8 against Nezu & Nakagawa with the case's u*."""
    for bed, d in runs.items():
        row = bed_model_row(d)
        s = json.loads((d / "summary.json").read_text())
        assert row["bed"] == {"drag": "drag", "resolved": "resolved (centreline)"}[bed]
        assert row["sph_u_ms"] == s["depth_averaged_velocity_ms"]
        prof = pd.read_csv(d / "profiles.csv")
        case = Case.from_toml(d / "case.toml")
        h_w = s["water_depth_mm"] * 1e-3
        u_star, H = case.shear_velocity(h_w), h_w + case.datum
        assert row["u_star_ms"] == case.shear_velocity(h_w) == case["reference.shear_velocity"]  # the paper's u* of condition 1
        y, H_ = prof["y_m"].to_numpy(), H
        for comp in ("u", "v"):
            sel = (y / H_ > 0.2) & (y / H_ < 0.8) & np.isfinite(prof[f"{comp}_rms_ms"])
            nn = an.nezu_nakagawa(y[sel], H_)[comp == "v"]
            assert row[f"{comp}_rms_resolved_nn"] == pytest.approx(np.mean(prof[f"{comp}_rms_ms"].to_numpy()[sel] / u_star / nn), rel=1e-12)
        # the closure (mixing length, from the bed's zero-plane over the resolved bed) has a modelled part
        assert row["u_rms_modelled_nn"] is not None and row["u_rms_modelled_nn"] > 0
        assert isinstance(row["celerity_verdict"], str)


def test_bed_models_markdown_has_a_line_per_run(runs):
    rows = [bed_model_row(d) for d in runs.values()]
    text = bed_models_markdown(rows)
    lines = text.strip().splitlines()
    assert len(lines) == 2 + len(rows)
    assert lines[0].count("|") == lines[1].count("|") == lines[2].count("|")
    assert "| resolved (centreline) | mixing-length | 3 |" in lines[3]
    assert f"{rows[0]['sph_u_ms']:.4f}" in lines[2]


def test_stress_budget_splits_the_needed_stress_into_its_carriers(runs, tmp_path):
    """The budget of a run folder whose stats.nc holds known fields: u = ū(y) + A sin kx,
    v = B sin kx over the flume (a dispersive stress −ρ A B / 2), ⟨u′v′⟩ = −c (a resolved
    stress ρ c), τ = τ₀; with the window's drift the needed stress is ρ (g sin θ − a)(H − y),
    and the rest is what the three leave. The shares integrate these over the flow above the
    tops, and the rest over ρ ∂ū/∂y (0.5 s⁻¹ here) is its viscosity."""
    import shutil

    import xarray as xr

    from flumesph.validation import run_surface, stress_budget, stress_shares

    d = tmp_path / "run"
    shutil.copytree(runs["drag"], d)
    s = json.loads((d / "summary.json").read_text())
    s.update(depth_averaged_velocity_ms=0.3, depth_averaged_velocity_drift_pct_per_s=2.0)  # a = 0.006 m/s²
    (d / "summary.json").write_text(json.dumps(s))
    with xr.open_dataset(d / "stats.nc") as ds:
        ds = ds.load()
    y, x = ds.y.values, ds.x.values
    A, B, c, tau0 = 0.02, 0.01, 3e-4, 0.4
    wave = np.sin(2 * np.pi * x / (x[-1] - x[0] + (x[1] - x[0])))[None, :]
    ds["u"] = (("y", "x"), 0.1 + 0.5 * y[:, None] + A * wave)
    ds["v"] = (("y", "x"), B * wave + 0 * y[:, None])
    ds["u_profile"] = (("y",), 0.1 + 0.5 * y)  # ∂ū/∂y = 0.5 s⁻¹
    ds["uv_cov_profile"] = (("y",), np.full(len(y), -c))
    ds["tau_profile"] = (("y",), np.full(len(y), tau0))
    ds.to_netcdf(d / "stats.nc")
    case = Case.from_toml(d / "case.toml")
    b = stress_budget(d)
    H = run_surface(case, s)
    need = 1000.0 * (9.81 * np.sin(np.arctan(case["domain.slope"])) - 0.006) * (H - y)
    assert b["acceleration_ms2"] == pytest.approx(0.006, rel=1e-12)
    assert np.allclose(b["need_pa"], need, rtol=1e-12)
    assert np.allclose(b["resolved_pa"], 1000.0 * c) and np.allclose(b["closure_pa"], tau0)
    assert np.allclose(b["dispersive_pa"], -1000.0 * A * B * np.mean(wave**2), rtol=1e-9)
    assert np.allclose(b["rest_pa"], need - tau0 - 1000.0 * c - b["dispersive_pa"], rtol=1e-12)
    sh = stress_shares(d)
    assert sum(sh[k] for k in ("closure", "resolved", "dispersive", "rest")) == pytest.approx(100.0, rel=1e-9)
    assert sh["resolved"] > 0 and sh["dispersive"] < 0
    assert np.allclose(b["shear_rate_s"], 0.5, rtol=1e-9)
    top, dx = case.roughness_top, case["numerics.dx"]
    sel = (y > top + 2 * dx) & (y < H - 2 * dx) & np.isfinite(b["dispersive_pa"])
    assert sh["numerical_viscosity_m2s"] == pytest.approx(np.mean(b["rest_pa"][sel]) / (1000.0 * 0.5), rel=1e-9)


def test_start_deceleration_is_the_fitted_slowing_as_a_share_of_the_forcing():
    case = Case.preset("condition-1")
    forcing = case["domain.gravity"] * math.sin(math.atan(case["domain.slope"]))
    t = np.linspace(0.0, 6.0, 301)
    u = 0.3 - 0.2 * forcing * t + 1e-4 * np.sin(40 * t)  # slowing at a fifth of g sin θ, with a ripple
    assert start_deceleration(case, t, u, (1.0, 4.0)) == pytest.approx(0.2, abs=2e-3)
    assert start_deceleration(case, t, 0.3 + 0.0 * t, (1.0, 4.0)) == pytest.approx(0.0, abs=1e-12)
    # a span the run has not reached is no number
    assert start_deceleration(case, t, u, (4.0, 9.0)) is None
