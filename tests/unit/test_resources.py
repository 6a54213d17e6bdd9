"""flumesph.resources: the particle count and Δt estimated before a run against what the
core lays out, the refusal of a case too big for the machine (or for the address space
limit), and the one-line warning of a run of more than a day."""
import signal
import subprocess
import sys

import pytest

from flumesph import Case, CaseError, Simulation
from flumesph.resources import check_fits, estimate, long_run_warning

from flumesph_cli import one_error_line


@pytest.mark.parametrize("name,dx", [("still-water", 0.0007), ("poiseuille", None), ("incline", 0.0007), ("flume", 0.003), ("condition-1", None), ("condition-8", 0.003)])
def test_the_estimate_counts_the_particles_the_core_lays_out(name, dx):
    case = Case.preset(name)
    if dx:
        case = case.with_overrides({"numerics.dx": dx})
    est = estimate(case)
    sim = Simulation(case)
    assert (est.n_fluid, est.n_wall) == (sim.n_fluid, sim.n_wall)
    # the CFL bound at rest; the run's own Δt is set by the flow and lies a little below
    sim.advance_to(10 * est.dt_s)
    assert 0.7 * est.dt_s < sim.dt <= est.dt_s * 1.0001


def test_a_case_too_big_for_the_machine_is_refused_before_allocation():
    case = Case.preset("condition-1").with_overrides({"numerics.dx": 1e-5})
    est = estimate(case)
    assert 9.0e7 < est.particles < 9.5e7  # 20 000 columns × 4 600 rows + 6 wall layers
    with pytest.raises(CaseError, match=r"^numerics.dx \(1e-05 m\) lays out about 9.21e\+07 particles, which need about 1.0\d e\+11|about 10\d GB"):
        check_fits(case)


def test_under_an_address_space_limit_the_refusal_names_it(tmp_path):
    code = "ulimit -v 3000000 && exec " + " ".join(
        [sys.executable, "-m", "flumesph", "run", "condition-1", "--out", str(tmp_path / "x"), "--set", "numerics.dx=5e-5", "--set", "numerics.integrator=predictor-corrector"]
    )
    r = subprocess.run(["bash", "-c", code], capture_output=True, text=True)
    line = one_error_line(r)
    assert line.startswith("error: numerics.dx (5e-05 m) lays out about 3.7") and "address space left under this process's limit (ulimit -v)" in line
    assert not (tmp_path / "x").exists()


def test_a_run_of_more_than_a_day_is_announced_on_one_line(tmp_path):
    case = Case.preset("condition-1").with_overrides({"time.t_end": 1e5, "numerics.threads": 1})
    est = estimate(case)
    line = long_run_warning(case, est)
    assert line.startswith("condition-1 will take about ") and " days: 4.92e+03 particles × " in line
    assert long_run_warning(case, est, from_time=1e5 * (1 - 0.5 * 86400 / est.wall_s)) is None  # half a day left
    proc = subprocess.Popen(
        [sys.executable, "-m", "flumesph", "run", "condition-1", "--out", str(tmp_path / "r"), "--no-progress", "--set", "time.t_end=1e5", "--set", "numerics.threads=1"],
        stderr=subprocess.PIPE, text=True,
    )
    lines = [proc.stderr.readline() for _ in range(3)]
    proc.send_signal(signal.SIGTERM)
    rest = proc.communicate()[1]
    warnings = [l for l in lines + rest.splitlines(True) if l.startswith("warning: ")]
    assert len(warnings) == 1 and warnings[0].startswith("warning: condition-1 will take about "), lines
