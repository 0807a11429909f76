"""Joint friction of the plant (the controller does not know it): motor-side viscous and Coulomb, link-side viscous.

.. math::
    \\tau_{f,m} = b_m \\dot q_m + f_c \\tanh(\\dot q_m / w), \\qquad \\tau_{f,l} = b_l \\dot q

The Coulomb term is smoothed by tanh over the width w [rad/s]: at |q̇_m| = w it
gives 76 % of f_c, at 3 w 99.5 %. It enters eqs. (1)-(2) as

    D q̈ + C q̇ + G + K (q − q_m) + τ_f,l = τ_ext,   J q̈_m + K (q_m − q) + τ_f,m = u.

Written once for numpy arrays and CasADi expressions (``lib`` is ``numpy`` or ``casadi``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..checks import per_joint

#: Width of the tanh smoothing of Coulomb friction when none is given [rad/s].
DEFAULT_COULOMB_WIDTH = 0.01


@dataclass
class Friction:
    """Friction coefficients per joint, reflected to the joint side.

    Attributes:
        motor_viscous: b_m [N.m.s/rad].
        motor_coulomb: f_c [N.m].
        coulomb_width: w, the tanh width of the Coulomb term [rad/s].
        link_viscous: b_l [N.m.s/rad].
    """

    motor_viscous: np.ndarray
    motor_coulomb: np.ndarray
    coulomb_width: np.ndarray
    link_viscous: np.ndarray

    @classmethod
    def per_joint(cls, n: int, motor_viscous: Any = 0.0, motor_coulomb: Any = 0.0,
                  coulomb_width: Any = DEFAULT_COULOMB_WIDTH, link_viscous: Any = 0.0) -> "Friction":
        """Friction from numbers (every joint) or n values each.

        Raises:
            ConfigError: a negative coefficient, a width <= 0, or a wrong length.
        """
        def nonnegative(value, name, unit):
            arr = per_joint(value, n, name, unit)
            if np.any(arr < 0):
                from ..errors import ConfigError

                raise ConfigError(f"{name} must be >= 0 [{unit}], got {arr.tolist()}")
            return arr

        return cls(nonnegative(motor_viscous, "motor_viscous", "N.m.s/rad"),
                   nonnegative(motor_coulomb, "motor_coulomb", "N.m"),
                   per_joint(coulomb_width, n, "coulomb_width", "rad/s", positive=True),
                   nonnegative(link_viscous, "link_viscous", "N.m.s/rad"))

    def motor_torque(self, dq_m: Any, lib: Any = np) -> Any:
        """τ_f,m = b_m q̇_m + f_c tanh(q̇_m / w) [N.m] on the motor side."""
        c = (lambda v: v) if lib is np else lib.DM
        return c(self.motor_viscous) * dq_m + c(self.motor_coulomb) * lib.tanh(dq_m / c(self.coulomb_width))

    def link_torque(self, dq: Any, lib: Any = np) -> Any:
        """τ_f,l = b_l q̇ [N.m] on the link side."""
        return (self.link_viscous if lib is np else lib.DM(self.link_viscous)) * dq
