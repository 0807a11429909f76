"""The controller types a config names in ``controller.type``: one record each, listed once.

Each controller module defines ``TYPE = ControllerType(...)``: its name, its ``controller`` section (pydantic),
how to build it from a checked section, and its role in comparisons. ``MODULES`` lists those modules; the
config schema (``fjdsc.config.schema``), ``experiment.build`` and ``compare`` take the types from
``controller_types()``. Adding a controller is one module (class, section, ``TYPE``) and one line in ``MODULES``.
The modules are imported on first use: the interface alone does not load Pinocchio.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

from fjdsc.errors import ConfigError, quoted
from fjdsc.schema_types.registry import declared_types
from fjdsc.schema_types.section import Section

if TYPE_CHECKING:
    from fjdsc.controllers.base import Controller
    from fjdsc.controllers.dsc.gains import ThetaHat
    from fjdsc.model.base_parameters import BaseParameters
    from fjdsc.model.rigid import RigidModel
    from fjdsc.plant import FlexibleJointPlant
    from fjdsc.reference import Reference

#: A controller's part in a comparison: the paper's law, a law given the true model (shown for scale), or a
#: law that learns the model (the paper's competitor).
Role = Literal["paper", "model_based", "learning"]

#: The modules that define a ``TYPE``, in the order the types are listed (a leading dot: under
#: ``fjdsc.controllers``; a controller of one's own is one more line, its module's full name).
MODULES: tuple[str, ...] = (
    ".dsc.controller",
    ".dsc.known",
    ".baselines.computed_torque_rigid",
    ".baselines.pd_gravity",
    ".baselines.singular_perturbation",
    ".rbf_nn.controller",
)


@dataclass(frozen=True)
class BuildContext:
    """What a controller is built from: the loaded arm, its nominal values and the config's origins.

    Attributes:
        name: the experiment's name (it starts the warnings a build issues).
        rigid: the arm's rigid model.
        base: its base parameters (β = the true θ1).
        plant: the plant the controller is sized from (nominal K, J; the true one without ``mismatch``).
        nominal: the nominal θ1..θ4 (β, K⁻¹, K, J).
        reference: the desired trajectory.
        sample_rate: the control rate of a sampled run [Hz], None in continuous mode.
        source_of: ``dotted key -> source`` (file or ``--set``) named in errors.
        raw: the ``controller`` section as the files gave it (a dict).
    """

    name: str
    rigid: RigidModel
    base: BaseParameters
    plant: FlexibleJointPlant
    nominal: ThetaHat
    reference: Reference
    sample_rate: float | None
    source_of: Callable[[str], str]
    raw: dict[str, Any]


@dataclass(frozen=True)
class ControllerType:
    """One controller type.

    Attributes:
        name: ``controller.type`` in a config.
        section: its ``controller`` section, with ``type: Literal[name]`` (a default on ``type`` makes it the
            type of a config that names none).
        build: ``build(ctx, section) -> (controller, gains used)``: the gains as applied, which the run's
            config.yaml writes for the section's ``gains`` (when it has one).
        role: its part in comparisons (``Role``).
        controller: its class.
    """

    name: str
    section: type[Section]
    build: Callable[[BuildContext, Any], tuple[Controller, dict]]
    role: Role
    controller: type[Controller]


def controller_types() -> dict[str, ControllerType]:
    """Every controller type by name, in the order of ``MODULES`` (each module imported on first use)."""
    return dict(registered())


def registered() -> tuple[tuple[str, ControllerType], ...]:
    """(name, record) of every controller type of ``MODULES``, in order (hashable: a key of what is built from it)."""
    return types_of(MODULES)


def types_of(modules: tuple[str, ...]) -> tuple[tuple[str, ControllerType], ...]:
    """(name, record) of the ``TYPE`` of each of ``modules`` (under ``fjdsc.controllers``), in order (a function of
    ``modules`` alone).

    Raises:
        ValueError: two modules declare one type name.
    """
    return declared_types(modules, __package__ or "fjdsc.controllers")


def controller_type(name: str) -> ControllerType:
    """The record of type ``name``.

    Raises:
        ConfigError: an unknown type, naming ``controller.type`` and listing the known ones.
    """
    types = controller_types()
    if name not in types:
        raise ConfigError(f"unknown controller type {quoted(name)}; known types: {', '.join(types)}",
                          key="controller.type")
    return types[name]


def default_type() -> str:
    """The type of a config that names none (``default_of`` the types)."""
    return default_of(controller_types())


def default_of(types: dict[str, ControllerType]) -> str:
    """The type of ``types`` whose section gives ``type`` a default.

    Raises:
        ValueError: none of them, or more than one, does.
    """
    defaults = [k for k, t in types.items() if not t.section.model_fields["type"].is_required()]
    if len(defaults) != 1:
        raise ValueError(f"expected one controller section with a default type, got {defaults or 'none'}")
    return defaults[0]
