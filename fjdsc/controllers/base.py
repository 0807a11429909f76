"""The controller interface: a continuous-time law, and ``step`` for a user's sampled loop.

A controller has an internal state x_c (filters, estimates) and a law

    u, ẋ_c = law(t, x_c, measurement, reference)

The closed-loop co-simulation integrates x_c together with the plant; ``step``
holds the law between samples and advances x_c itself (``advance``). Both
modes call the same ``law``.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import NamedTuple

import numpy as np

from ..errors import MeasurementError
from ..reference import Reference


class Measurement(NamedTuple):
    """What the controller measures (Assumption 1: the whole state), each of length n.

    Attributes:
        q: link positions [rad].
        dq: link velocities [rad/s].
        q_m: motor positions, reflected to the joint [rad].
        dq_m: motor velocities [rad/s].
    """

    q: np.ndarray
    dq: np.ndarray
    q_m: np.ndarray
    dq_m: np.ndarray


class ReferenceSample(NamedTuple):
    """q_d, q̇_d, q̈_d at one instant [rad, rad/s, rad/s^2]."""

    q_d: np.ndarray
    dq_d: np.ndarray
    ddq_d: np.ndarray


class LawOutput(NamedTuple):
    """The law at one instant: motor torque u [N.m] and the derivative of the internal state."""

    u: np.ndarray
    dx: np.ndarray


class Controller(ABC):
    """Base of fjdsc's controllers: subclasses give ``initial_state``, ``law`` and ``advance``."""

    #: number of joints
    n: int
    #: length of the internal state x_c
    state_size: int

    def __init__(self, reference: Reference | None = None) -> None:
        self.reference = reference
        self.reset()

    # -- what a controller defines ------------------------------------------
    @abstractmethod
    def initial_state(self, t: float, y: Measurement, ref: ReferenceSample) -> np.ndarray:
        """x_c(t0) for the first measurement (the filters start on their inputs)."""

    @abstractmethod
    def law(self, t: float, x: np.ndarray, y: Measurement, ref: ReferenceSample) -> LawOutput:
        """u and ẋ_c at time t [s] for internal state x, measurement y and reference ref."""

    @abstractmethod
    def advance(self, x: np.ndarray, out: LawOutput, h: float) -> np.ndarray:
        """x_c after a sample period h [s] with the law's inputs held (sampled use)."""

    # -- sampled use: the user's own loop -------------------------------------
    def reset(self) -> None:
        """Forget the internal state; the next ``step`` starts the controller afresh."""
        self._t: float | None = None
        self._x: np.ndarray | None = None
        self._last: LawOutput | None = None

    @property
    def time(self) -> float | None:
        """Time [s] of the last accepted ``step``, None before the first."""
        return self._t

    @property
    def state(self) -> np.ndarray | None:
        """A copy of the internal state x_c at the last accepted ``step``."""
        return None if self._x is None else self._x.copy()

    def step(
        self,
        t: float,
        q: np.ndarray,
        dq: np.ndarray,
        q_m: np.ndarray,
        dq_m: np.ndarray,
        reference: ReferenceSample | tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
    ) -> np.ndarray:
        """Motor torque for one sample of a fixed- or variable-rate loop.

        The first call starts the internal state on the measurement; each later
        call first advances it over the elapsed time with the previous sample's
        law held, then evaluates the law.

        Args:
            t: time of the sample [s]; must increase from call to call.
            q: measured link positions, length n [rad].
            dq: measured link velocities, length n [rad/s].
            q_m: measured motor positions reflected to the joints, length n [rad].
            dq_m: measured motor velocities, length n [rad/s].
            reference: (q_d, q̇_d, q̈_d) at t; default: the controller's own reference.

        Returns:
            u, the motor torque per joint [N.m] to hold until the next sample.

        Raises:
            MeasurementError: an input of the wrong length, a NaN or infinite value, a time that
                does not increase, or no reference. The internal state is then left unchanged.
        """
        y, ref = self._checked_inputs(t, q, dq, q_m, dq_m, reference)
        if self._t is None:
            x = self.initial_state(t, y, ref)
        else:
            x = self.advance(self._x, self._last, t - self._t)
        out = self.law(t, x, y, ref)
        if not np.all(np.isfinite(out.u)) or not np.all(np.isfinite(out.dx)):
            raise MeasurementError(f"the control law gave a non-finite torque at t={t} s; state left unchanged")
        self._t, self._x, self._last = float(t), x, out
        return out.u.copy()

    def _checked_inputs(self, t, q, dq, q_m, dq_m, reference) -> tuple[Measurement, ReferenceSample]:
        if not np.isfinite(t):
            raise MeasurementError(f"time t must be finite, got {t}")
        if self._t is not None and not t > self._t:
            raise MeasurementError(f"time must increase: got t={t} s after t={self._t} s")
        arrays = {}
        for name, value in (("q", q), ("dq", dq), ("q_m", q_m), ("dq_m", dq_m)):
            arrays[name] = self._checked_vector(name, value)
        if reference is None:
            if self.reference is None:
                raise MeasurementError("no reference: pass reference=(q_d, dq_d, ddq_d) or build the controller with one")
            ref = ReferenceSample(*self.reference.sample(t))
        else:
            if len(reference) != 3:
                raise MeasurementError(f"reference must be (q_d, dq_d, ddq_d), got {len(reference)} items")
            ref = ReferenceSample(*(self._checked_vector(f"reference {k}", v) for k, v in zip(ReferenceSample._fields, reference)))
        return Measurement(**arrays), ref

    def _checked_vector(self, name: str, value) -> np.ndarray:
        arr = np.asarray(value, dtype=float)
        if arr.shape != (self.n,):
            raise MeasurementError(f"{name} must have shape ({self.n},) (one entry per joint), got {arr.shape}")
        if not np.all(np.isfinite(arr)):
            raise MeasurementError(f"{name} has a non-finite entry: {arr.tolist()}")
        return arr
