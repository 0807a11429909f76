"""Link-side torques τ_ext(t) [N.m] on the plant (eq. 1's disturbance)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from fjdsc.reference.base import functions
from fjdsc.reference.plugin import DisturbanceType, TrajectoryContext
from fjdsc.schema_types.section import Section
from fjdsc.schema_types.values import PositiveVector, Vector


@dataclass(frozen=True)
class SinusoidDisturbance:
    """A link-side torque ``amplitude · sin(2π · frequency · t + phase)`` per joint [N.m]."""

    amplitude: np.ndarray
    frequency: np.ndarray
    phase: np.ndarray

    #: The numbers that are inputs of a compiled loop.
    __parameters__ = ("amplitude", "frequency", "phase")

    def __call__(self, t: Any, ops: Any = None) -> Any:
        """τ_ext(t) [N.m]; numbers, or in the namespace ``ops`` (as ``Reference.sample``)."""
        const, sin, _ = functions(ops)
        w = 2.0 * np.pi * const(self.frequency)
        return const(self.amplitude) * sin(w * t + const(self.phase))


class SinusoidDisturbanceSection(Section):
    """``disturbance`` (``type: sinusoid``, the default): a link-side torque amplitude sin(2π frequency t + phase)
    [N.m, Hz, rad]."""

    type: Literal["sinusoid"] = "sinusoid"
    amplitude: Vector
    frequency: PositiveVector
    phase: Vector = 0.0


def build(ctx: TrajectoryContext, section: SinusoidDisturbanceSection) -> SinusoidDisturbance:
    """The sinusoidal torque of ``section``, one entry per joint."""
    return SinusoidDisturbance(**{k: ctx.vector(getattr(section, k), k) for k in ("amplitude", "frequency", "phase")})


TYPE = DisturbanceType("sinusoid", SinusoidDisturbanceSection, build)
