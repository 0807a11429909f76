"""The adaptive dynamic surface controller of section 3, eqs. (9)-(38).

Internal state x_c = (α1, α2, θ̂1, θ̂2, θ̂3, θ̂4): the two first-order DSC
filters and the four parameter estimates. Sign convention (as in the paper's
analysis): q̃ = q − q_d, r1 = q̇ − v1, θ̃ = θ − θ̂.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..model.base_parameters import BaseParameters
from ..model.rigid import RigidModel
from ..reference import Reference
from .base import Controller, LawOutput, Measurement, ReferenceSample
from .dsc_gains import DSCGains, ThetaHat


class DSCSignals(NamedTuple):
    """Every intermediate of the law at one instant (for analysis, plots and V(t))."""

    q_tilde: np.ndarray
    v1: np.ndarray
    a1: np.ndarray
    r1: np.ndarray
    Y: np.ndarray
    u_r: np.ndarray
    alpha1: np.ndarray
    alpha1_bar: np.ndarray
    dalpha1: np.ndarray
    z1: np.ndarray
    alpha2: np.ndarray
    alpha2_bar: np.ndarray
    dalpha2: np.ndarray
    z2: np.ndarray
    u: np.ndarray
    dx: np.ndarray


class AdaptiveDSC(Controller):
    """Adaptive DSC of a flexible-joint arm with unknown D, C, G, K and J.

    Args:
        rigid: the arm's rigid model, used only for the structure of the regressor Y.
        base: its base-parameter set (θ1 is β over these columns).
        gains: Λ1..Λ4, τ1, τ2, Γ1..Γ4, η1..η4.
        theta_hat0: initial estimates θ̂1(0)..θ̂4(0).
        reference: the desired trajectory used when ``step`` is given none.
    """

    def __init__(
        self,
        rigid: RigidModel,
        base: BaseParameters,
        gains: DSCGains,
        theta_hat0: ThetaHat,
        reference: Reference | None = None,
    ) -> None:
        self.rigid = rigid
        self.base = base
        self.n = n = rigid.n
        self.p = p = base.count
        gains.check(n, p)
        self.gains = gains
        self.theta_hat0 = theta_hat0
        x0 = theta_hat0.stacked()
        if x0.shape != (p + 3 * n,):
            raise ValueError(f"theta_hat0 must stack to {p + 3 * n} entries (p={p}, 3n={3 * n}), got {x0.shape[0]}")
        self.state_size = 2 * n + p + 3 * n
        # Slices of x_c.
        self._s_alpha1 = slice(0, n)
        self._s_alpha2 = slice(n, 2 * n)
        self._s_theta = slice(2 * n, self.state_size)
        self._columns = base.columns
        self._constant_gains = gains.at(0.0) if gains.is_constant else None
        self._tau = np.concatenate([gains.tau1, gains.tau2])
        super().__init__(reference)

    # -- the law ---------------------------------------------------------------
    def signals(self, t: float, x: np.ndarray, y: Measurement, ref: ReferenceSample) -> DSCSignals:
        """Evaluate eqs. (9)-(38) at time t [s]."""
        g = self._constant_gains if self._constant_gains is not None else self.gains.at(t)
        n, p = self.n, self.p
        q, dq, q_m, dq_m = y
        q_d, dq_d, ddq_d = ref
        alpha1, alpha2 = x[:n], x[n : 2 * n]
        th = x[2 * n :]
        th1, th2, th3, th4 = th[:p], th[p : p + n], th[p + n : p + 2 * n], th[p + 2 * n :]
        L1 = g["Lambda1"]

        q_tilde = q - q_d  # eq. (10)
        v1 = dq_d - L1 * q_tilde
        a1 = ddq_d - L1 * (dq - dq_d)  # a1 = v̇1
        r1 = dq - v1
        Y = self.rigid.regressor(q, dq, v1, a1)[:, self._columns]  # Y(q, q̇, v1, a1), eq. (11)
        u_r = Y @ th1 - g["Lambda2"] * r1  # eq. (11)
        alpha1_bar = q + u_r * th2  # eqs. (9), (16): q + K̂⁻¹ u_r
        dalpha1 = (alpha1_bar - alpha1) / g["tau1"]  # eq. (12)
        z1 = q_m - alpha1  # eq. (13)
        alpha2_bar = dalpha1 - g["Lambda3"] * z1  # eq. (20)
        dalpha2 = (alpha2_bar - alpha2) / g["tau2"]  # eq. (21)
        z2 = dq_m - alpha2  # eq. (22)
        deflection = q_m - q
        u = deflection * th3 + dalpha2 * th4 - g["Lambda4"] * z2  # eq. (28)

        G1, G2, G3, G4 = g["Gamma1"], g["Gamma2"], g["Gamma3"], g["Gamma4"]
        dx = np.concatenate(  # eq. (38)
            (
                dalpha1,
                dalpha2,
                -G1 * (Y.T @ r1) - g["eta1"] * G1 * th1,
                -G2 * u_r * r1 - g["eta2"] * G2 * th2,
                -G3 * deflection * z2 - g["eta3"] * G3 * th3,
                -G4 * dalpha2 * z2 - g["eta4"] * G4 * th4,
            )
        )
        return DSCSignals(q_tilde, v1, a1, r1, Y, u_r, alpha1, alpha1_bar, dalpha1, z1, alpha2, alpha2_bar, dalpha2, z2, u, dx)

    def law(self, t: float, x: np.ndarray, y: Measurement, ref: ReferenceSample) -> LawOutput:
        s = self.signals(t, x, y, ref)
        return LawOutput(s.u, s.dx)

    def initial_state(self, t: float, y: Measurement, ref: ReferenceSample) -> np.ndarray:
        """x_c(t0) with α1(0) = ᾱ1(0) (eq. 12) and α2(0) = ᾱ2(0) (eq. 21)."""
        n = self.n
        x = np.concatenate([np.zeros(2 * n), self.theta_hat0.stacked()])
        x[:n] = self.signals(t, x, y, ref).alpha1_bar  # ᾱ1 does not depend on α1, α2
        x[n : 2 * n] = self.signals(t, x, y, ref).alpha2_bar  # with α̇1 = 0 now
        return x

    def advance(self, x: np.ndarray, out: LawOutput, h: float) -> np.ndarray:
        """Filters exactly (ᾱ held: α ← α + τ α̇ (1 − e^(−h/τ))), estimates by one Euler step."""
        x_new = x + h * out.dx
        k = 2 * self.n
        x_new[:k] = x[:k] + self._tau * (-np.expm1(-h / self._tau)) * out.dx[:k]
        return x_new

    # -- views of the state ------------------------------------------------------
    def theta_hat(self, x: np.ndarray | None = None) -> ThetaHat:
        """θ̂1..θ̂4 in state x (default: the state of the last ``step``)."""
        x = self._x if x is None else x
        n, p = self.n, self.p
        th = x[2 * n :]
        return ThetaHat(th[:p].copy(), th[p : p + n].copy(), th[p + n : p + 2 * n].copy(), th[p + 2 * n :].copy())
