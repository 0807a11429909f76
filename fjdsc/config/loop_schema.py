"""The loop-effect sections of an experiment file: ``actuator``, ``sensors``, ``delay``, ``friction``, ``mismatch``,
``payload``.

Each is optional and off when left out (``fjdsc.loop_effects`` says what each does).
Sizes against the arm are checked by ``fjdsc.experiment.loop_effects`` once the arm
is loaded.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal, cast

from pydantic import BeforeValidator, model_validator
from pydantic_core import PydanticCustomError

from fjdsc.errors import quoted
from fjdsc.loop_effects.delay import MAX_DELAY_SAMPLES
from fjdsc.schema_types.section import Section
from fjdsc.schema_types.values import NonNegativeNumber, PositiveNumber, PositiveVector, Text, number, vector
from fjdsc.validation.runtime import MAX_INDEX


def _integer(value: Any, least: int, most: int) -> int:
    """An integer in [least, most] (a float with an integer value, or YAML 1.1's ``1e3`` text, too); bools refused."""
    if isinstance(value, str):
        try:
            value = number(value)
        except PydanticCustomError:
            pass
    whole = isinstance(value, int) or (isinstance(value, float) and math.isfinite(value) and value.is_integer())
    if isinstance(value, bool) or not whole or not least <= value <= most:
        raise PydanticCustomError(
            "fjdsc",
            "expected an integer in [{least}, {most}], got {got}",
            {"least": least, "most": f"{most:,}" if most < 2**40 else "2^62", "got": quoted(value)},
        )
    return int(value)


def _torque_limit(value: Any) -> Any:
    if value == "urdf":
        return value
    try:
        return vector(value, positive=True)
    except PydanticCustomError:
        raise PydanticCustomError("fjdsc", "expected 'urdf' (the URDF's effort limits) or a positive number or "
                                  "list of them [N.m], got {got}", {"got": quoted(value)}) from None


def _counts(value: Any) -> Any:
    counts = vector(value, positive=True)
    if min(counts if isinstance(counts, tuple) else (counts,)) < 1:
        raise PydanticCustomError(
            "fjdsc", "expected at least 1 count per revolution, got {got}", {"got": quoted(value)}
        )
    return counts


def _point(value: Any, size: int) -> tuple[float, ...]:
    if not isinstance(value, (list, tuple)) or len(value) != size:
        raise PydanticCustomError(
            "fjdsc", "expected a list of {size} numbers, got {got}", {"size": size, "got": quoted(value)}
        )
    return cast("tuple[float, ...]", vector(list(value)))  # a list in, a tuple out


NonNegativeVector = Annotated[Any, BeforeValidator(lambda v: vector(v, nonnegative=True))]
Seed = Annotated[int, BeforeValidator(lambda v: _integer(v, 0, MAX_INDEX))]
#: A delay in samples, at most ``MAX_DELAY_SAMPLES`` (the line is carried in the compiled loop's state).
DelaySamples = Annotated[int, BeforeValidator(lambda v: _integer(v, 1, MAX_DELAY_SAMPLES))]
Counts = Annotated[Any, BeforeValidator(_counts)]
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
    """``sensors.encoder``: counts per revolution (at least 1), link side and motor side (reflected to the joint)."""

    link_counts: Counts | None = None
    motor_counts: Counts | None = None


class SensorsSection(Section):
    """``sensors`` (sampled mode): noise, encoders, and how velocities are obtained."""

    seed: Seed = 0
    noise: NoiseSection | None = None
    encoder: EncoderSection | None = None
    velocity: Literal["measured", "backward_difference", "filtered"] = "measured"
    velocity_filter_hz: PositiveNumber | None = None

    @model_validator(mode="after")
    def _filter(self) -> SensorsSection:
        if self.velocity == "filtered" and self.velocity_filter_hz is None:
            raise PydanticCustomError("fjdsc", "velocity: filtered needs velocity_filter_hz [Hz]")
        if self.velocity != "filtered" and self.velocity_filter_hz is not None:
            raise PydanticCustomError(
                "fjdsc", "velocity_filter_hz is for velocity: filtered, not {v}", {"v": self.velocity}
            )
        return self


class DelaySection(Section):
    """``delay`` (sampled mode): the torque of sample k applied at sample k + ``samples`` (1 to 1,000)."""

    samples: DelaySamples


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


class PickedPayloadSection(Section):
    """``payload``: a body the plant picks up at ``pick_up`` and releases at ``release`` [s] (never when left out);
    the controller is not told (``fjdsc.loop_effects.payload``).

    ``mass`` [kg] centred at ``frame``'s origin plus ``offset`` [m] (in the frame), ``inertia`` about its centre
    (ixx, ixy, ixz, iyy, iyz, izz) [kg.m^2] in the frame's axes (default: a point mass); its mass is blended in
    and out over ``transition`` [s] by the quintic smoothstep, so the dynamics stay smooth for the integrators.

    Example::

        payload:
          mass: 2.0          # [kg]
          frame: tool0
          offset: [0.0, 0.0, 0.05]   # [m], in tool0
          pick_up: 1.0       # [s]
          release: 2.5       # [s], after pick_up
          transition: 0.02   # [s]
    """

    mass: PositiveNumber
    frame: Text
    offset: Point3 = (0.0, 0.0, 0.0)
    inertia: Inertia6 = (0.0,) * 6
    pick_up: NonNegativeNumber = 0.0
    release: PositiveNumber | None = None
    transition: PositiveNumber = 0.02
