"""The package's exceptions: one base class, one subclass per kind of failure.

Every error carries the facts as attributes (the file, the key, the joint, the
value expected and the value given) and builds its one-line message from
them, so that the command line prints it as one line and a caller can act on
the attributes. Library failures are re-raised as one of these ``from`` the
original exception.

Exit codes of the command line: a user error (any ``FjdscError``) exits 2; a
run that diverged keeps its files and exits 3.
"""

from __future__ import annotations

from typing import Any

#: Exit status of the command line for any FjdscError (a user's mistake, said in one line).
EXIT_USER_ERROR = 2
#: Exit status of a run that diverged (its files kept, marked diverged).
EXIT_DIVERGED = 3

#: Longest text of a value quoted in a message; longer values are cut (a YAML alias bomb
#: or a 10 MB list must not be rendered whole).
MAX_QUOTED = 80


def quoted(value: Any, limit: int = MAX_QUOTED) -> str:
    """A short, safe rendering of a user's value for a message (never the whole of a huge value).

    Containers are summarised by type and length before anything is rendered, so that a
    value with 9⁹ leaves (a YAML alias bomb) costs nothing to quote.
    """
    if isinstance(value, dict):
        return f"a mapping of {len(value)} keys"
    if isinstance(value, (list, tuple)):
        if len(value) <= 8 and all(isinstance(v, (int, float, str, bool, type(None))) for v in value):
            text = repr(list(value))
            return text if len(text) <= limit else f"a list of {len(value)} items"
        return f"a list of {len(value)} items"
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 64:
        return f"an integer of {len(str(abs(value))) if value.bit_length() < 4000 else 'over 1000'} digits"
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


class FjdscError(Exception):
    """Base class of every error fjdsc raises on purpose."""


class ConfigError(FjdscError):
    """An experiment file with a wrong key, value, type or length.

    Attributes:
        message: what is wrong, without the source and key in front.
        source: the file (or ``--set``) the value came from, or None.
        key: the dotted key, e.g. ``controller.gains.Lambda1``, or None.
        expected: what was expected, in words, or None.
        got: what was given (already shortened for a message), or None.
    """

    def __init__(self, message: str, *, source: str | None = None, key: str | None = None,
                 expected: str | None = None, got: str | None = None):
        where = ": ".join(p for p in (source, key) if p)
        super().__init__(f"{where}: {message}" if where else message)
        self.message = message
        self.source = source
        self.key = key
        self.expected = expected
        self.got = got


class GainError(ConfigError):
    """A controller gain with the wrong size, sign or form.

    Attributes:
        gain: the gain's name (``Lambda1``, ``Gamma1``, ...); the rest as ``ConfigError``.
    """

    def __init__(self, message: str, *, gain: str, source: str | None = None, key: str | None = None,
                 expected: str | None = None, got: str | None = None):
        super().__init__(message, source=source, key=key or f"controller.gains.{gain}", expected=expected, got=got)
        self.gain = gain


class RobotModelError(FjdscError):
    """A URDF or robot name that cannot be turned into a supported arm.

    Attributes:
        path: the URDF file, or None.
        joint: the joint (or link) at fault, or None.
        key: the config key that named it (``robot.locked_joints``), or None.
    """

    def __init__(self, message: str, *, path: str | None = None, joint: str | None = None, key: str | None = None):
        super().__init__(message)
        self.path = path
        self.joint = joint
        self.key = key


class MeasurementError(FjdscError):
    """A controller input with a wrong shape, a non-finite value or a time that does not increase.

    Attributes:
        name: the input at fault (``q``, ``dq``, ``t``, ...), or None.
    """

    def __init__(self, message: str, *, name: str | None = None):
        super().__init__(message)
        self.name = name


class SimulationError(FjdscError):
    """A simulation that cannot start (bad initial state, options); a divergence is a result, not this."""


class RunFolderError(FjdscError):
    """An output or run folder that cannot be written, replaced or read.

    Attributes:
        path: the folder or file at fault.
    """

    def __init__(self, message: str, *, path: str | None = None):
        super().__init__(message)
        self.path = path


class ViewerError(FjdscError):
    """A viewer or HTML export that cannot be done (port, meshes, missing run files)."""


class ReproduceError(FjdscError):
    """``fjdsc reproduce`` cannot run (a missing paper config, an unwritable report)."""


class FjdscWarning(UserWarning):
    """Something a user should know that does not stop the work (a URDF joint without limits,
    a suggested gain over an effort limit); the command line prints each as one line."""
