"""The adaptive DSC written plainly, independently of the package: the one oracle the tests compare it with.

Eqs. (9)-(38) as the paper writes them, with diagonal matrices (``np.diag``),
inverses of τ, and the model term of eq. (11) in the matrix form

    Y θ̂1 = D(q) a1 + C(q, q̇) v1 + G(q) + Y (θ̂1 − β)

with D, C, G from Pinocchio's ``crba``, ``computeCoriolisMatrix`` and
``computeGeneralizedGravity``: at θ̂1 = β the law does not use a regressor at
all, so it checks the package's regressor as well as its law. Y itself (for
θ̂1 ≠ β and θ̂1's law) is formed anew each call by polarisation of Pinocchio's
joint-torque regressor, written here again. ``step`` checks every input on its
own. No care for speed: it exists so that the tests (``tests/controllers``)
can check that the package's one law gives the same u and ẋ_c, and the
benchmarks can say what the package's evaluation buys.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from fjdsc.controllers.base import Controller, LawOutput, Measurement, ReferenceSample, StateBlock
from fjdsc.controllers.dsc.gains import DSCGains, ThetaHat
from fjdsc.controllers.dsc.law import state_blocks
from fjdsc.controllers.dsc.schedule import Constant, Sinusoidal
from fjdsc.errors import MeasurementError
from fjdsc.model.base_parameters import BaseParameters
from fjdsc.model.rigid import RigidModel
from fjdsc.reference import Reference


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
        self.state_size = sum(b.size for b in self.state_blocks())
        self._model_no_gravity = rigid.model.copy()
        self._model_no_gravity.gravity.linear = np.zeros(3)
        super().__init__(reference)

    def state_blocks(self) -> tuple[StateBlock, ...]:
        """The package's layout of x_c (the states are compared entry by entry)."""
        return state_blocks(self.n, self.p)

    def _regressor(self, q, dq, v, a) -> np.ndarray:
        """Y(q, q̇, v, a) over the base parameters, by polarisation of Pinocchio's regressor."""
        model, data = self.rigid.model, self.rigid.model.createData()
        free_data = self._model_no_gravity.createData()
        Y_plus = pin.computeJointTorqueRegressor(model, data, q, 0.5 * (dq + v), 0.5 * a).copy()
        Y_minus = pin.computeJointTorqueRegressor(self._model_no_gravity, free_data, q, 0.5 * (dq - v), -0.5 * a).copy()
        return (Y_plus - Y_minus)[:, self.base.columns]

    def _model_term(self, q, dq, v, a, theta1) -> np.ndarray:
        """Y(q, q̇, v, a) θ̂1 as D(q) a + C(q, q̇) v + G(q) + Y (θ̂1 − β) [N.m] (no regressor at θ̂1 = β)."""
        model, data = self.rigid.model, self.rigid.model.createData()
        D = pin.crba(model, data, q)
        D = np.triu(D) + np.triu(D, 1).T
        C = pin.computeCoriolisMatrix(model, data, q, dq)
        G = pin.computeGeneralizedGravity(model, data, q)
        delta = theta1 - self.base.nominal
        rest = self._regressor(q, dq, v, a) @ delta if np.any(delta) else 0.0
        return D @ a + C @ v + G + rest

    def law(self, t: float, x: np.ndarray, y: Measurement, ref: ReferenceSample) -> LawOutput:
        g = self.gains.at(t)
        L1, L2, L3, L4 = (np.diag(g[k]) for k in ("Lambda1", "Lambda2", "Lambda3", "Lambda4"))
        T1, T2 = np.diag(g["tau1"]), np.diag(g["tau2"])
        G1, G2, G3, G4 = (np.diag(g[k]) for k in ("Gamma1", "Gamma2", "Gamma3", "Gamma4"))
        alpha1, alpha2 = self.block(x, "alpha1"), self.block(x, "alpha2")
        th1, th2, th3, th4 = (self.block(x, f"theta_hat{i}") for i in (1, 2, 3, 4))
        q, dq, q_m, dq_m = y
        q_d, dq_d, ddq_d = ref

        q_tilde = q - q_d  # eq. (10)
        v1 = dq_d - L1 @ q_tilde
        a1 = ddq_d - L1 @ (dq - dq_d)
        r1 = dq - v1
        u_r = self._model_term(q, dq, v1, a1, th1) - L2 @ r1  # eq. (11)
        alpha1_bar = q + np.diag(u_r) @ th2  # eqs. (9), (16)
        dalpha1 = np.linalg.inv(T1) @ (alpha1_bar - alpha1)  # eq. (12)
        z1 = q_m - alpha1  # eq. (13)
        alpha2_bar = dalpha1 - L3 @ z1  # eq. (20)
        dalpha2 = np.linalg.inv(T2) @ (alpha2_bar - alpha2)  # eq. (21)
        z2 = dq_m - alpha2  # eq. (22)
        u = np.diag(q_m - q) @ th3 + np.diag(dalpha2) @ th4 - L4 @ z2  # eq. (28)
        Y = self._regressor(q, dq, v1, a1)
        dth1 = -G1 @ Y.T @ r1 - g["eta1"][0] * G1 @ th1  # eq. (38)
        dth2 = -G2 @ np.diag(u_r) @ r1 - g["eta2"][0] * G2 @ th2
        dth3 = -G3 @ np.diag(q_m - q) @ z2 - g["eta3"][0] * G3 @ th3
        dth4 = -G4 @ np.diag(dalpha2) @ z2 - g["eta4"][0] * G4 @ th4
        return LawOutput(u, np.concatenate([dalpha1, dalpha2, dth1, dth2, dth3, dth4]))

    def initial_state(self, t: float, y: Measurement, ref: ReferenceSample) -> np.ndarray:
        """α1(0) = ᾱ1(0), α2(0) = ᾱ2(0) (eqs. 12, 21): the filters start at rest on their inputs."""
        x = np.concatenate([np.zeros(2 * self.n), self.theta_hat0.stacked()])
        alpha1, alpha2 = self.block(x, "alpha1"), self.block(x, "alpha2")  # views of x
        alpha1 += np.diag(self.gains.tau1) @ self.block(self.law(t, x, y, ref).dx, "alpha1")  # α1 = ᾱ1
        alpha2 += np.diag(self.gains.tau2) @ self.block(self.law(t, x, y, ref).dx, "alpha2")  # α2 = ᾱ2
        return x

    def advance(self, x: np.ndarray, out: LawOutput, h: float) -> np.ndarray:
        """Filters exactly for the held ᾱ, estimates by one Euler step."""
        filters = 2 * self.n  # α1, α2 first
        x_new = x.copy()
        for i, tau in enumerate(np.concatenate([self.gains.tau1, self.gains.tau2])):
            alpha_bar = x[i] + tau * out.dx[i]
            x_new[i] = alpha_bar + (x[i] - alpha_bar) * np.exp(-h / tau)
        x_new[filters:] = x[filters:] + h * out.dx[filters:]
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
        beta = self.base.nominal
        return float(np.max(np.abs(self._regressor(q, dq, v, a) @ beta - self._model_term(q, dq, v, a, beta))))


def random_gains(n: int, p: int, rng: np.random.Generator, scheduled: bool = False) -> DSCGains:
    """Positive gains drawn at random (constant, or each Gamma and eta a sinusoid of 1.3 rad/s: only they may vary
    in time), for comparisons at random states."""
    c = lambda size, lo, hi: Constant(rng.uniform(lo, hi, size))  # noqa: E731
    s = lambda size, lo, hi: Sinusoidal(rng.uniform(lo, hi, size), omega=1.3, offset=rng.uniform(lo, hi, size))  # noqa: E731
    g = s if scheduled else c
    return DSCGains(
        Lambda1=c(n, 5, 60), Lambda2=c(n, 5, 60), Lambda3=c(n, 20, 150), Lambda4=c(n, 1, 5),
        tau1=rng.uniform(1e-3, 5e-3, n), tau2=rng.uniform(1e-3, 5e-3, n),
        Gamma1=g(p, 1e-5, 1e-4), Gamma2=g(n, 1e-5, 1e-4), Gamma3=g(n, 1e-5, 1e-4), Gamma4=g(n, 1e-5, 1e-4),
        eta1=g(1, 1e-4, 1e-3), eta2=g(1, 1e-4, 1e-3), eta3=g(1, 1e-4, 1e-3), eta4=g(1, 1e-4, 1e-3),
    )
