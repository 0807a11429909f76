"""The package's exceptions: one base class, one subclass per kind of failure.

Every message says what was wrong, where (file, key, joint) and what was
expected, so that the command line can print it as one line.
"""

from __future__ import annotations


class FjdscError(Exception):
    """Base class of every error fjdsc raises on purpose."""


class RobotModelError(FjdscError):
    """A URDF or robot name that cannot be turned into a supported arm."""


class ConfigError(FjdscError):
    """An experiment file with a wrong key, value, type or length."""

    def __init__(self, message: str, *, source: str | None = None, key: str | None = None):
        where = ""
        if source and key:
            where = f"{source}: {key}: "
        elif source:
            where = f"{source}: "
        elif key:
            where = f"{key}: "
        super().__init__(where + message)
        self.source = source
        self.key = key


class MeasurementError(FjdscError):
    """A controller input with a wrong shape, a non-finite value or a time that does not increase."""


class ViewerError(FjdscError):
    """A viewer or HTML export that cannot be done (port, meshes, missing run files)."""
