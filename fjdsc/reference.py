"""Desired link trajectories q_d(t) with their first two derivatives (Assumption 3)."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any

import numpy as np

from fjdsc.errors import ConfigError, quoted


class Reference(ABC):
    """A desired trajectory; ``sample(t)`` gives (q_d, q̇_d, q̈_d) [rad, rad/s, rad/s^2].

    ``sample(t, ops)`` evaluates the same expressions in another namespace of array operations (those of
    the law's ``ArrayOps``, ``concat``, ``sin``, ``const``, ``where``, and ``cos``), e.g. on CasADi symbols:
    the compiled engines run any reference that implements it (``fjdsc.simulation.compiled.graph``).
    """

    n: int

    @abstractmethod
    def sample(self, t: Any, ops: Any = None) -> tuple[Any, Any, Any]:
        """q_d(t), q̇_d(t), q̈_d(t), each of length n; numbers when ``ops`` is None, else in ``ops``' namespace."""

    def amplitude_per_joint(self) -> np.ndarray:
        """Half the peak-to-peak range of q_d per joint [rad] over 10 s, the scale of relative errors."""
        t = np.linspace(0.0, 10.0, 2001)
        qd = np.array([self.sample(ti)[0] for ti in t])
        return 0.5 * (qd.max(axis=0) - qd.min(axis=0))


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


@dataclass(frozen=True)
class SinusoidReference(Reference):
    """``q_d = offset + amplitude · sin(2π · frequency · t + phase)`` per joint (the paper: sin(2πt)).

    With ``start_ramp`` T > 0 the trajectory starts at rest at ``start`` and is blended into the
    sinusoid over [0, T] by the quintic smoothstep (``ramped``): q_d(0) = start, q̇_d(0) = q̈_d(0) = 0,
    and q_d, q̇_d, q̈_d continuous and equal to the sinusoid from T on. T = 0 (default): the sinusoid alone.

    Attributes:
        amplitude: per joint [rad].
        frequency: per joint [Hz].
        phase: per joint [rad].
        offset: per joint [rad], the posture the motion is about.
        start_ramp: T [s], the length of the smooth start (0: none).
        start: per joint [rad], the posture the ramp starts from (default: the sinusoid's q_d(0)).
    """

    amplitude: np.ndarray
    frequency: np.ndarray
    phase: np.ndarray
    offset: np.ndarray
    start_ramp: float = 0.0
    start: np.ndarray | None = None

    #: The numbers that are inputs of a compiled loop (the ramp's length T is its structure).
    __parameters__ = ("amplitude", "frequency", "phase", "offset", "start")

    def __post_init__(self) -> None:
        if not (np.isfinite(self.start_ramp) and self.start_ramp >= 0.0):
            raise ConfigError("expected a finite duration >= 0 [s]", key="reference.start_ramp",
                              got=quoted(self.start_ramp))
        if self.start_ramp > 0.0 and self.start is None:
            object.__setattr__(self, "start", self.sinusoid(0.0)[0])

    def sinusoid(self, t: Any, ops: Any = None) -> tuple[Any, Any, Any]:
        """The sinusoid alone at t (no start ramp); numbers, or in the namespace ``ops``."""
        const, sin, cos = _functions(ops)
        amplitude, w = const(self.amplitude), 2.0 * np.pi * const(self.frequency)
        arg = w * t + const(self.phase)
        s, c = sin(arg), cos(arg)
        return const(self.offset) + amplitude * s, amplitude * w * c, -amplitude * w * w * s

    @property
    def n(self) -> int:  # type: ignore[override]
        return len(self.amplitude)

    def sample(self, t: Any, ops: Any = None) -> tuple[Any, Any, Any]:
        base = self.sinusoid(t, ops)
        T = float(self.start_ramp)
        if T <= 0.0:
            return base
        if ops is None:  # numbers: the ramp before T, the sinusoid from T on
            if t >= T:
                return base
            return ramped(np.asarray(self.start, dtype=float), T, max(t, 0.0) / T, *base)
        x = t / T  # symbols: both, chosen elementwise (w(t/T) with t/T clipped to [0, 1])
        tau = ops.where(x > 1.0, 0.0 * x + 1.0, ops.where(x < 0.0, 0.0 * x, x))
        blend = ramped(ops.const(self.start), T, tau, *base)
        return tuple(ops.where(t >= T, b, r) for b, r in zip(base, blend))

    def amplitude_per_joint(self) -> np.ndarray:
        return np.abs(self.amplitude)


@dataclass(frozen=True)
class SinusoidDisturbance:
    """A link-side torque ``amplitude · sin(2π · frequency · t + phase)`` per joint [N.m]."""

    amplitude: np.ndarray
    frequency: np.ndarray
    phase: np.ndarray

    #: The numbers that are inputs of a compiled loop.
    __parameters__ = ("amplitude", "frequency", "phase")

    def __call__(self, t: Any, ops: Any = None) -> Any:
        """τ_ext(t) [N.m]; numbers, or in the namespace ``ops`` (as ``Reference.sample``)."""
        const, sin, _ = _functions(ops)
        w = 2.0 * np.pi * const(self.frequency)
        return const(self.amplitude) * sin(w * t + const(self.phase))


def _functions(ops: Any) -> tuple[Any, Any, Any]:
    """(const, sin, cos) of the namespace ``ops`` (numpy when None)."""
    if ops is None:
        return (lambda v: v), np.sin, np.cos
    return ops.const, ops.sin, ops.cos
