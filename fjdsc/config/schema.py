"""The experiment file as typed sections (pydantic v2): every key known, every value checked once.

Sizes that depend on the arm (n joints, p base parameters) are checked by
``sizing.for_arm`` once the arm is loaded; everything else is checked here.
Pydantic was chosen over hand-written checks because its error locations give
the dotted key of every failure for free, and its models document the file
format in one place. See ``configs/paper/baseline.yaml`` for a commented file.
"""

from __future__ import annotations

from dataclasses import fields
from functools import cache
from typing import TYPE_CHECKING, Annotated, Any, Literal

from pydantic import Field, StrictBool, create_model, model_validator
from pydantic_core import PydanticCustomError

from fjdsc.config.controller_schema import compare_section, controller_union, tagged_union
from fjdsc.config.loop_schema import (
    ActuatorSection,
    DelaySection,
    FrictionSection,
    MismatchSection,
    PickedPayloadSection,
    SensorsSection,
)
from fjdsc.controllers.dsc.section import (  # noqa: F401 - re-exported: the schema's names in one place
    GAIN_NAMES,
    ExplicitGains,
    Gain,
    Gains,
    ProjectionSection,
    SinSchedule,
    SuggestedGains,
    SuggestOptions,
    ThetaHat0,
    gain_named_by,
)
from fjdsc.controllers.plugin import ControllerType, default_of, registered
from fjdsc.reference.plugin import DISTURBANCE_MODULES, REFERENCE_MODULES, ReferenceType, types_of
from fjdsc.schema_types.section import Section
from fjdsc.schema_types.values import (
    Gravity,
    NameList,
    NumberList,
    PositiveNumber,
    PositiveOrInf,
    PositiveVector,
    RobotName,
    RunName,
    Text,
    Vector,
)
from fjdsc.simulation.options import POSITIVE, POSITIVE_OR_INF, SimulationOptions

#: Most samples a run records (rows of timeseries.csv): 1e6 rows of ~100 columns is ~0.8 GB in memory.
MAX_OUTPUT_SAMPLES = 1e6
#: Most control samples of a sampled run.
MAX_CONTROL_SAMPLES = 1e9
#: Most RK4 substeps of the plant in one sample period (the compiled sampled mode unrolls them in its graph).
MAX_SUBSTEPS = 200


class RobotSection(Section):
    """``robot``: which arm, what is locked, gravity, and whether unphysical inertias are balanced."""

    urdf: Text | None = None
    name: RobotName | None = None
    locked_joints: NameList = ()
    locked_positions: NumberList | None = None
    gravity: Gravity = (0.0, 0.0, -9.81)
    balance_inertia: StrictBool = False  # as MuJoCo's balanceinertia (fjdsc.model.urdf_values)

    @model_validator(mode="after")
    def _one_source(self) -> RobotSection:
        if (self.urdf is None) == (self.name is None):
            raise PydanticCustomError("fjdsc", "give exactly one of 'urdf' (a path) or 'name' (a robot name)")
        if self.locked_positions is not None and len(self.locked_positions) != len(self.locked_joints):
            raise PydanticCustomError(
                "fjdsc",
                "locked_positions has {got} entries, expected one per locked joint ({n})",
                {"got": len(self.locked_positions), "n": len(self.locked_joints)},
            )
        return self


class JointsSection(Section):
    """``joints``: K [N.m/rad] and J [kg.m^2], one value for all joints or one per joint."""

    stiffness: PositiveVector
    motor_inertia: PositiveVector


class InitialStateSection(Section):
    """``initial_state``: what is left out starts on the reference, q_m = q + K⁻¹G(q)."""

    q: Vector | None = None
    dq: Vector | None = None
    q_m: Vector | None = None
    dq_m: Vector | None = None


class _SimulationLimits(Section):
    """The checks of the ``simulation`` section beyond each option's own: the work a run may ask for."""

    if TYPE_CHECKING:  # the fields the checks read, given by SimulationSection below (from SimulationOptions)
        duration: float
        mode: str
        output_rate: float
        sample_rate: float
        plant_substep: float

    @model_validator(mode="after")
    def _bounded_work(self) -> _SimulationLimits:
        rows = self.duration * self.output_rate
        if rows < 1:
            raise PydanticCustomError(
                "fjdsc",
                "duration x output_rate records {rows} samples after t = 0, fewer than one: the duration must "
                "be at least one output period, {period} s",
                {"rows": f"{rows:.3g}", "period": f"{1 / self.output_rate:.3g}"},
            )
        if rows > MAX_OUTPUT_SAMPLES:
            raise PydanticCustomError(
                "fjdsc", "duration x output_rate records {rows} samples, at most {most}: lower output_rate",
                {"rows": f"{rows:.3g}", "most": f"{MAX_OUTPUT_SAMPLES:.0e}"})
        if self.mode == "sampled" and self.duration * self.sample_rate < 1:
            raise PydanticCustomError("fjdsc", "duration x sample_rate is {n}: fewer than one control sample",
                                      {"n": f"{self.duration * self.sample_rate:.3g}"})
        if self.mode == "sampled" and 1.0 / (self.sample_rate * self.plant_substep) > MAX_SUBSTEPS:
            raise PydanticCustomError(
                "fjdsc",
                "a sample period of {h} s is {k} plant substeps of {dt} s, at most {most}: raise sample_rate "
                "or plant_substep",
                {
                    "h": f"{1 / self.sample_rate:.3g}",
                    "k": f"{1 / (self.sample_rate * self.plant_substep):.3g}",
                    "dt": f"{self.plant_substep:.3g}",
                    "most": f"{MAX_SUBSTEPS:g}",
                },
            )
        if self.mode == "sampled" and self.duration * self.sample_rate > MAX_CONTROL_SAMPLES:
            raise PydanticCustomError(
                "fjdsc", "duration x sample_rate is {n} control samples, at most {most}: lower sample_rate",
                {"n": f"{self.duration * self.sample_rate:.3g}", "most": f"{MAX_CONTROL_SAMPLES:.0e}"})
        return self


#: Pydantic's type of each kind of ``SimulationOptions`` value (``fjdsc.simulation.options``).
_OPTION_TYPES: dict[str, Any] = {POSITIVE: PositiveNumber, POSITIVE_OR_INF: PositiveOrInf}


def _option_type(values: Any) -> Any:
    """The section's type of an option: one of its strings, or a number of its kind."""
    return Literal[values] if isinstance(values, tuple) else _OPTION_TYPES[values]


#: ``simulation``: the fields, defaults and values of ``fjdsc.simulation.SimulationOptions``, declared there once.
# (the overloads of create_model cannot type a ** of field definitions: the dict could fill its own keywords)
SimulationSection = create_model(  # type: ignore[call-overload]
    "SimulationSection", __base__=_SimulationLimits, __module__=__name__,
    __doc__="``simulation``: the options of ``fjdsc.simulation.SimulationOptions`` (its fields, defaults and values).",
    **{f.name: (_option_type(f.metadata["values"]), f.default) for f in fields(SimulationOptions)},
)


class _OneSectionPerType(Section):
    """The check of a whole experiment file that spans its sections (the fields come from ``experiment_config``)."""

    @model_validator(mode="after")
    def _one_section_per_type(self) -> _OneSectionPerType:
        own = self.controller.type  # type: ignore[attr-defined]
        if self.compare is not None and getattr(self.compare, own) is not None:  # type: ignore[attr-defined]
            raise PydanticCustomError(
                "fjdsc", "compare.{kind}: the controller section already configures {kind}; give its settings there, "
                "not twice", {"kind": own})
        return self


def experiment_config() -> type[Section]:
    """The model of a whole experiment file (after ``extends`` and ``--set`` are merged in), for the controller
    types of ``fjdsc.controllers.plugin.MODULES``."""
    return _experiment_config(registered(), types_of(REFERENCE_MODULES), types_of(DISTURBANCE_MODULES))


def __getattr__(name: str) -> Any:
    if name == "ExperimentConfig":  # the model for today's controller types, built on first use
        return experiment_config()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


@cache
def _experiment_config(records: tuple[tuple[str, ControllerType], ...],
                       references: tuple[tuple[str, ReferenceType], ...] = (),
                       disturbances: tuple[tuple[str, ReferenceType], ...] = ()) -> type[Section]:
    """``experiment_config`` for the controller, reference and disturbance types given ((name, record) pairs):
    a function of them alone (the first reference and disturbance type is the default)."""
    types = dict(records)
    references = references or types_of(REFERENCE_MODULES)
    disturbances = disturbances or types_of(DISTURBANCE_MODULES)
    return create_model(
        "ExperimentConfig", __base__=_OneSectionPerType,
        __doc__="A whole experiment file (after ``extends`` and ``--set`` are merged in).",
        name=(RunName | None, None),
        description=(Annotated[str, Field(max_length=100_000)], ""),
        robot=(RobotSection, ...),
        joints=(JointsSection, ...),
        initial_state=(InitialStateSection | None, None),
        reference=(tagged_union({k: t.section for k, t in references}, references[0][0], "Reference"), ...),
        disturbance=(tagged_union({k: t.section for k, t in disturbances}, disturbances[0][0], "Disturbance")
                     | None, None),
        controller=(controller_union(types, default_of(types)), ...),
        simulation=(SimulationSection, SimulationSection()),
        # loop effects (fjdsc.loop_effects), each off when left out
        actuator=(ActuatorSection | None, None),
        sensors=(SensorsSection | None, None),
        delay=(DelaySection | None, None),
        friction=(FrictionSection | None, None),
        mismatch=(MismatchSection | None, None),
        payload=(PickedPayloadSection | None, None),
        compare=(compare_section(types) | None, None),
    )


#: Location parts that start with this name a union member, not a key (left out of dotted keys).
UNION_TAG_MARK = "*"
