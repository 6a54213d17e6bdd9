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
