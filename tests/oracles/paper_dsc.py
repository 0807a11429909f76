"""The adaptive DSC written plainly, independently of the package: the twin the tests compare ``AdaptiveDSC`` with.

Eqs. (9)-(38) as the paper writes them, with diagonal matrices (``np.diag``),
divisions by τ, D(q), C(q, q̇) and G(q) from Pinocchio's ``crba``,
``computeCoriolisMatrix`` and ``computeGeneralizedGravity`` for the structure
check, the regressor Y(q, q̇, v1, a1) formed anew each call, and ``step``
checking every input on its own. No care for speed: it exists so that the
tests (``test_step.py``) can check that the package's one law gives the same u
and ẋ_c, and the benchmarks can say what the package's evaluation buys.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from fjdsc.errors import MeasurementError
from fjdsc.model.base_parameters import BaseParameters
from fjdsc.model.rigid import RigidModel
from fjdsc.reference import Reference
from fjdsc.controllers.base import Controller, LawOutput, Measurement, ReferenceSample
from fjdsc.controllers.dsc.gains import DSCGains, ThetaHat


class PlainDSC(Controller):
    """The same law and sampled stepping as ``AdaptiveDSC``, written for reading, not speed.

    Args:
        rigid: the arm's rigid model.
        base: its base-parameter set.
        gains: Λ1..Λ4, τ1, τ2, Γ1..Γ4, η1..η4.
        theta_hat0: initial estimates θ̂1(0)..θ̂4(0).
        reference: the desired trajectory used when ``step`` is given none.
    """

    def __init__(self, rigid: RigidModel, base: BaseParameters, gains: DSCGains, theta_hat0: ThetaHat,
                 reference: Reference | None = None) -> None:
        self.rigid, self.base, self.gains, self.theta_hat0 = rigid, base, gains, theta_hat0
        self.n, self.p = rigid.n, base.count
        gains.check(self.n, self.p)
        self.state_size = 2 * self.n + self.p + 3 * self.n
        self._model_no_gravity = rigid.model.copy()
        self._model_no_gravity.gravity.linear = np.zeros(3)
        super().__init__(reference)

    def _regressor(self, q, dq, v, a) -> np.ndarray:
        """Y(q, q̇, v, a) over the base parameters, by polarisation of Pinocchio's regressor."""
        model, data = self.rigid.model, self.rigid.model.createData()
        free_data = self._model_no_gravity.createData()
        Y_plus = pin.computeJointTorqueRegressor(model, data, q, 0.5 * (dq + v), 0.5 * a).copy()
        Y_minus = pin.computeJointTorqueRegressor(self._model_no_gravity, free_data, q, 0.5 * (dq - v), -0.5 * a).copy()
        return (Y_plus - Y_minus)[:, self.base.columns]

    def law(self, t: float, x: np.ndarray, y: Measurement, ref: ReferenceSample) -> LawOutput:
        g = self.gains.at(t)
        n, p = self.n, self.p
        L1, L2, L3, L4 = (np.diag(g[k]) for k in ("Lambda1", "Lambda2", "Lambda3", "Lambda4"))
        T1, T2 = np.diag(g["tau1"]), np.diag(g["tau2"])
        G1, G2, G3, G4 = (np.diag(g[k]) for k in ("Gamma1", "Gamma2", "Gamma3", "Gamma4"))
        alpha1, alpha2 = x[:n], x[n:2 * n]
        th1, th2, th3, th4 = x[2 * n:2 * n + p], x[2 * n + p:3 * n + p], x[3 * n + p:4 * n + p], x[4 * n + p:]
        q, dq, q_m, dq_m = y
        q_d, dq_d, ddq_d = ref

        q_tilde = q - q_d  # eq. (10)
        v1 = dq_d - L1 @ q_tilde
        a1 = ddq_d - L1 @ (dq - dq_d)
        r1 = dq - v1
        Y = self._regressor(q, dq, v1, a1)  # eq. (11)
        u_r = Y @ th1 - L2 @ r1  # eq. (11)
        alpha1_bar = q + np.diag(u_r) @ th2  # eqs. (9), (16)
        dalpha1 = np.linalg.inv(T1) @ (alpha1_bar - alpha1)  # eq. (12)
        z1 = q_m - alpha1  # eq. (13)
        alpha2_bar = dalpha1 - L3 @ z1  # eq. (20)
        dalpha2 = np.linalg.inv(T2) @ (alpha2_bar - alpha2)  # eq. (21)
        z2 = dq_m - alpha2  # eq. (22)
        u = np.diag(q_m - q) @ th3 + np.diag(dalpha2) @ th4 - L4 @ z2  # eq. (28)
        dth1 = -G1 @ Y.T @ r1 - g["eta1"][0] * G1 @ th1  # eq. (38)
        dth2 = -G2 @ np.diag(u_r) @ r1 - g["eta2"][0] * G2 @ th2
        dth3 = -G3 @ np.diag(q_m - q) @ z2 - g["eta3"][0] * G3 @ th3
        dth4 = -G4 @ np.diag(dalpha2) @ z2 - g["eta4"][0] * G4 @ th4
        return LawOutput(u, np.concatenate([dalpha1, dalpha2, dth1, dth2, dth3, dth4]))

    def initial_state(self, t: float, y: Measurement, ref: ReferenceSample) -> np.ndarray:
        """α1(0) = ᾱ1(0), α2(0) = ᾱ2(0) (eqs. 12, 21): the filters start at rest on their inputs."""
        n = self.n
        x = np.concatenate([np.zeros(2 * n), self.theta_hat0.stacked()])
        x[:n] = x[:n] + np.diag(self.gains.tau1) @ self.law(t, x, y, ref).dx[:n]  # α1 = ᾱ1
        x[n:2 * n] = x[n:2 * n] + np.diag(self.gains.tau2) @ self.law(t, x, y, ref).dx[n:2 * n]  # α2 = ᾱ2
        return x

    def advance(self, x: np.ndarray, out: LawOutput, h: float) -> np.ndarray:
        """Filters exactly for the held ᾱ, estimates by one Euler step."""
        n = self.n
        x_new = x.copy()
        for i, tau in enumerate(np.concatenate([self.gains.tau1, self.gains.tau2])):
            alpha_bar = x[i] + tau * out.dx[i]
            x_new[i] = alpha_bar + (x[i] - alpha_bar) * np.exp(-h / tau)
        x_new[2 * n:] = x[2 * n:] + h * out.dx[2 * n:]
        return x_new

    def step(self, t, q, dq, q_m, dq_m, reference=None) -> np.ndarray:
        """As ``Controller.step``: every input checked on its own, then advance and law."""
        if not np.isfinite(t):
            raise MeasurementError(f"time t must be finite, got {t}")
        if self._t is not None and not t > self._t:
            raise MeasurementError(f"time must increase: got t={t} s after t={self._t} s")
        y = Measurement(*(self._checked_vector(k, v) for k, v in zip(Measurement._fields, (q, dq, q_m, dq_m))))
        if reference is None:
            reference = self.reference.sample(t)
        ref = ReferenceSample(*(self._checked_vector(k, v) for k, v in zip(ReferenceSample._fields, reference)))
        x = self.initial_state(t, y, ref) if self._t is None else self.advance(self._x, self._last, t - self._t)
        out = self.law(t, x, y, ref)
        if not np.all(np.isfinite(out.u)) or not np.all(np.isfinite(out.dx)):
            raise MeasurementError(f"the control law gave a non-finite torque at t={t} s; state left unchanged")
        self._t, self._x, self._last = float(t), x, out
        return out.u.copy()

    def check_structure(self, q: np.ndarray, dq: np.ndarray, v: np.ndarray, a: np.ndarray) -> float:
        """max |Y β − (D a + C v + G)| with crba, computeCoriolisMatrix, computeGeneralizedGravity [N.m]."""
        model, data = self.rigid.model, self.rigid.model.createData()
        D = pin.crba(model, data, q)
        D = np.triu(D) + np.triu(D, 1).T
        C = pin.computeCoriolisMatrix(model, data, q, dq)
        G = pin.computeGeneralizedGravity(model, data, q)
        return float(np.max(np.abs(self._regressor(q, dq, v, a) @ self.base.nominal - (D @ a + C @ v + G))))
