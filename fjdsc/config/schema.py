"""The experiment file as typed sections (pydantic v2): every key known, every value checked once.

Sizes that depend on the arm (n joints, p base parameters) are checked by
``sizing.for_arm`` once the arm is loaded; everything else is checked here.
Pydantic was chosen over hand-written checks because its error locations give
the dotted key of every failure for free, and its models document the file
format in one place. See ``configs/paper/baseline.yaml`` for a commented file.
"""

from __future__ import annotations

import difflib
from typing import Annotated, Any, Literal, Union

from pydantic import BaseModel, ConfigDict, Discriminator, Field, Tag, model_validator
from pydantic_core import PydanticCustomError

from ..errors import quoted
from .values import (
    Gravity, NameList, RobotName, NonNegativeNumber, NumberList, RunName, Number, PositiveNumber, PositiveOrInf, PositiveVector, Text, Vector,
)

GAIN_NAMES = ("Lambda1", "Lambda2", "Lambda3", "Lambda4", "tau1", "tau2",
              "Gamma1", "Gamma2", "Gamma3", "Gamma4", "eta1", "eta2", "eta3", "eta4")
#: Most samples a run records (rows of timeseries.csv): 1e6 rows of ~100 columns is ~0.8 GB in memory.
MAX_OUTPUT_SAMPLES = 1e6
#: Most control samples of a sampled run.
MAX_CONTROL_SAMPLES = 1e9
#: Most RK4 substeps of the plant in one sample period (the compiled sampled mode unrolls them in its graph).
MAX_SUBSTEPS = 200


class Section(BaseModel):
    """A mapping whose keys are all known: an unknown key is named with the keys that exist."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    @model_validator(mode="before")
    @classmethod
    def _known_keys(cls, data: Any) -> Any:
        if not isinstance(data, dict):
            raise PydanticCustomError("fjdsc", "expected a mapping of keys ({keys}), got {got}",
                                      {"keys": ", ".join(cls.model_fields), "got": quoted(data)})
        for key in data:
            if not isinstance(key, str) or key not in cls.model_fields:
                close = difflib.get_close_matches(str(key), list(cls.model_fields), n=1) if isinstance(key, str) else []
                hint = f" (did you mean '{close[0]}'?)" if close else ""
                raise PydanticCustomError(
                    "unknown_key", "unknown key{hint}; expected one of {keys}",
                    {"key": key[:80] if isinstance(key, str) and key.isprintable() else quoted(key), "hint": hint,
                     "keys": ", ".join(cls.model_fields)},
                )
        return data


class RobotSection(Section):
    """``robot``: which arm, what is locked, gravity."""

    urdf: Text | None = None
    name: RobotName | None = None
    locked_joints: NameList = ()
    locked_positions: NumberList | None = None
    gravity: Gravity = (0.0, 0.0, -9.81)

    @model_validator(mode="after")
    def _one_source(self) -> "RobotSection":
        if (self.urdf is None) == (self.name is None):
            raise PydanticCustomError("fjdsc", "give exactly one of 'urdf' (a path) or 'name' (a robot name)")
        if self.locked_positions is not None and len(self.locked_positions) != len(self.locked_joints):
            raise PydanticCustomError("fjdsc", "locked_positions has {got} entries, expected one per locked joint ({n})",
                                      {"got": len(self.locked_positions), "n": len(self.locked_joints)})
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


class ReferenceSection(Section):
    """``reference``: q_d = offset + amplitude sin(2π frequency t + phase) [rad, Hz, rad]."""

    type: Literal["sinusoid"] = "sinusoid"
    amplitude: Vector
    frequency: PositiveVector
    phase: Vector = 0.0
    offset: Vector = 0.0
    start_ramp: NonNegativeNumber = 0.0  # [s]: q_d blended from the initial posture into the sinusoid (0: none)


class DisturbanceSection(Section):
    """``disturbance``: a link-side torque amplitude sin(2π frequency t + phase) [N.m, Hz, rad]."""

    type: Literal["sinusoid"] = "sinusoid"
    amplitude: Vector
    frequency: PositiveVector
    phase: Vector = 0.0


class SinSchedule(Section):
    """A gain ``offset + amplitude sin(omega t + phase)`` (the paper's Γ sin(t) of Figure 4)."""

    schedule: Literal["sin"]
    amplitude: PositiveVector
    omega: Number = 1.0
    phase: Number = 0.0
    offset: Vector = 0.0


def _gain_form(value: Any) -> str:
    return "*schedule" if isinstance(value, dict) else "*value"


#: A gain: a positive number, a positive list, or a schedule.
Gain = Annotated[
    Union[Annotated[SinSchedule, Tag("*schedule")], Annotated[PositiveVector, Tag("*value")]],
    Discriminator(_gain_form),
]


class ExplicitGains(Section):
    """``controller.gains`` given value by value (eqs. 10-38); τ are constants [s]."""

    Lambda1: Gain
    Lambda2: Gain
    Lambda3: Gain
    Lambda4: Gain
    tau1: PositiveVector
    tau2: PositiveVector
    Gamma1: Gain
    Gamma2: Gain
    Gamma3: Gain
    Gamma4: Gain
    eta1: Gain
    eta2: Gain
    eta3: Gain
    eta4: Gain


class SuggestOptions(Section):
    """Options of ``fjdsc.tuning.suggest_gains`` (docs/gain_selection.md); what is left out takes its default."""

    bandwidth: PositiveNumber | None = None
    ratio: PositiveNumber | None = None
    error_budget: PositiveNumber | None = None
    adaptation_time: PositiveNumber | None = None
    leakage_bias: PositiveNumber | None = None
    drift_fraction: PositiveNumber | None = None

    @model_validator(mode="after")
    def _ranges(self) -> "SuggestOptions":
        if self.ratio is not None and not self.ratio > 1:
            raise PydanticCustomError("fjdsc", "ratio must be > 1 (each loop faster than the one it serves), got {got}",
                                      {"got": self.ratio})
        if self.drift_fraction is not None and not self.drift_fraction <= 1:
            raise PydanticCustomError("fjdsc", "drift_fraction must be in (0, 1], got {got}", {"got": self.drift_fraction})
        return self

    def given(self) -> dict[str, float]:
        """The options that were set, as keyword arguments of ``suggest_gains``."""
        return {k: v for k, v in self.model_dump().items() if v is not None}


class SuggestedGains(Section):
    """``controller.gains: {suggest: {...}}``: gains from the arm's D(q), K, J and reference."""

    suggest: SuggestOptions | None = None

    def options(self) -> dict[str, float]:
        """The procedure's options that were given."""
        return self.suggest.given() if self.suggest is not None else {}


def _gains_form(value: Any) -> str:
    return "*suggest" if isinstance(value, dict) and "suggest" in value else "*explicit"


Gains = Annotated[
    Union[Annotated[SuggestedGains, Tag("*suggest")], Annotated[ExplicitGains, Tag("*explicit")]],
    Discriminator(_gains_form),
]


class ThetaHat0(Section):
    """``controller.theta_hat0``: a fraction of the nominal values, or the four vectors."""

    fraction: NonNegativeNumber | None = None
    theta1: Vector | None = None
    theta2: Vector | None = None
    theta3: Vector | None = None
    theta4: Vector | None = None

    @model_validator(mode="after")
    def _one_form(self) -> "ThetaHat0":
        thetas = {k: getattr(self, k) for k in ("theta1", "theta2", "theta3", "theta4")}
        given = [k for k, v in thetas.items() if v is not None]
        if self.fraction is not None and given:
            raise PydanticCustomError("fjdsc", "give either 'fraction' or explicit theta1..theta4, not both")
        if self.fraction is None:
            if not given:
                raise PydanticCustomError("fjdsc", "give 'fraction' (of nominal) or theta1, theta2, theta3, theta4")
            missing = [k for k, v in thetas.items() if v is None]
            if missing:
                raise PydanticCustomError("fjdsc", "missing {missing} (or give 'fraction')", {"missing": ", ".join(missing)})
        return self


class ControllerSection(Section):
    """``controller`` of type ``adaptive_dsc`` (the default): the law, its gains and θ̂(0)."""

    type: Literal["adaptive_dsc"] = "adaptive_dsc"
    gains: Gains
    theta_hat0: ThetaHat0 = ThetaHat0(fraction=0.0)


class DSCKnownSection(Section):
    """``controller`` of type ``dsc_known``: the DSC with the true θ and adaptation off (Γ = η = 0).

    ``gains`` as for ``adaptive_dsc`` (Γ and η are replaced by 0); default: the suggested gains.
    """

    type: Literal["dsc_known"]
    gains: Gains = SuggestedGains()


class LinkGains(Section):
    """Gains of a link-side error law: explicit Kp [1/s^2], Kd [1/s], or the rule's bandwidth [rad/s] and damping.

    Left out, Kp = ω², Kd = 2 ζ ω per joint (ω = ``bandwidth``, default 10 rad/s; ζ = ``damping``, default 1).
    """

    bandwidth: PositiveNumber | None = None
    damping: PositiveNumber | None = None
    Kp: PositiveVector | None = None
    Kd: PositiveVector | None = None

    def given(self) -> dict[str, Any]:
        """The keys that were set, as keyword arguments of the controller's ``for_arm``."""
        return {k: v for k, v in self.model_dump().items() if v is not None}


class CompositeGains(LinkGains):
    """``singular_perturbation`` gains: those of the rigid law plus the fast damping Kv [N.m.s/rad].

    Left out, Kv = 2 ζ_f √(K J) per joint (ζ_f = ``fast_damping``, default 0.7).
    """

    fast_damping: PositiveNumber | None = None
    Kv: PositiveVector | None = None


class ComputedTorqueSection(Section):
    """``controller`` of type ``computed_torque_rigid``: the rigid-model computed torque."""

    type: Literal["computed_torque_rigid"]
    gains: LinkGains = LinkGains()


class PDGravitySection(Section):
    """``controller`` of type ``pd_gravity``: motor-side PD with gravity compensation (Tomei 1991).

    Here Kp [N.m/rad] and Kd [N.m.s/rad] are motor-side torque gains; left out, they follow the
    rule in ``fjdsc.controllers.pd_gravity``.
    """

    type: Literal["pd_gravity"]
    gains: LinkGains = LinkGains()


class SingularPerturbationSection(Section):
    """``controller`` of type ``singular_perturbation``: Spong's composite control (1987)."""

    type: Literal["singular_perturbation"]
    gains: CompositeGains = CompositeGains()


#: The section of each controller type (``fjdsc.controllers.registry`` holds the same names, a test checks).
CONTROLLER_SECTIONS: dict[str, type[Section]] = {
    "adaptive_dsc": ControllerSection,
    "dsc_known": DSCKnownSection,
    "computed_torque_rigid": ComputedTorqueSection,
    "pd_gravity": PDGravitySection,
    "singular_perturbation": SingularPerturbationSection,
}


class UnknownController(BaseModel):
    """A ``controller`` whose type is none of the known ones: its error lists them."""

    model_config = ConfigDict(extra="ignore", frozen=True)
    type: Literal[tuple(CONTROLLER_SECTIONS)]  # type: ignore[valid-type]


def _controller_form(value: Any) -> str:
    kind = value.get("type", "adaptive_dsc") if isinstance(value, dict) else "adaptive_dsc"
    return f"*{kind}" if isinstance(kind, str) and kind in CONTROLLER_SECTIONS else "*unknown"


#: ``controller``: one section per type, chosen by ``type`` (default ``adaptive_dsc``).
AnyController = Annotated[
    Union[tuple(Annotated[section, Tag(f"*{name}")] for name, section in CONTROLLER_SECTIONS.items())
          + (Annotated[UnknownController, Tag("*unknown")],)],  # type: ignore[valid-type]
    Discriminator(_controller_form),
]


class SimulationSection(Section):
    """``simulation``: the fields of ``fjdsc.simulation.SimulationOptions`` (a test holds the two equal)."""

    duration: PositiveNumber = 5.0
    mode: Literal["continuous", "sampled"] = "continuous"
    engine: Literal["cvodes", "scipy"] = "cvodes"
    method: Literal["BDF", "Radau", "LSODA"] = "BDF"
    rtol: PositiveNumber = 1e-6
    atol: PositiveNumber = 1e-8
    max_step: PositiveOrInf = float("inf")
    output_rate: PositiveNumber = 1000.0
    sample_rate: PositiveNumber = 1000.0
    plant_substep: PositiveNumber = 1e-4
    divergence_limit: PositiveNumber = 1e4
    max_wall_time: PositiveOrInf = 600.0

    @model_validator(mode="after")
    def _bounded_work(self) -> "SimulationSection":
        rows = self.duration * self.output_rate
        if rows > MAX_OUTPUT_SAMPLES:
            raise PydanticCustomError(
                "fjdsc", "duration x output_rate records {rows} samples, at most {most}: lower output_rate",
                {"rows": f"{rows:.3g}", "most": f"{MAX_OUTPUT_SAMPLES:.0e}"})
        if self.mode == "sampled" and self.duration * self.sample_rate < 1:
            raise PydanticCustomError("fjdsc", "duration x sample_rate is {n}: fewer than one control sample",
                                      {"n": f"{self.duration * self.sample_rate:.3g}"})
        if self.mode == "sampled" and 1.0 / (self.sample_rate * self.plant_substep) > MAX_SUBSTEPS:
            raise PydanticCustomError(
                "fjdsc", "a sample period of {h} s is {k} plant substeps of {dt} s, at most {most}: raise sample_rate "
                "or plant_substep", {"h": f"{1 / self.sample_rate:.3g}", "k": f"{1 / (self.sample_rate * self.plant_substep):.3g}",
                                     "dt": f"{self.plant_substep:.3g}", "most": f"{MAX_SUBSTEPS:g}"})
        if self.mode == "sampled" and self.duration * self.sample_rate > MAX_CONTROL_SAMPLES:
            raise PydanticCustomError(
                "fjdsc", "duration x sample_rate is {n} control samples, at most {most}: lower sample_rate",
                {"n": f"{self.duration * self.sample_rate:.3g}", "most": f"{MAX_CONTROL_SAMPLES:.0e}"})
        return self


class ExperimentConfig(Section):
    """A whole experiment file (after ``extends`` and ``--set`` are merged in)."""

    name: RunName | None = None
    description: Annotated[str, Field(max_length=100_000)] = ""
    robot: RobotSection
    joints: JointsSection
    initial_state: InitialStateSection | None = None
    reference: ReferenceSection
    disturbance: DisturbanceSection | None = None
    controller: AnyController
    simulation: SimulationSection = SimulationSection()



#: Location parts that start with this name a union member, not a key (left out of dotted keys).
UNION_TAG_MARK = "*"
