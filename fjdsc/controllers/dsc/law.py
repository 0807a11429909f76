"""The adaptive DSC law of section 3, eqs. (9)-(38), written once.

``dsc_law`` is the paper's law line by line. It is written against the few
array operations that numpy arrays and CasADi SX expressions share (``+ − * /``
elementwise, ``@``, ``.T``, slicing) plus those of ``ArrayOps``
(``fjdsc.controllers.ops``), so the same lines evaluate numerically
(``Controller.step``, the scipy engine) and build the symbolic graph that the
compiled engines integrate. Diagonal gain matrices
are stored as their diagonals: Λ r is ``Lambda * r``, diag(u_r) θ̂2 is
``u_r * theta2``.

Sign convention: q̃ = q − q_d, r1 = q̇ − v1, θ̃ = θ̂ − θ. The paper defines
(·̃) = (·) − (·̂) under eq. (17), but eq. (17) itself (from eq. 15,
K (K̂⁻¹ − K⁻¹) u_r = K diag(u_r) θ̃2), eq. (29) ((K̂ − K)(x1 − q) = diag(x1 − q) θ̃3),
eqs. (39) and (42), and the inequality (44) (2 θ̃ᵀθ̂ ≥ θ̃ᵀθ̃ − θᵀθ, true for
θ̃ = θ̂ − θ and false in general for θ − θ̂) all use θ̃ = θ̂ − θ: the slip is in
that one definition. With θ̃ = θ̂ − θ, θ̃̇ = θ̂̇ and the laws of eq. (38) as
printed cancel the cross terms r1ᵀY θ̃1, r1ᵀK diag(u_r) θ̃2, z2ᵀdiag(x1 − q) θ̃3
and z2ᵀdiag(α̇2) θ̃4 of V̇: eq. (38) is right as printed and is kept.

Optional projection (``Projection``): the standard parameter projection onto
an interval per estimate (Ioannou & Sun, Robust Adaptive Control, sec. 4.4):
θ̂̇_i = 0 when θ̂_i is at a bound and θ̂̇_i points out of the interval, θ̂̇_i
of eq. (38) otherwise.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from fjdsc.controllers.dsc.schedule import Schedule, Sinusoidal
from fjdsc.controllers.ops import NUMPY, Array, ArrayOps


class GainValues(NamedTuple):
    """Every gain of eqs. (10)-(38) at one time: diagonals of Λ1..Λ4, τ1, τ2, Γ1..Γ4 and the scalars η1..η4."""

    Lambda1: Array
    Lambda2: Array
    Lambda3: Array
    Lambda4: Array
    tau1: Array
    tau2: Array
    Gamma1: Array
    Gamma2: Array
    Gamma3: Array
    Gamma4: Array
    eta1: Array
    eta2: Array
    eta3: Array
    eta4: Array


def schedule_value(schedule: Schedule, t, ops: ArrayOps) -> Array:
    """A gain's value at time t [s] in the namespace ``ops`` (numeric t or symbolic t)."""
    if isinstance(schedule, Sinusoidal):  # offset + amplitude sin(ω t + φ)
        return ops.const(schedule.offset) + ops.const(schedule.amplitude) * ops.sin(schedule.omega * t + schedule.phase)
    return ops.const(schedule(0.0))


class Projection(NamedTuple):
    """Intervals [lower, upper] of the estimates θ̂1..θ̂4, stacked as in x_c after α1, α2 (length p + 3n).

    An unbounded side is ±inf. ``lower <= upper`` entry by entry (checked where it is built).
    """

    lower: np.ndarray
    upper: np.ndarray

    def clip(self, theta: Array, ops: ArrayOps = NUMPY) -> Array:
        """θ̂ clipped into the intervals (numeric or symbolic, in the namespace ``ops``)."""
        lower, upper = ops.const(self.lower), ops.const(self.upper)
        return ops.where(theta > upper, upper + 0.0 * theta, ops.where(theta < lower, lower + 0.0 * theta, theta))

    def contains(self, theta: np.ndarray) -> np.ndarray:
        """Per entry: whether θ̂ lies in its interval."""
        return (theta >= self.lower) & (theta <= self.upper)


def projected(ops: ArrayOps, theta: Array, dtheta: Array, bounds: Projection) -> Array:
    """θ̂̇ with the standard projection: 0 where θ̂ is at (or past) a bound and θ̂̇ points out, θ̂̇ elsewhere."""
    lower, upper = ops.const(bounds.lower), ops.const(bounds.upper)
    outward = (theta >= upper) * (dtheta > 0) + (theta <= lower) * (dtheta < 0)  # either: logical or
    return ops.where(outward, 0.0 * dtheta, dtheta)


class DSCSignals(NamedTuple):
    """Every intermediate of the law at one instant (for analysis, plots and V(t))."""

    q_tilde: Array
    v1: Array
    a1: Array
    r1: Array
    Y: Array
    u_r: Array
    alpha1: Array
    alpha1_bar: Array
    dalpha1: Array
    z1: Array
    alpha2: Array
    alpha2_bar: Array
    dalpha2: Array
    z2: Array
    u: Array
    dx: Array


#: Y(q, q̇, v, a) over the base parameters: Pinocchio numerically, the SX graph symbolically.
Regressor = Callable[[Array, Array, Array, Array], Array]


def dsc_law(ops: ArrayOps, regressor: Regressor, g: GainValues, x: Array, y, ref, n: int, p: int,
            bounds: Projection | None = None) -> DSCSignals:
    """u and ẋ_c of the adaptive DSC, with every intermediate.

    Args:
        ops: the array namespace (``NUMPY`` or ``casadi_ops()``).
        regressor: Y(q, q̇, v, a) over the p base parameters, shape (n, p).
        g: the gains at this instant.
        x: internal state x_c = (α1, α2, θ̂1, θ̂2, θ̂3, θ̂4), length 2n + p + 3n.
        y: the measurement (q, q̇, q_m, q̇_m) [rad, rad/s]; q_m, q̇_m are x1, x2 of the paper.
        ref: (q_d, q̇_d, q̈_d) [rad, rad/s, rad/s^2].
        n: number of joints.
        p: number of base parameters.
        bounds: the intervals of θ̂ to project the adaptation onto, or None for eq. (38) as printed.

    Returns:
        The signals; ``u`` is the motor torque [N.m], ``dx`` = ẋ_c.
    """
    q, dq, x1, x2 = y
    q_d, dq_d, ddq_d = ref
    alpha1, alpha2 = x[:n], x[n : 2 * n]
    theta1, theta2 = x[2 * n : 2 * n + p], x[2 * n + p : 3 * n + p]
    theta3, theta4 = x[3 * n + p : 4 * n + p], x[4 * n + p : 5 * n + p]

    q_tilde = q - q_d  # q̃, after eq. (10)
    v1 = dq_d - g.Lambda1 * q_tilde  # v1 = q̇_d − Λ1 q̃
    a1 = ddq_d - g.Lambda1 * (dq - dq_d)  # a1 = v̇1
    r1 = dq - v1  # r1 = q̇ − v1
    Y = regressor(q, dq, v1, a1)  # Y(q, q̇, v1, a1), property (P4)
    u_r = Y @ theta1 - g.Lambda2 * r1  # eq. (11)
    alpha1_bar = q + u_r * theta2  # eq. (9) with K̂⁻¹ u_r = diag(u_r) θ̂2, eq. (16)
    dalpha1 = (alpha1_bar - alpha1) / g.tau1  # eq. (12): τ1 α̇1 + α1 = ᾱ1
    z1 = x1 - alpha1  # eq. (13)
    alpha2_bar = dalpha1 - g.Lambda3 * z1  # eq. (20)
    dalpha2 = (alpha2_bar - alpha2) / g.tau2  # eq. (21): τ2 α̇2 + α2 = ᾱ2
    z2 = x2 - alpha2  # eq. (22)
    u = (x1 - q) * theta3 + dalpha2 * theta4 - g.Lambda4 * z2  # eq. (28)
    dtheta1 = -g.Gamma1 * (Y.T @ r1) - g.eta1 * g.Gamma1 * theta1  # eq. (38), θ̂1
    dtheta2 = -g.Gamma2 * (u_r * r1) - g.eta2 * g.Gamma2 * theta2  # eq. (38), θ̂2
    dtheta3 = -g.Gamma3 * ((x1 - q) * z2) - g.eta3 * g.Gamma3 * theta3  # eq. (38), θ̂3
    dtheta4 = -g.Gamma4 * (dalpha2 * z2) - g.eta4 * g.Gamma4 * theta4  # eq. (38), θ̂4

    dtheta = ops.concat([dtheta1, dtheta2, dtheta3, dtheta4])
    if bounds is not None:  # projection of eq. (38) onto the intervals (Ioannou & Sun, sec. 4.4)
        dtheta = projected(ops, x[2 * n :], dtheta, bounds)
    dx = ops.concat([dalpha1, dalpha2, dtheta])
    return DSCSignals(q_tilde, v1, a1, r1, Y, u_r, alpha1, alpha1_bar, dalpha1, z1,
                      alpha2, alpha2_bar, dalpha2, z2, u, dx)
