import pytest

import flumesph


@pytest.fixture
def tiny_flume():
    """A few hundred particles of periodic flume: fast enough for any unit test."""
    return flumesph.Case.preset("flume").with_overrides(
        {
            "domain.length": 0.03,
            "domain.depth": 0.012,
            "numerics.dx": 0.002,
            "time.t_end": 0.002,
            "output.snapshot_interval": 0.001,
            "output.timeseries_interval": 0.0005,
        }
    )


def pytest_addoption(parser):
    parser.addoption(
        "--regen-regression", action="store_true", default=False,
        help="rewrite tests/regression/data from this build (after a change meant to move the outputs)",
    )
