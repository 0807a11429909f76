"""The loop-effect sections of an experiment file: ``actuator``, ``sensors``, ``delay``, ``friction``, ``mismatch``.

Each is optional and off when left out (``fjdsc.loop`` says what each does).
Sizes against the arm are checked by ``fjdsc.config.loop_effects`` once the arm
is loaded.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import BeforeValidator, model_validator
from pydantic_core import PydanticCustomError

from ..errors import quoted
from .section import Section
from .values import PositiveNumber, PositiveVector, Text, vector


def _integer(value: Any, least: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
            or value != int(value) or value < least or abs(value) > 2**62:
        raise PydanticCustomError("fjdsc", "expected an integer >= {least}, got {got}", {"least": least, "got": quoted(value)})
    return int(value)


def _torque_limit(value: Any) -> Any:
    if value == "urdf":
        return value
    try:
        return vector(value, positive=True)
    except PydanticCustomError:
        raise PydanticCustomError("fjdsc", "expected 'urdf' (the URDF's effort limits) or a positive number or "
                                  "list of them [N.m], got {got}", {"got": quoted(value)}) from None


def _point(value: Any, size: int) -> tuple[float, ...]:
    if not isinstance(value, (list, tuple)) or len(value) != size:
        raise PydanticCustomError("fjdsc", "expected a list of {size} numbers, got {got}", {"size": size, "got": quoted(value)})
    return tuple(vector(list(value)))


NonNegativeVector = Annotated[Any, BeforeValidator(lambda v: vector(v, nonnegative=True))]
Seed = Annotated[int, BeforeValidator(lambda v: _integer(v, 0))]
SampleCount = Annotated[int, BeforeValidator(lambda v: _integer(v, 1))]
TorqueLimit = Annotated[Any, BeforeValidator(_torque_limit)]
Point3 = Annotated[tuple[float, ...], BeforeValidator(lambda v: _point(v, 3))]
Inertia6 = Annotated[tuple[float, ...], BeforeValidator(lambda v: _point(v, 6))]


class ActuatorSection(Section):
    """``actuator``: the motor torque clipped at ``torque_limit`` (``urdf``: the URDF's effort limits) [N.m]."""

    torque_limit: TorqueLimit


class NoiseSection(Section):
    """``sensors.noise``: Gaussian noise, standard deviation per signal [rad, rad/s], one or per joint."""

    q: NonNegativeVector = 0.0
    dq: NonNegativeVector = 0.0
    q_m: NonNegativeVector = 0.0
    dq_m: NonNegativeVector = 0.0


class EncoderSection(Section):
    """``sensors.encoder``: counts per revolution, link side and motor side (reflected to the joint)."""

    link_counts: PositiveVector | None = None
    motor_counts: PositiveVector | None = None


class SensorsSection(Section):
    """``sensors`` (sampled mode): noise, encoders, and how velocities are obtained."""

    seed: Seed = 0
    noise: NoiseSection | None = None
    encoder: EncoderSection | None = None
    velocity: Literal["measured", "backward_difference", "filtered"] = "measured"
    velocity_filter_hz: PositiveNumber | None = None

    @model_validator(mode="after")
    def _filter(self) -> "SensorsSection":
        if self.velocity == "filtered" and self.velocity_filter_hz is None:
            raise PydanticCustomError("fjdsc", "velocity: filtered needs velocity_filter_hz [Hz]")
        if self.velocity != "filtered" and self.velocity_filter_hz is not None:
            raise PydanticCustomError("fjdsc", "velocity_filter_hz is for velocity: filtered, not {v}", {"v": self.velocity})
        return self


class DelaySection(Section):
    """``delay`` (sampled mode): the torque of sample k applied at sample k + ``samples``."""

    samples: SampleCount


class FrictionSection(Section):
    """``friction``: the plant's friction (the controller does not know it), one value or one per joint."""

    motor_viscous: NonNegativeVector = 0.0
    motor_coulomb: NonNegativeVector = 0.0
    coulomb_width: PositiveVector = 0.01
    link_viscous: NonNegativeVector = 0.0


class PayloadSection(Section):
    """``mismatch.payload``: a body at ``frame``: mass [kg], centre of mass [m], inertia about it
    (ixx, ixy, ixz, iyy, iyz, izz) [kg.m^2], in the frame's axes."""

    frame: Text
    mass: PositiveNumber
    com: Point3 = (0.0, 0.0, 0.0)
    inertia: Inertia6 = (0.0,) * 6


class MismatchSection(Section):
    """``mismatch``: the true plant against the nominal one the controller is sized from."""

    payload: PayloadSection | None = None
    link_mass_scale: PositiveVector = 1.0
    stiffness_scale: PositiveVector = 1.0
    motor_inertia_scale: PositiveVector = 1.0



