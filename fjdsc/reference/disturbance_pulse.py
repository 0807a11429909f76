"""``disturbance: {type: pulse}``: an impact, a smooth bump of torque of given peak, time and width.

.. math::
    \\tau_{ext,i}(t) = A_i \\, w\\!\\left(1 - \\frac{2\\,|t - t_{c,i}|}{W_i}\\right)

with A the peak ``amplitude`` [N.m] reached at the centre t_c = ``time`` [s], W the ``width`` [s] (the torque is
zero outside [t_c − W/2, t_c + W/2]) and w the quintic smoothstep clipped to [0, 1]
(``fjdsc.reference.smooth.smooth_rise``): a rise over W/2 and its mirror image, C² everywhere (the peak is
flat to second order). Since ∫₀¹ w = 1/2, the impulse the pulse gives is

.. math::  \\int \\tau_{ext,i}\\, dt = A_i W_i / 2 \\quad [\\mathrm{N.m.s}]

(``PulseDisturbance.impulse``). Each of A, t_c and W is one value or one per joint.

Example::

    disturbance:
      type: pulse
      amplitude: [0.0, 20.0]  # [N.m], the peak
      time: 1.5               # [s], the centre
      width: 0.02             # [s]: an impulse of 20 x 0.02 / 2 = 0.2 N.m.s on joint 2
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from fjdsc.reference.base import functions
from fjdsc.reference.plugin import DisturbanceType, TrajectoryContext
from fjdsc.reference.smooth import magnitude, smooth_rise
from fjdsc.schema_types.section import Section
from fjdsc.schema_types.values import PositiveVector, Vector


@dataclass(frozen=True)
class PulseDisturbance:
    """τ_ext = amplitude · w(1 − 2|t − time| / width) per joint [N.m]: a bump of peak ``amplitude`` at ``time``.

    Attributes:
        amplitude: the peak torque, per joint [N.m].
        time: the pulse's centre, per joint [s].
        width: its whole length, per joint [s] (> 0).
    """

    amplitude: np.ndarray
    time: np.ndarray
    width: np.ndarray

    #: The numbers that are inputs of a compiled loop.
    __parameters__ = ("amplitude", "time", "width")

    def __call__(self, t: Any, ops: Any = None) -> Any:
        """τ_ext(t) [N.m]; numbers, or in the namespace ``ops`` (as ``Reference.sample``)."""
        const = functions(ops)[0]
        distance = magnitude(t - const(self.time), ops)
        return const(self.amplitude) * smooth_rise(1.0 - 2.0 * distance / const(self.width), ops)

    def impulse(self) -> np.ndarray:
        """∫ τ_ext dt = amplitude · width / 2 per joint [N.m.s]."""
        return 0.5 * np.asarray(self.amplitude, dtype=float) * np.asarray(self.width, dtype=float)


class PulseDisturbanceSection(Section):
    """``disturbance`` (``type: pulse``): a smooth bump of peak ``amplitude`` [N.m] centred at ``time`` [s], zero
    outside a ``width`` [s]; its impulse is amplitude · width / 2 [N.m.s]."""

    type: Literal["pulse"]
    amplitude: Vector
    time: Vector
    width: PositiveVector


def build(ctx: TrajectoryContext, section: PulseDisturbanceSection) -> PulseDisturbance:
    """The pulse of ``section``, one amplitude, time and width per joint."""
    return PulseDisturbance(*(ctx.vector(getattr(section, k), k) for k in ("amplitude", "time", "width")))


TYPE = DisturbanceType("pulse", PulseDisturbanceSection, build)
