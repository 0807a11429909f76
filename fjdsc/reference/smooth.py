"""Smooth switches of time written once for numbers and CasADi symbols: a clip to [0, 1] and the quintic rise.

Disturbances (``disturbance_step``, ``disturbance_pulse``) and the payload's pick-up (``fjdsc.loop_effects.payload``)
switch on and off through ``smooth_rise``, so that the plant's right-hand side stays C² for the integrators.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from fjdsc.reference.base import smoothstep5


def clipped_unit(x: Any, ops: Any = None) -> Any:
    """x clipped to [0, 1], elementwise; numbers (``ops`` None) or in the namespace ``ops`` (``ops.where``)."""
    if ops is None:
        return np.clip(x, 0.0, 1.0)
    return ops.where(x > 1.0, 0.0 * x + 1.0, ops.where(x < 0.0, 0.0 * x, x))


def smooth_rise(x: Any, ops: Any = None) -> Any:
    """w(x) = 10x³ − 15x⁴ + 6x⁵ of x clipped to [0, 1]: 0 for x <= 0, 1 for x >= 1, C² everywhere (w' = w'' = 0
    at both ends); ∫₀¹ w dx = 1/2."""
    return smoothstep5(clipped_unit(x, ops))[0]


def unit_step(x: Any, ops: Any = None) -> Any:
    """1 where x >= 0, else 0, elementwise: a true step (a discontinuity), numbers or in ``ops``."""
    if ops is None:
        return np.where(np.asarray(x) >= 0.0, 1.0, 0.0)
    return ops.where(x >= 0.0, 0.0 * x + 1.0, 0.0 * x)


def magnitude(x: Any, ops: Any = None) -> Any:
    """|x| elementwise, numbers or in ``ops`` (through ``ops.where``)."""
    if ops is None:
        return np.abs(x)
    return ops.where(x < 0.0, -x, x)
