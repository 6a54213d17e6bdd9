"""The reference runs kept in the repository (reference-runs/README.md): the 1.5 mm
paper-protocol run of issue 5's target 2 took 10.5 h over five sessions. It has finished, and
its small outputs are kept. These checks keep it usable as a reference: its case is the
paper's protocol, and the fast job it is compared with differs from it in the levers of
target 2 and nothing else. Both were laid out before the depth was exact (46.5 mm for the
nominal 46 mm), so this build no longer resumes their checkpoints, which are not kept."""
import json
from pathlib import Path

import pytest

from flumesph import Case

ROOT = Path(__file__).resolve().parents[2] / "reference-runs"
REF = ROOT / "ref15"
FAST = ROOT / "fast15"

# Target 2's levers: what the fast job may change against the reference.
LEVERS = {"initial.velocity", "numerics.integrator", "fluid.sound_speed", "time.t_end", "statistics.start", "output.snapshot_interval"}


def case_values(path: Path) -> dict:
    """The case's fields as {"section.field": value}."""
    flat = {}
    for section, fields in Case.from_toml(path).to_dict().items():
        if isinstance(fields, dict):
            flat.update({f"{section}.{k}": v for k, v in fields.items()})
        else:
            flat[section] = fields
    return flat


@pytest.mark.skipif(not (REF / "case.toml").exists(), reason="no reference run committed")
def test_reference_case_is_the_paper_protocol_at_1_5_mm():
    c = Case.from_toml(REF / "case.toml")
    assert c.name == "condition-1"
    assert c["numerics.dx"] == 0.0015
    assert c["initial.velocity"] == c["reference.mean_velocity"] == 0.28  # uniform start at Table 1's U
    assert c["numerics.integrator"] == "predictor-corrector"
    assert c["fluid.sound_speed"] == 60.0
    assert c["numerics.precision"] == "f64"
    assert (c["time.t_end"], c["statistics.start"]) == (120.0, 90.0)


@pytest.mark.skipif(not (REF / "case.toml").exists() or not (FAST / "case.toml").exists(), reason="no reference run committed")
def test_fast_job_differs_from_the_reference_only_in_the_levers():
    ref, fast = case_values(REF / "case.toml"), case_values(FAST / "case.toml")
    assert ref.keys() == fast.keys()
    differ = {k for k in ref if ref[k] != fast[k]}
    assert differ <= LEVERS, differ - LEVERS
    assert {"initial.velocity", "numerics.integrator", "fluid.sound_speed"} <= differ


@pytest.mark.skipif(not (REF / "summary.json").exists(), reason="the reference has not finished")
def test_finished_reference_outputs_belong_to_its_last_checkpoint():
    summary = json.loads((REF / "summary.json").read_text())
    assert summary["status"] == "completed"
    assert summary["steps"] == 21_393_213  # the run's last step (reference-runs/README.md)
    assert summary["statistics_start_s"] == 90.0 and abs(summary["t_end_s"] - 120.0) < 1e-6
    assert (REF / "profiles.csv").exists()
