"""One exception hierarchy for every user-facing failure.

Every error the pipeline raises on purpose derives from :class:`UrbanGroundError`; its
message is one line that says what is wrong and what to do. The CLI prints it and exits
with code 2; the Processing algorithms turn it into a ``QgsProcessingException``.
Anything else that escapes is a bug.
"""

__all__ = ["UrbanGroundError", "InputError", "OutputError", "DependencyError", "Cancelled", "WorkerCrashed"]


class UrbanGroundError(Exception):
    """Base class of the errors a user can act on."""


class InputError(UrbanGroundError, ValueError):
    """An input file or parameter is missing, unreadable or out of range."""


class OutputError(UrbanGroundError, OSError):
    """An output cannot be written where it was asked for."""


class DependencyError(UrbanGroundError, ImportError):
    """A required Python package is missing."""


class Cancelled(UrbanGroundError):  # noqa: N818 (a user's choice, not an error)
    """The user cancelled; raised from a progress callback and not reported as a failure."""


class WorkerCrashed(UrbanGroundError):  # noqa: N818 (named for what happened, like laspy's)
    """The separate process doing the heavy work died (a native crash, a kill, the OOM
    killer) or hit a bug; the caller's session is unaffected and no output was kept."""
