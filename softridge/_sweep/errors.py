"""The exceptions of a sweep (a leaf: no imports)."""

__all__ = ["SweepError", "Terminated"]


class SweepError(RuntimeError):
    """The executor failed (not a model: those give rows with a reason); the rows written so far are kept."""


class Terminated(KeyboardInterrupt):
    """SIGTERM during a sweep, raised in the main thread like Ctrl-C, so that the workers are ended and the
    output file is closed with whole rows only."""
