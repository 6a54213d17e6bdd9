"""Lattice friction over the drag bed (docs/research.md, "Lattice friction over the drag bed"):
a deep, weakly forced flume starts from its column profile, which the closure and the drag hold
in balance, so any deceleration in the first seconds is a stress the numerics add. Under the
validated numerics the symmetric pressure term's hydrostatic pressure corrugates the rows
sliding over one another and the flow slows; with the corrected pressure gradient and the
transport-velocity shift it does not. Slow (two runs of about two minutes):
`pytest -m slow`.

The bounds: measured at 3 mm over 1-4 s, validated 9.8 % of g sin θ, corrected
−1.3 %; f64 runs are the same bits on every x86-64, so the margins cover a change of the
code, not the machine."""
from pathlib import Path

import pytest

from flumesph import Case, Simulation
from flumesph.validation import start_deceleration

pytestmark = pytest.mark.slow

DEEP = Path(__file__).resolve().parents[2] / "reference-runs" / "own-flumes" / "spheres-25mm-deep.toml"


CORRECTED = {"numerics.pressure_gradient": "corrected", "numerics.shifting": 3.0, "numerics.shifting_speed": "sound"}


def deceleration_share(numerics: dict) -> float:
    """−dU/dt over 1-4 s of the deep flume at 3 mm from its column, as a share of g sin θ."""
    case = Case.from_toml(DEEP).with_overrides({**numerics, "numerics.dx": 0.003, "time.t_end": 4.0, "numerics.threads": 2})
    sim = Simulation(case)
    sim.run(progress=False)
    share = start_deceleration(case, sim.timeseries.column("time_s"), sim.timeseries.column("depth_averaged_velocity_ms"), (1.0, 4.0))
    assert share is not None
    return share


def test_the_corrected_pressure_gradient_holds_a_deep_flume_on_its_column():
    validated, corrected = deceleration_share({}), deceleration_share(CORRECTED)
    assert validated > 0.05  # the lattice friction this case exists to show
    assert abs(corrected) < 0.03
