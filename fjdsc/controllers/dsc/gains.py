"""Gains of the adaptive DSC (section 3) and the initial estimates θ̂(0)."""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

from fjdsc.controllers.dsc.schedule import Schedule, Sinusoidal
from fjdsc.errors import GainError, quoted


def _gain(size: str, unit: str, schedulable: bool = True) -> dict[str, Any]:
    """The metadata of a ``DSCGains`` field: its size (``n`` per joint, ``p`` per base parameter, ``1`` scalar), its
    unit (``mixed``: that of the estimates it adapts), and whether it may vary in time."""
    return {"size": size, "unit": unit, "schedulable": schedulable}


@dataclass(frozen=True)
class DSCGains:
    """Gains of eqs. (10)-(38): the one declaration of their names, sizes, units and which may vary in time.

    τ1, τ2 are arrays; each Λ, Γ, η is a ``Constant``, and Γ, η may be a time ``Sinusoidal`` (the paper's
    Figure 4). The Λ stay constant: with Λ1(t), a1 = q̈_d − Λ1 (q̇ − q̇_d) would miss −Λ̇1 q̃ of v̇1.

    Attributes:
        Lambda1: Λ1 of v1 = q̇_d − Λ1 q̃, per joint [1/s].
        Lambda2: Λ2 of u_r = Y θ̂1 − Λ2 r1, per joint [N.m.s/rad].
        Lambda3: Λ3 of ᾱ2 = α̇1 − Λ3 z1, per joint [1/s].
        Lambda4: Λ4 of u = … − Λ4 z2, per joint [N.m.s/rad].
        tau1: τ1, time constant of the first filter, eq. (12), per joint [s].
        tau2: τ2, time constant of the second filter, eq. (21), per joint [s].
        Gamma1: Γ1, adaptation gain of θ̂1, one entry per base parameter.
        Gamma2: Γ2 of θ̂2 = K̂⁻¹, per joint.
        Gamma3: Γ3 of θ̂3 = K̂, per joint.
        Gamma4: Γ4 of θ̂4 = Ĵ, per joint.
        eta1: η1, leakage (σ-modification) of θ̂1, a scalar schedule.
        eta2: η2, scalar.
        eta3: η3, scalar.
        eta4: η4, scalar.

    Raises:
        GainError: a time schedule on a gain that must stay constant (a Λ).
    """

    Lambda1: Schedule = field(metadata=_gain("n", "1/s", schedulable=False))
    Lambda2: Schedule = field(metadata=_gain("n", "N.m.s/rad", schedulable=False))
    Lambda3: Schedule = field(metadata=_gain("n", "1/s", schedulable=False))
    Lambda4: Schedule = field(metadata=_gain("n", "N.m.s/rad", schedulable=False))
    tau1: np.ndarray = field(metadata=_gain("n", "s", schedulable=False))
    tau2: np.ndarray = field(metadata=_gain("n", "s", schedulable=False))
    Gamma1: Schedule = field(metadata=_gain("p", "mixed"))
    Gamma2: Schedule = field(metadata=_gain("n", "mixed"))
    Gamma3: Schedule = field(metadata=_gain("n", "mixed"))
    Gamma4: Schedule = field(metadata=_gain("n", "mixed"))
    eta1: Schedule = field(metadata=_gain("1", "mixed"))
    eta2: Schedule = field(metadata=_gain("1", "mixed"))
    eta3: Schedule = field(metadata=_gain("1", "mixed"))
    eta4: Schedule = field(metadata=_gain("1", "mixed"))

    def __post_init__(self) -> None:
        """Refuse a time schedule on a gain declared constant."""
        for f in fields(self):
            if not f.metadata["schedulable"] and isinstance(getattr(self, f.name), Sinusoidal):
                raise GainError(f"gain {f.name} must be constant: only the Gamma and eta gains may vary in time",
                                gain=f.name, expected="a constant", got="a time schedule")

    @property
    def is_constant(self) -> bool:
        """True when no gain depends on time (the law can skip evaluating schedules)."""
        return all(getattr(self, f.name).is_constant for f in fields(self) if not f.name.startswith("tau"))

    def at(self, t: float) -> dict[str, np.ndarray]:
        """Every gain's value at time t [s]."""
        return {
            f.name: (getattr(self, f.name) if f.name.startswith("tau") else getattr(self, f.name)(t))
            for f in fields(self)
        }

    def check(self, n: int, p: int) -> None:
        """Check sizes (n joints, p base parameters) and that gains (a schedule's amplitude) are positive.

        Raises:
            GainError: naming the gain, its expected size and what it got.
        """
        sizes = gain_sizes(n, p)
        for f in fields(self):
            value = getattr(self, f.name)
            size = sizes[f.name]
            arr = np.asarray(value if f.name.startswith("tau")
                             else value(0.0) if value.is_constant else value.amplitude)
            if arr.size != size:
                raise GainError(f"gain {f.name} must have {size} entries, got {arr.size}", gain=f.name,
                                expected=f"{size} entries", got=str(arr.size))
            if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
                what = "amplitude" if isinstance(value, Sinusoidal) else "value"
                raise GainError(f"gain {f.name} must have a positive {what}, got {quoted(arr.tolist())}", gain=f.name,
                                expected=f"a positive {what}", got=quoted(arr.tolist()))


#: The 14 gains' names, in declaration order (the order of ``GainValues`` and of the compiled law's gain input).
GAIN_NAMES: tuple[str, ...] = tuple(f.name for f in fields(DSCGains))
#: The gains that may vary in time (Γ, η); the others are constants.
SCHEDULABLE: frozenset[str] = frozenset(f.name for f in fields(DSCGains) if f.metadata["schedulable"])


def gain_sizes(n: int, p: int) -> dict[str, int]:
    """Entries of each gain, by name, in declaration order: n per joint, p per base parameter, or 1."""
    size = {"n": n, "p": p, "1": 1}
    return {f.name: size[f.metadata["size"]] for f in fields(DSCGains)}


@dataclass(frozen=True)
class ThetaHat:
    """Estimates θ̂1..θ̂4: base inertial parameters, K̂⁻¹, K̂, Ĵ (the diagonals).

    Attributes:
        theta1: base inertial parameters β̂ (length p, the units of each base parameter).
        theta2: diag(K̂⁻¹) per joint [rad/(N.m)].
        theta3: diag(K̂) per joint [N.m/rad].
        theta4: diag(Ĵ) per joint [kg.m^2].
    """

    theta1: np.ndarray
    theta2: np.ndarray
    theta3: np.ndarray
    theta4: np.ndarray

    def stacked(self) -> np.ndarray:
        """(θ̂1, θ̂2, θ̂3, θ̂4) as one vector."""
        return np.concatenate([self.theta1, self.theta2, self.theta3, self.theta4])

    @classmethod
    def fraction_of(cls, nominal: ThetaHat, fraction: float) -> ThetaHat:
        """Every estimate at ``fraction`` of its nominal value (the paper's 0 / 50 / 80 %)."""
        return cls(*(fraction * np.asarray(v, dtype=float)
                     for v in (nominal.theta1, nominal.theta2, nominal.theta3, nominal.theta4)))
