"""``disturbance: {type: step}``: a link-side torque switched on at a time, at once or over a smooth rise.

.. math::
    \\tau_{ext,i}(t) = A_i \\, w\\big((t - t_{0,i}) / T_r\\big) \\quad (T_r > 0), \\qquad
    \\tau_{ext,i}(t) = A_i \\, [t \\ge t_{0,i}] \\quad (T_r = 0)

with A the ``amplitude`` [N.m] and t0 the ``time`` [s] (each one value or one per joint), T_r the ``rise``
[s] and w the quintic smoothstep (``fjdsc.reference.smooth.smooth_rise``, C²): a load put on the arm.

A true step (``rise: 0``, the default) is a jump of the plant's right-hand side. Both engines meet it
without special handling: CVODES (continuous mode) fails its error test on the step across t0, cuts its step
size down to the jump and builds up again; scipy's BDF does the same; the sampled modes integrate the plant by fixed
RK4 substeps and see the jump inside one substep (an O(substep) error in that substep only). Measured on the paper's
loop (``configs/paper/baseline.yaml``, 0.3 s, steps of 40 and −25 N.m at 0.1 and 0.15 s): CVODES takes 2,362 steps
against 1,739 undisturbed and 2,087 with a 10 ms rise, and agrees with scipy's BDF to 1e-7 rad
(``tests/reference/test_disturbance.py``): most of the extra work is the loop's fast response to the load, not the
jump. A smooth ``rise`` of a few milliseconds is the physical model of a load put on.

Example::

    disturbance:
      type: step
      amplitude: [0.0, 5.0]   # [N.m] per joint
      time: 1.0               # [s]
      rise: 0.01              # [s], 0: a true step
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from fjdsc.errors import ConfigError, quoted
from fjdsc.reference.base import functions
from fjdsc.reference.plugin import DisturbanceType, TrajectoryContext
from fjdsc.reference.smooth import smooth_rise, unit_step
from fjdsc.schema_types.section import Section
from fjdsc.schema_types.values import NonNegativeNumber, Vector


@dataclass(frozen=True)
class StepDisturbance:
    """τ_ext = amplitude · w((t − time) / rise) per joint [N.m]; a true step at ``time`` when ``rise`` is 0.

    Attributes:
        amplitude: the torque after the step, per joint [N.m].
        time: when it starts, per joint [s].
        rise: T_r [s], the length of the smooth rise (0: a true step). A number of the loop's structure.
    """

    amplitude: np.ndarray
    time: np.ndarray
    rise: float = 0.0

    #: The numbers that are inputs of a compiled loop (``rise`` is its structure: 0 or not changes the graph).
    __parameters__ = ("amplitude", "time")

    def __post_init__(self) -> None:
        if not (np.isfinite(self.rise) and self.rise >= 0.0):
            raise ConfigError("expected a finite duration >= 0 [s]", key="disturbance.rise", got=quoted(self.rise))

    def __call__(self, t: Any, ops: Any = None) -> Any:
        """τ_ext(t) [N.m]; numbers, or in the namespace ``ops`` (as ``Reference.sample``)."""
        const = functions(ops)[0]
        since = t - const(self.time)
        switch = smooth_rise(since / self.rise, ops) if self.rise > 0.0 else unit_step(since, ops)
        return const(self.amplitude) * switch


class StepDisturbanceSection(Section):
    """``disturbance`` (``type: step``): a torque ``amplitude`` [N.m] from ``time`` [s] on, smoothed over ``rise``
    [s] (0: a true step)."""

    type: Literal["step"]
    amplitude: Vector
    time: Vector
    rise: NonNegativeNumber = 0.0


def build(ctx: TrajectoryContext, section: StepDisturbanceSection) -> StepDisturbance:
    """The step of ``section``, one amplitude and time per joint."""
    return StepDisturbance(ctx.vector(section.amplitude, "amplitude"), ctx.vector(section.time, "time"),
                           float(section.rise))


TYPE = DisturbanceType("step", StepDisturbanceSection, build)
