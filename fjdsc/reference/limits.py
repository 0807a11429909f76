"""The arm's joint limits as planned trajectories use them: position ranges that exist, URDF velocity limits.

A URDF joint stated without limits has none here: Pinocchio gives it [0, 0] or a huge range (|x| ≥ 1e3), and
a velocity limit of 0 or inf. These helpers turn that into NaN (no limit), so a trajectory type can tell a
limit from its absence.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from fjdsc.model.rigid import RigidModel

#: A position range this wide [rad or m] is no range (Pinocchio's stand-in for a joint without limits).
NO_RANGE = 1e3


def position_limits(rigid: RigidModel) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper position limit per controlled joint [rad or m]; NaN where the URDF states none."""
    lower, upper = rigid.position_limits()
    bounded = (upper > lower) & (upper - lower < NO_RANGE)
    return np.where(bounded, lower, np.nan), np.where(bounded, upper, np.nan)


def velocity_limits(rigid: RigidModel) -> np.ndarray:
    """The URDF's ``<limit velocity>`` per controlled joint [rad/s or m/s] (Pinocchio's ``velocityLimit`` of
    the model with the locked joints removed, in coordinate order); NaN where the URDF states none (0 or inf)."""
    limits = np.array(rigid.model.velocityLimit, dtype=float).ravel()
    return np.where(np.isfinite(limits) & (limits > 0.0), limits, np.nan)
