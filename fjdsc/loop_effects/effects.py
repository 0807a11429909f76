"""The loop effects a run applies outside the control law: torque limit, sensors, delay.

Friction and model mismatch belong to the plant (``FlexibleJointPlant.friction``,
``mismatch.true_plant``); what is here acts between the law and the plant:

    measurement = sensors(x_k)  ->  u_cmd = law(measurement)  ->  u = saturate(delay(u_cmd))

Saturation works in both modes; sensors and delay only in sampled mode (they are
defined per sample). Off by default: ``LoopEffects()`` changes nothing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fjdsc.loop_effects.actuator import clip, saturate_symbolic
from fjdsc.loop_effects.delay import shift
from fjdsc.loop_effects.sensors import Sensors


@dataclass
class LoopEffects:
    """What acts between the law and the plant.

    Attributes:
        torque_limit: the largest |u| per joint [N.m], or None.
        sensors: the sensors of a sampled loop, or None (the exact state measured).
        delay: d, samples between a torque's computation and its application (0: none).
    """

    torque_limit: np.ndarray | None = None
    sensors: Sensors | None = None
    delay: int = 0

    @property
    def active(self) -> bool:
        """Whether any effect is on."""
        return self.torque_limit is not None or self.sensors is not None or self.delay > 0

    @property
    def per_sample(self) -> bool:
        """Whether an effect needs sampled mode (sensors, delay)."""
        return self.sensors is not None or self.delay > 0

    def carried_size(self, n: int) -> int:
        """Length of the state the effects carry from sample to sample: the delay line and the estimator."""
        return self.delay * n + (self.sensors.estimator_size if self.sensors is not None else 0)

    def applied(self, u: np.ndarray) -> np.ndarray:
        """The torque the motor gets for a command u [N.m] without delay (continuous mode): u saturated."""
        return clip(u, self.torque_limit)

    def applied_symbolic(self, u):
        """``applied`` on a CasADi expression."""
        return saturate_symbolic(u, self.torque_limit)

    def delayed_symbolic(self, buffer, command, n: int):
        """(applied torque, new delay buffer) in CasADi, saturation included."""
        import casadi as ca

        if self.delay == 0:
            return self.applied_symbolic(command), buffer
        applied, buffer = shift(buffer, command, n, self.delay, lambda parts: ca.vertcat(*parts))
        return self.applied_symbolic(applied), buffer
