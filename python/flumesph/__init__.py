"""flumesph: 2D weakly-compressible SPH for shallow, turbulent, free-surface flow over a
rough bed, and the analysis hydraulic engineers do on it.

    import flumesph
    case = flumesph.Case.preset("flume").with_overrides({"numerics.dx": 0.002})
    sim = flumesph.Simulation(case, out="runs/flume")
    sim.run()
"""
from .case import Case
from .errors import CaseError, CheckpointError, FlumesphError, InstabilityError, OutputError
from .presets import PRESETS
from .simulation import Simulation

__version__ = "0.1.0"

__all__ = ["Case", "Simulation", "PRESETS", "FlumesphError", "CaseError", "InstabilityError", "OutputError", "CheckpointError", "__version__"]
