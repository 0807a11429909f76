"""Desired link trajectories q_d(t) with their first two derivatives (Assumption 3)."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np


class Reference(ABC):
    """A desired trajectory; ``sample(t)`` gives (q_d, q̇_d, q̈_d) [rad, rad/s, rad/s^2]."""

    n: int

    @abstractmethod
    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """q_d(t), q̇_d(t), q̈_d(t), each of length n."""

    def amplitude_per_joint(self) -> np.ndarray:
        """Half the peak-to-peak range of q_d per joint [rad] over 10 s, the scale of relative errors."""
        t = np.linspace(0.0, 10.0, 2001)
        qd = np.array([self.sample(ti)[0] for ti in t])
        return 0.5 * (qd.max(axis=0) - qd.min(axis=0))


@dataclass(frozen=True)
class SinusoidReference(Reference):
    """``q_d = offset + amplitude · sin(2π · frequency · t + phase)`` per joint (the paper: sin(2πt)).

    Attributes:
        amplitude: per joint [rad].
        frequency: per joint [Hz].
        phase: per joint [rad].
        offset: per joint [rad], the posture the motion is about.
    """

    amplitude: np.ndarray
    frequency: np.ndarray
    phase: np.ndarray
    offset: np.ndarray

    @property
    def n(self) -> int:  # type: ignore[override]
        return len(self.amplitude)

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        w = 2.0 * np.pi * self.frequency
        arg = w * t + self.phase
        s, c = np.sin(arg), np.cos(arg)
        return self.offset + self.amplitude * s, self.amplitude * w * c, -self.amplitude * w * w * s

    def amplitude_per_joint(self) -> np.ndarray:
        return np.abs(self.amplitude)


@dataclass(frozen=True)
class SinusoidDisturbance:
    """A link-side torque ``amplitude · sin(2π · frequency · t + phase)`` per joint [N.m]."""

    amplitude: np.ndarray
    frequency: np.ndarray
    phase: np.ndarray

    def __call__(self, t: float) -> np.ndarray:
        return self.amplitude * np.sin(2.0 * np.pi * self.frequency * t + self.phase)
