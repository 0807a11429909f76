"""The DSC's gains as one vector: the input of its compiled ``Controller.step`` (``fjdsc.controllers.compiled``).

The gains are an input of the C form of the law, not constants of it, so one
library serves every gain set of an arm, and scheduled gains are evaluated at
each step with numpy (``AdaptiveDSC.step_parameters``).
"""

from __future__ import annotations

import numpy as np

from fjdsc.controllers.dsc.gains import gain_sizes
from fjdsc.controllers.dsc.law import GainValues


def gain_layout(n: int, p: int) -> list[int]:
    """Length of each field of ``GainValues`` in the stacked gain input (``DSCGains``' declared sizes)."""
    return list(gain_sizes(n, p).values())


def stacked_gains(g: GainValues) -> np.ndarray:
    """The gains as one vector, in ``GainValues`` order."""
    return np.concatenate([np.atleast_1d(np.asarray(v, dtype=float)) for v in g])


def split_gains(stacked, n: int, p: int) -> GainValues:
    """The inverse of ``stacked_gains`` on a vector (an SX column): each field a slice of it."""
    bounds = np.cumsum([0] + gain_layout(n, p))
    return GainValues(*(stacked[int(a) : int(b)] for a, b in zip(bounds[:-1], bounds[1:])))
