"""Actuator saturation: the motor torque clipped at a limit per joint.

.. math::  u_{applied} = \\min(\\max(u, -u_{max}), u_{max})

The same clip serves numpy arrays (the scipy engine, a user's loop) and CasADi
expressions (the compiled engines); NaN passes through the numpy clip, so a
diverging law is still seen as such.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from fjdsc.errors import ConfigError, MeasurementError, quoted
from fjdsc.validation.arguments import per_joint
from fjdsc.validation.runtime import checked, real_array


def saturate(u: np.ndarray, limit: np.ndarray | float | None) -> np.ndarray:
    """u [N.m] clipped to [−limit, limit] per joint; u itself when ``limit`` is None.

    Args:
        u: motor torques, length n [N.m], or rows of them, shape (N, n); real numbers (NaN passes
            through, so that a diverging law is still seen as such).
        limit: the largest |u| per joint, one number or length n [N.m], each > 0 (+inf: none), or None (no limit).

    Raises:
        ConfigError: a limit that is not positive numbers (naming ``limit``).
        MeasurementError: u that is not real numbers of shape (n,) or (N, n) (naming ``u``).
    """
    if limit is None:
        return u
    bound = checked(real_array, limit, finite=False, owner="saturate", name="limit",
                    expected="a positive number or one per joint [N.m]")
    if bound.ndim > 1 or not np.all(bound > 0):
        raise ConfigError("saturate: limit must be a positive number or one per joint [N.m], "
                          f"got {quoted(bound.tolist())}")
    arr = checked(real_array, u, finite=False, owner="saturate", name="u", sample=True,
                  expected="torques [N.m] of shape (n,) or (N, n), real numbers")
    if arr.ndim not in (1, 2) or (bound.ndim == 1 and arr.shape[-1] != len(bound)):
        joints = f"{len(bound)}" if bound.ndim == 1 else "n"
        raise MeasurementError(f"saturate: u must have shape ({joints},) or (N, {joints}) [N.m], got shape {arr.shape}",
                               name="u")
    return clip(arr, bound)


def clip(u: np.ndarray, limit: np.ndarray | None) -> np.ndarray:
    """``saturate`` without its checks, for values fjdsc has checked already (the engines' right-hand sides)."""
    return u if limit is None else np.clip(u, -limit, limit)


def saturate_symbolic(u: Any, limit: np.ndarray | None) -> Any:
    """``saturate`` on a CasADi column vector u (SX or MX)."""
    if limit is None:
        return u
    import casadi as ca

    bound = ca.DM(limit)
    return ca.fmin(ca.fmax(u, -bound), bound)


def torque_limits(value: Any, n: int, urdf_limits: np.ndarray) -> np.ndarray:
    """The limit per joint [N.m]: ``"urdf"`` (the URDF's effort limits) or a number / n numbers.

    Args:
        value: ``"urdf"``, one positive number (every joint) or n positive numbers [N.m].
        n: number of joints.
        urdf_limits: the URDF's effort limit per joint, NaN where it states none.

    Raises:
        ConfigError: ``"urdf"`` on an arm whose URDF states no limit for a joint (the message names
            the joints), or values that are not n positive numbers.
    """
    if isinstance(value, str) and value == "urdf":
        missing = np.flatnonzero(~np.isfinite(urdf_limits))
        if len(missing):
            raise ConfigError(f"torque_limit 'urdf': the URDF states no effort limit for joint(s) "
                              f"{', '.join(str(int(j) + 1) for j in missing)}; give the limits [N.m] instead")
        return np.asarray(urdf_limits, dtype=float).copy()
    return per_joint(value, n, "torque limit", "N.m", positive=True)


def saturated_fraction(u: np.ndarray, limit: np.ndarray, rtol: float = 1e-9) -> np.ndarray:
    """Fraction of the rows of u (shape (N, n)) at the limit, per joint: |u| ≥ limit (1 − rtol).

    Raises:
        MeasurementError: u not of shape (N, n) for the n entries of ``limit``.
    """
    u, limit = np.asarray(u, dtype=float), np.asarray(limit, dtype=float)
    if u.ndim != 2 or limit.ndim != 1 or u.shape[1] != len(limit):
        raise MeasurementError(f"saturated_fraction: u must have shape (N, {limit.size}) for {limit.size} limits, "
                               f"got shape {u.shape}", name="u")
    if len(u) == 0:
        return np.zeros(len(limit))
    return np.mean(np.abs(u) >= limit * (1.0 - rtol), axis=0)
