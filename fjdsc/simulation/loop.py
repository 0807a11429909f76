"""The closed loop an engine runs (``ClosedLoop``) and the output grid every engine records on."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from fjdsc.controllers.base import Controller, Measurement, ReferenceSample
from fjdsc.loop_effects import LoopEffects
from fjdsc.plant import FlexibleJointPlant
from fjdsc.reference import Reference

#: A link-side torque τ_ext(t) [N.m] (``fjdsc.reference.SinusoidDisturbance``, or any callable of t).
Disturbance = Callable[[float], np.ndarray]


@dataclass(frozen=True)
class ClosedLoop:
    """The closed loop's pieces, with the right-hand side of the co-simulation.

    Attributes:
        plant: the flexible-joint arm.
        controller: the control law.
        reference: the desired trajectory.
        disturbance: τ_ext(t) [N.m], or None.
        effects: torque limit, sensors, delay between law and plant (``fjdsc.loop_effects``); all off by default.
    """

    plant: FlexibleJointPlant
    controller: Controller
    reference: Reference
    disturbance: Disturbance | None = None
    effects: LoopEffects = field(default_factory=LoopEffects)
    zero: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.effects is None:
            object.__setattr__(self, "effects", LoopEffects())
        object.__setattr__(self, "zero", np.zeros(self.plant.n))

    @property
    def k(self) -> int:
        """Length of the plant state (q, q̇, q_m, q̇_m)."""
        return self.plant.state_size

    def inputs(self, t: float, x: np.ndarray) -> tuple[Measurement, ReferenceSample]:
        """The controller's measurement of plant state x and the reference at t [s]."""
        return Measurement(*self.plant.split(x)), ReferenceSample(*self.reference.sample(t))

    @property
    def effects_or_none(self) -> LoopEffects | None:
        """The loop effects when any is on, else None (the engines then build the ideal loop)."""
        return self.effects if self.effects.active else None

    def tau_ext(self, t: float) -> np.ndarray:
        """τ_ext(t) [N.m] (zeros without a disturbance)."""
        return self.zero if self.disturbance is None else np.asarray(self.disturbance(t), dtype=float)

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        """ẏ of the co-simulation, y = (plant state, controller state)."""
        x, xc = y[: self.k], y[self.k :]
        out = self.controller.law(t, xc, *self.inputs(t, x))
        u = self.effects.applied(out.u) if self.effects.active else out.u
        return np.concatenate((self.plant.derivative(x, u, self.tau_ext(t), t=t), out.dx))

    def exceeded(self, x: np.ndarray, limit: float) -> bool:
        """Whether x is not finite or leaves |x| <= limit."""
        return not np.all(np.isfinite(x)) or bool(np.max(np.abs(x)) > limit)


def output_grid(t_end: float, rate: float) -> np.ndarray:
    """Times 0, 1/rate, 2/rate, ... up to t_end [s], and t_end itself."""
    n = int(np.floor(t_end * rate + 1e-9))
    grid = np.arange(n + 1) / rate
    if t_end - grid[-1] > 1e-12:
        grid = np.append(grid, t_end)
    return grid
