"""What every desired trajectory is: ``sample(t)`` gives q_d, q̇_d, q̈_d (Assumption 3), and the smooth start."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any

import numpy as np


class Reference(ABC):
    """A desired trajectory; ``sample(t)`` gives (q_d, q̇_d, q̈_d) [rad, rad/s, rad/s^2].

    ``sample(t, ops)`` evaluates the same expressions in another namespace of array operations (those of
    the law's ``ArrayOps``, ``concat``, ``sin``, ``const``, ``where``, and ``cos``), e.g. on CasADi symbols:
    the compiled engines run any reference that implements it (``fjdsc.simulation.compiled.graph``).
    """

    n: int

    #: Whether ``sample(t, ops)`` on CasADi symbols is a table lookup (one call of a CasADi function on the
    #: reference's arrays, ``PiecewisePolynomialReference``) rather than a closed form: the compiled loop then
    #: composes its law and plant with that call in MX (``fjdsc.simulation.compiled.graph``), so that the
    #: integrator's Jacobian does not copy the table once per state.
    tabled: bool = False

    @abstractmethod
    def sample(self, t: Any, ops: Any = None) -> tuple[Any, Any, Any]:
        """q_d(t), q̇_d(t), q̈_d(t), each of length n; numbers when ``ops`` is None, else in ``ops``' namespace."""

    def on_grid(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """q_d, q̇_d, q̈_d at every time of ``t`` [s], each shape (len(t), n) (a type may do it without a loop)."""
        samples = [self.sample(float(ti)) for ti in np.asarray(t, dtype=float)]
        return tuple(np.array(x, dtype=float).reshape(len(samples), -1) for x in zip(*samples))  # type: ignore[return-value]

    def horizon(self) -> float:
        """The span [s] over which the reference shows all it does, from t = 0: one period of a periodic one, the
        length of a finite one (10 s unless a type knows better). Gain procedures sample it."""
        return 10.0

    def position_range(self, duration: float = 10.0) -> tuple[np.ndarray, np.ndarray]:
        """The lowest and highest q_d per joint [rad] over [0, duration] (2,001 times; exact where a type knows)."""
        q = self.on_grid(np.linspace(0.0, duration, 2001))[0]
        return q.min(axis=0), q.max(axis=0)

    def amplitude_per_joint(self) -> np.ndarray:
        """Half the peak-to-peak range of q_d per joint [rad] over 10 s, the scale of relative errors."""
        low, high = self.position_range(10.0)
        return 0.5 * (high - low)

    def run_files(self) -> dict[str, str]:
        """Files a run folder keeps beside its time series, name -> text (a Cartesian path's joint trajectory)."""
        return {}


def smoothstep5(x):
    """The quintic smoothstep w(x) = 10x³ − 15x⁴ + 6x⁵ on x in [0, 1] and w', w'' (C²: w' = w'' = 0 at both ends).

    Works on numbers, arrays and CasADi expressions alike (no branches); clip x to [0, 1] first.
    """
    w = x * x * x * (10.0 + x * (-15.0 + 6.0 * x))
    dw = 30.0 * x * x * (1.0 - x) * (1.0 - x)
    ddw = 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x)
    return w, dw, ddw


def ramped(start, T: float, tau, q, dq, ddq):
    """q_d blended from ``start`` into (q, q̇, q̈) by w(t/T): q_d = start + w·(q − start), and its derivatives.

    ``tau = t / T`` clipped to [0, 1]; the chain rule gives q̇_d = w'/T·(q − start) + w·q̇ and
    q̈_d = w''/T²·(q − start) + 2w'/T·q̇ + w·q̈. Numbers, arrays or CasADi expressions.
    """
    w, dw, ddw = smoothstep5(tau)
    d = q - start
    return start + w * d, dw / T * d + w * dq, ddw / (T * T) * d + 2.0 * dw / T * dq + w * ddq


def functions(ops: Any) -> tuple[Any, Any, Any]:
    """(const, sin, cos) of the namespace ``ops`` (numpy when None)."""
    if ops is None:
        return (lambda v: v), np.sin, np.cos
    return ops.const, ops.sin, ops.cos
