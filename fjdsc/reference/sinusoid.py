"""The paper's reference: one sinusoid per joint, with an optional smooth start (section 4)."""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any, Literal

import numpy as np

from fjdsc.errors import ConfigError, quoted
from fjdsc.reference.base import Reference, functions, ramped
from fjdsc.reference.plugin import ReferenceType, TrajectoryContext
from fjdsc.reference.smooth import clipped_unit
from fjdsc.schema_types.section import Section
from fjdsc.schema_types.values import NonNegativeNumber, PositiveVector, Vector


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
        const, sin, cos = functions(ops)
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
        tau = clipped_unit(t / T, ops)  # symbols: both, chosen elementwise (w(t/T) with t/T clipped to [0, 1])
        blend = ramped(ops.const(self.start), T, tau, *base)
        return tuple(ops.where(t >= T, b, r) for b, r in zip(base, blend))

    def amplitude_per_joint(self) -> np.ndarray:
        return np.abs(self.amplitude)

    def on_grid(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """q_d, q̇_d, q̈_d at every time of ``t``, shape (len(t), n): one broadcast call without a smooth start."""
        t = np.asarray(t, dtype=float)
        if self.start_ramp > 0.0:
            return super().on_grid(t)
        return tuple(np.broadcast_to(v, (len(t), self.n)).copy() for v in self.sample(t[:, None]))

    def horizon(self) -> float:
        """One period of the slowest joint [s] (1 s when no joint moves)."""
        f = np.asarray(self.frequency, dtype=float)
        return (1.0 / float(np.min(f[f > 0])) if np.any(f > 0) else 1.0)



class SinusoidSection(Section):
    """``reference`` (``type: sinusoid``, the default): q_d = offset + amplitude sin(2π frequency t + phase)
    [rad, Hz, rad]."""

    type: Literal["sinusoid"] = "sinusoid"
    amplitude: Vector
    frequency: PositiveVector
    phase: Vector = 0.0
    offset: Vector = 0.0
    start_ramp: NonNegativeNumber = 0.0  # [s]: q_d blended from the initial posture into the sinusoid (0: none)


def build(ctx: TrajectoryContext, section: SinusoidSection) -> SinusoidReference:
    """The sinusoid of ``section``; its smooth start begins where the arm stands (``initial_state.q``, else
    the sinusoid's q_d(0))."""
    amplitude, frequency, phase, offset = (ctx.vector(getattr(section, k), k)
                                           for k in ("amplitude", "frequency", "phase", "offset"))
    reference = SinusoidReference(amplitude, frequency, phase, offset)
    if section.start_ramp > 0.0:
        start = reference.sinusoid(0.0)[0] if ctx.start is None else ctx.start
        reference = replace(reference, start_ramp=section.start_ramp, start=start)
    return reference


TYPE = ReferenceType("sinusoid", SinusoidSection, build)
