"""Gains that are constants or functions of time (the paper's Γ·sin(t), η·sin(t))."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Constant:
    """A gain that does not change: ``value`` (one entry per component)."""

    value: np.ndarray

    is_constant = True

    def __call__(self, t: float) -> np.ndarray:
        return self.value


@dataclass(frozen=True)
class Sinusoidal:
    """``offset + amplitude · sin(omega · t + phase)``, the paper's ``a · sin(t)`` of Figure 4.

    Attributes:
        amplitude: per-component amplitude (same units as the gain).
        omega: angular frequency [rad/s].
        phase: phase [rad].
        offset: per-component offset.
    """

    amplitude: np.ndarray
    omega: float = 1.0
    phase: float = 0.0
    offset: np.ndarray | float = 0.0

    is_constant = False

    def __call__(self, t: float) -> np.ndarray:
        return self.offset + self.amplitude * np.sin(self.omega * t + self.phase)


Schedule = Constant | Sinusoidal
