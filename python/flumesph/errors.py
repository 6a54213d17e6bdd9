"""Exceptions of flumesph. The compiled core raises these through one mapping in the
binding crate (crates/flumesph-py/src/lib.rs)."""


class FlumesphError(Exception):
    """Base of every error flumesph raises on purpose."""


class CaseError(FlumesphError, ValueError):
    """A case file or override is invalid: names the field, the value and what is allowed."""


class InstabilityError(FlumesphError, RuntimeError):
    """The run blew up: non-finite values, density out of band, escape, or Δt collapse."""

    def __init__(self, message, time=None, step=None, particle=None, field=None, value=None, hint=None):
        super().__init__(message)
        self.time = time
        self.step = step
        self.particle = particle
        self.field = field
        self.value = value
        self.hint = hint


class OutputError(FlumesphError, OSError):
    """A run directory cannot be created or written, or one of its files cannot be read."""


class CheckpointError(FlumesphError):
    """A checkpoint is missing, damaged, or belongs to a different case."""
