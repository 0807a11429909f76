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
from functools import lru_cache
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from fjdsc.controllers.base import StateBlock, block_slices
from fjdsc.controllers.dsc.backbone import surfaces, theta2_rate, tracking_errors
from fjdsc.controllers.dsc.gains import GAIN_NAMES
from fjdsc.controllers.dsc.schedule import Schedule, Sinusoidal
from fjdsc.controllers.ops import NUMPY, Array, ArrayOps

#: Every gain of eqs. (10)-(38) at one time: diagonals of Λ1..Λ4, τ1, τ2, Γ1..Γ4 and the scalars η1..η4, named and
#: ordered as ``DSCGains`` declares them.
if TYPE_CHECKING:  # built from GAIN_NAMES at run time, its fields are out of a type checker's sight
    GainValues = Any
else:
    GainValues = NamedTuple("GainValues", [(name, Array) for name in GAIN_NAMES])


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


def state_blocks(n: int, p: int) -> tuple[StateBlock, ...]:
    """x_c = (α1, α2, θ̂1, θ̂2, θ̂3, θ̂4): the filters of eqs. (12), (21) and the estimates of eq. (38)."""
    return (
        StateBlock("alpha1", n, "rad"),
        StateBlock("alpha2", n, "rad/s"),
        StateBlock("theta_hat1", p, "base parameters (kg, kg.m, kg.m^2)", estimate=True),
        StateBlock("theta_hat2", n, "rad/(N.m)", estimate=True),
        StateBlock("theta_hat3", n, "N.m/rad", estimate=True),
        StateBlock("theta_hat4", n, "kg.m^2", estimate=True),
    )


class DSCState(NamedTuple):
    """x_c by block (``state_blocks``): views of a numpy x_c, or slices of an SX one."""

    alpha1: Array
    alpha2: Array
    theta_hat1: Array
    theta_hat2: Array
    theta_hat3: Array
    theta_hat4: Array


@lru_cache(maxsize=64)
def _slices(n: int, p: int) -> tuple[slice, ...]:
    """Where each block of ``state_blocks(n, p)`` lies in x_c, in order."""
    return tuple(block_slices(state_blocks(n, p)).values())


def state_parts(x: Array, n: int, p: int) -> DSCState:
    """x_c split into its blocks (``state_blocks``)."""
    return DSCState(*(x[s] for s in _slices(n, p)))


def estimates_slice(n: int, p: int) -> slice:
    """Where θ̂1..θ̂4, stacked, lie in x_c: from θ̂1 to the end."""
    return slice(_slices(n, p)[2].start, None)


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
    xc = state_parts(x, n, p)
    e = tracking_errors(g, y, ref)  # q̃, v1, a1, r1 after eq. (10)
    Y = regressor(q, dq, e.v1, e.a1)  # Y(q, q̇, v1, a1), property (P4)
    u_r = Y @ xc.theta_hat1 - g.Lambda2 * e.r1  # eq. (11)
    s = surfaces(g, y, u_r, xc.theta_hat2, xc.alpha1, xc.alpha2)  # eqs. (9), (12), (13), (20)-(22)
    u = (x1 - q) * xc.theta_hat3 + s.dalpha2 * xc.theta_hat4 - g.Lambda4 * s.z2  # eq. (28)
    dtheta1 = -g.Gamma1 * (Y.T @ e.r1) - g.eta1 * g.Gamma1 * xc.theta_hat1  # eq. (38), θ̂1
    dtheta2 = theta2_rate(g, u_r, e.r1, xc.theta_hat2)  # eq. (38), θ̂2
    dtheta3 = -g.Gamma3 * ((x1 - q) * s.z2) - g.eta3 * g.Gamma3 * xc.theta_hat3  # eq. (38), θ̂3
    dtheta4 = -g.Gamma4 * (s.dalpha2 * s.z2) - g.eta4 * g.Gamma4 * xc.theta_hat4  # eq. (38), θ̂4

    dtheta = ops.concat([dtheta1, dtheta2, dtheta3, dtheta4])
    if bounds is not None:  # projection of eq. (38) onto the intervals (Ioannou & Sun, sec. 4.4)
        dtheta = projected(ops, x[estimates_slice(n, p)], dtheta, bounds)
    dx = ops.concat([s.dalpha1, s.dalpha2, dtheta])
    return DSCSignals(e.q_tilde, e.v1, e.a1, e.r1, Y, u_r, xc.alpha1, s.alpha1_bar, s.dalpha1, s.z1,
                      xc.alpha2, s.alpha2_bar, s.dalpha2, s.z2, u, dx)
