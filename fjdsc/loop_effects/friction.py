"""Joint friction of the plant (the controller does not know it): motor-side viscous and Coulomb, link-side viscous.

.. math::
    \\tau_{f,m} = b_m \\dot q_m + f_c \\tanh(\\dot q_m / w), \\qquad \\tau_{f,l} = b_l \\dot q

The Coulomb term is smoothed by tanh over the width w [rad/s]: at |q̇_m| = w it
gives 76 % of f_c, at 3 w 99.5 %. It enters eqs. (1)-(2) as

    D q̈ + C q̇ + G + K (q − q_m) + τ_f,l = τ_ext,   J q̈_m + K (q_m − q) + τ_f,m = u.

Written once for numpy arrays and CasADi expressions (``lib`` is ``numpy`` or ``casadi``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np

from fjdsc.errors import ConfigError, quoted
from fjdsc.validation.arguments import per_joint
from fjdsc.validation.runtime import MAX_JOINTS, Refused, checked, real_array, whole_number

#: Width of the tanh smoothing of Coulomb friction when none is given [rad/s].
DEFAULT_COULOMB_WIDTH = 0.01
#: The unit of each coefficient.
UNITS = {"motor_viscous": "N.m.s/rad", "motor_coulomb": "N.m", "coulomb_width": "rad/s", "link_viscous": "N.m.s/rad"}


def _coefficient(value: Any, name: str) -> np.ndarray:
    """A coefficient as a float array (0-d or 1-d): finite, >= 0 (the width > 0).

    Raises:
        ConfigError: naming the coefficient, its unit and what was given.
    """
    what = "finite and > 0" if name == "coulomb_width" else "finite and >= 0"
    try:
        arr = real_array(value)
    except Refused as e:
        raise ConfigError(f"Friction: {name} must be a number or one per joint [{UNITS[name]}], "
                          f"{what}; got {e.reason}") from None
    if arr.ndim > 1 or arr.size == 0 or np.any(arr <= 0 if name == "coulomb_width" else arr < 0):
        raise ConfigError(f"Friction: {name} must be a number or one per joint [{UNITS[name]}], {what}; "
                          f"got {quoted(arr.tolist())}")
    return arr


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

    def __post_init__(self) -> None:
        """Each coefficient as a float array of one length n (a number is taken for every joint)."""
        arrays = {f.name: _coefficient(getattr(self, f.name), f.name) for f in dataclasses.fields(self)}
        sizes = {name: a.size for name, a in arrays.items() if a.ndim == 1}
        if len(set(sizes.values())) > 1:
            listed = ", ".join(f"{name} {size}" for name, size in sizes.items())
            raise ConfigError(f"Friction: the coefficients must have one entry per joint each, got entries: {listed}")
        n = next(iter(sizes.values()), 1)
        for name, arr in arrays.items():
            setattr(self, name, np.full(n, float(arr)) if arr.ndim == 0 else arr)

    @classmethod
    def per_joint(cls, n: int, motor_viscous: Any = 0.0, motor_coulomb: Any = 0.0,
                  coulomb_width: Any = DEFAULT_COULOMB_WIDTH, link_viscous: Any = 0.0) -> Friction:
        """Friction from numbers (every joint) or n values each.

        Raises:
            ConfigError: n not a number of joints, a negative or non-finite coefficient, a width <= 0,
                or a wrong length (naming the coefficient).
        """
        n = checked(whole_number, n, 1, MAX_JOINTS, owner="Friction.per_joint", name="n",
                    expected=f"a number of joints in [1, {MAX_JOINTS:,}]")
        values = dict(motor_viscous=motor_viscous, motor_coulomb=motor_coulomb, coulomb_width=coulomb_width,
                      link_viscous=link_viscous)
        return cls(**{name: per_joint(value, n, name, UNITS[name]) for name, value in values.items()})

    def motor_torque(self, dq_m: Any, lib: Any = np) -> Any:
        """τ_f,m = b_m q̇_m + f_c tanh(q̇_m / w) [N.m] on the motor side."""
        c = (lambda v: v) if lib is np else lib.DM
        return c(self.motor_viscous) * dq_m + c(self.motor_coulomb) * lib.tanh(dq_m / c(self.coulomb_width))

    def link_torque(self, dq: Any, lib: Any = np) -> Any:
        """τ_f,l = b_l q̇ [N.m] on the link side."""
        return (self.link_viscous if lib is np else lib.DM(self.link_viscous)) * dq
