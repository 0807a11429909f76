"""The reference and disturbance types a config names in ``reference.type`` and ``disturbance.type``.

Each type's module defines ``TYPE = ReferenceType(...)`` (or ``DisturbanceType``): its name, its section
(pydantic, with ``type: Literal[name]``) and how to build the object from a checked section and the loaded
arm (``TrajectoryContext``). ``REFERENCE_MODULES`` and ``DISTURBANCE_MODULES`` list them once; the config
schema builds its unions from them and ``experiment.build`` calls their ``build``. A new type is one module
and one line here. The modules are imported on first use.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from fjdsc.errors import ConfigError, FjdscWarning, quoted
from fjdsc.schema_types.registry import declared_types
from fjdsc.schema_types.section import Section
from fjdsc.validation.sizes import vector_for_joints

if TYPE_CHECKING:
    from fjdsc.model.rigid import RigidModel

#: Modules that define a reference ``TYPE`` (a leading dot: under ``fjdsc.reference``); the first is the default.
REFERENCE_MODULES: tuple[str, ...] = (
    ".sinusoid",
    ".waypoints",
    ".move",
    ".file",
    ".excitation",
    ".cartesian",
)
#: Modules that define a disturbance ``TYPE``; the first is the default.
DISTURBANCE_MODULES: tuple[str, ...] = (
    ".disturbance",
    ".disturbance_step",
    ".disturbance_pulse",
    ".disturbance_file",
)


@dataclass(frozen=True)
class TrajectoryContext:
    """What a reference or disturbance is built from.

    Attributes:
        name: the experiment's name (it starts the warnings a build issues).
        rigid: the arm's rigid model (joint names, limits, kinematics).
        duration: the run's length, ``simulation.duration`` [s].
        source_of: ``dotted key -> source`` (a file, or ``--set``) named in errors.
        start: the initial link posture ``initial_state.q`` when the config gives one [rad], else None.
        section: ``"reference"`` or ``"disturbance"``, the section's key.
    """

    name: str
    rigid: RigidModel
    duration: float
    source_of: Callable[[str], str]
    start: np.ndarray | None = None
    section: str = "reference"

    @property
    def n(self) -> int:
        """The number of controlled joints."""
        return self.rigid.n

    def key(self, field: str) -> str:
        """The dotted key of a field of this section (``reference.waypoints``)."""
        return f"{self.section}.{field}"

    def vector(self, value: Any, field: str) -> np.ndarray:
        """A scalar or one value per joint of the field ``field``, as an array of length n."""
        key = self.key(field)
        return vector_for_joints(value, self.n, self.source_of(key), key)

    def path(self, value: str, field: str) -> Path:
        """The file a field names: a relative path is relative to the folder of the file that gave it
        (the working folder for ``--set``).

        Raises:
            ConfigError: no such file, naming the key and the path tried.
        """
        key = self.key(field)
        source = self.source_of(key)
        path = Path(value).expanduser()
        if not path.is_absolute() and Path(source).is_file():
            path = Path(source).resolve().parent / path
        if not path.is_file():
            raise ConfigError(f"no such file {quoted(str(path))}", source=source, key=key)
        return path

    def error(self, message: str, field: str) -> ConfigError:
        """A ``ConfigError`` about ``field`` of this section, naming its key and source."""
        key = self.key(field)
        return ConfigError(message, source=self.source_of(key), key=key)

    def warn(self, message: str) -> None:
        """Issue ``message`` as an ``FjdscWarning``, prefixed with the experiment and section."""
        warnings.warn(f"{self.name}: {self.section}: {message}", FjdscWarning, stacklevel=3)


@dataclass(frozen=True)
class ReferenceType:
    """One reference type: ``name`` (``reference.type``), its ``section`` and ``build(ctx, section) -> Reference``."""

    name: str
    section: type[Section]
    build: Callable[[TrajectoryContext, Any], Any]


#: A disturbance type has the same record: ``build(ctx, section)`` gives a callable τ_ext(t, ops=None) [N.m].
DisturbanceType = ReferenceType


def reference_types() -> dict[str, ReferenceType]:
    """Every reference type by name, in the order of ``REFERENCE_MODULES`` (the first is the default)."""
    return dict(types_of(REFERENCE_MODULES))


def disturbance_types() -> dict[str, ReferenceType]:
    """Every disturbance type by name, in the order of ``DISTURBANCE_MODULES`` (the first is the default)."""
    return dict(types_of(DISTURBANCE_MODULES))


def types_of(modules: tuple[str, ...]) -> tuple[tuple[str, ReferenceType], ...]:
    """(name, record) of the ``TYPE`` of each module (under ``fjdsc.reference``), in order."""
    return declared_types(modules, __package__ or "fjdsc.reference")
