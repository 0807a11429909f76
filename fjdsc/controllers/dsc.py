"""The adaptive dynamic surface controller of section 3, eqs. (9)-(38).

Internal state x_c = (α1, α2, θ̂1, θ̂2, θ̂3, θ̂4): the two first-order DSC
filters and the four parameter estimates. Sign convention (as in the paper's
analysis): q̃ = q − q_d, r1 = q̇ − v1, θ̃ = θ − θ̂.

One evaluation serves ``law``, ``step`` and ``signals``. Every term of the law
that is linear in the inputs ``s = (q, q̇, q_m, q̇_m, q_d, q̇_d, q̈_d, α1, α2)``
(q̃, v1, a1, r1, z1, z2, x1 − q, and the parts of ᾱ1, ᾱ2 and u that do not
involve an estimate) comes out of one matrix product ``M s``, the matrix
built once from the gains by ``_linear_rows``, which writes eqs. (10), (12),
(13), (20)-(22), (26) row by row. The rest, the regressor and the products
with the estimates, follows in a few vector operations on preallocated
buffers. ``signals`` runs the same evaluation and copies every intermediate
out; the tests check both against the equations written plainly.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..errors import FjdscError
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


#: Blocks (n rows each) of L = M s, in this order. ``u_r`` and ``dalpha2`` are rows of
#: zeros in M, filled after the regressor, so that (u_r, x1 − q, α̇2) and (r1, z2, z2)
#: are adjacent: the excitations of θ̂2, θ̂3, θ̂4 in eq. (38) are then one product.
_ROWS = ("q_tilde", "v1", "a1", "x_plus", "x_minus", "c_ur", "c_da1", "c_da2", "c_u", "z1",
         "u_r", "deflection", "dalpha2", "r1", "z2", "z2_again")
_R = {name: i for i, name in enumerate(_ROWS)}


def _linear_rows(n: int, g: dict) -> np.ndarray:
    """M, shape (16 n, 9 n): the terms of eqs. (10)-(26) that are linear in s, block by block."""
    eye, zero = np.eye(n), np.zeros((n, n))
    names = ("q", "dq", "q_m", "dq_m", "q_d", "dq_d", "ddq_d", "alpha1", "alpha2")
    e = {k: np.hstack([eye if j == i else zero for j in range(9)]) for i, k in enumerate(names)}
    L1, L2, L3, L4 = (np.diag(g[k]) for k in ("Lambda1", "Lambda2", "Lambda3", "Lambda4"))
    inv_tau1, inv_tau2 = np.diag(1.0 / g["tau1"]), np.diag(1.0 / g["tau2"])
    rows = {}
    rows["q_tilde"] = e["q"] - e["q_d"]  # q̃ = q − q_d, eq. (10)
    rows["v1"] = e["dq_d"] - L1 @ rows["q_tilde"]  # v1 = q̇_d − Λ1 q̃
    rows["a1"] = e["ddq_d"] - L1 @ (e["dq"] - e["dq_d"])  # a1 = v̇1
    rows["r1"] = e["dq"] - rows["v1"]  # r1 = q̇ − v1
    # Y(q, q̇, v1, a1) by polarisation (RigidModel.regressor_halves): x± = (q̇ ± v1)/2, and q̇ − v1 = r1.
    rows["x_minus"] = 0.5 * rows["r1"]
    rows["x_plus"] = e["dq"] - rows["x_minus"]
    rows["c_ur"] = -L2 @ rows["r1"]  # u_r = Y θ̂1 − Λ2 r1, eq. (11)
    rows["c_da1"] = inv_tau1 @ (e["q"] - e["alpha1"])  # α̇1 = (q + K̂⁻¹u_r − α1)/τ1, eqs. (9), (12)
    rows["z1"] = e["q_m"] - e["alpha1"]  # z1 = x1 − α1, eq. (13)
    # α̇2 = (α̇1 − Λ3 z1 − α2)/τ2, eqs. (20), (21), with α̇1 = c_da1 + K̂⁻¹u_r/τ1 put in:
    rows["c_da2"] = inv_tau2 @ (rows["c_da1"] - L3 @ rows["z1"] - e["alpha2"])
    rows["z2"] = rows["z2_again"] = e["dq_m"] - e["alpha2"]  # z2 = x2 − α2, eq. (22)
    rows["c_u"] = -L4 @ rows["z2"]  # u = K̂(x1 − q) + Ĵ α̇2 − Λ4 z2, eq. (26)
    rows["deflection"] = e["q_m"] - e["q"]  # x1 − q
    rows["u_r"] = rows["dalpha2"] = np.zeros((n, 9 * n))  # filled after the regressor
    return np.vstack([rows[k] for k in _ROWS])


class _Constants(NamedTuple):
    """What the law needs from the gains at one time: M, (1/τ1, 1/(τ1 τ2)), −Γ and −ηΓ per estimate."""

    M: np.ndarray
    filter_factors: np.ndarray
    neg_gamma: np.ndarray
    neg_leak: np.ndarray
    Lambda3: np.ndarray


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
            raise FjdscError(f"theta_hat0 must stack to {p + 3 * n} entries (p={p}, 3n={3 * n}), got {x0.shape[0]}")
        self.state_size = 2 * n + p + 3 * n
        self._columns = np.asarray(base.columns)
        self._tau = np.concatenate([gains.tau1, gains.tau2])
        # M depends on Λ and τ only: with constant Λ it is built once even when Γ, η are scheduled.
        self._lambdas_constant = all(getattr(gains, f"Lambda{i}").is_constant for i in range(1, 5))
        self._linear: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self._constant = self._constants_at(0.0) if gains.is_constant else None
        self._advance_h: float | None = None
        self._advance_scale = np.empty(self.state_size)
        # Scratch buffers of one evaluation, and views into them (built once).
        self._s = np.empty(9 * n)
        self._L = np.empty(len(_ROWS) * n)
        self._excitation = np.empty(p + 3 * n)
        self._k_ur = np.empty(n)
        self._products = np.empty(2 * n)
        blk = {name: self._L[i * n : (i + 1) * n] for i, name in enumerate(_ROWS)}
        self._blk = blk
        self._q, self._s_inputs, self._s_alpha = self._s[:n], self._s[: 7 * n], self._s[7 * n :]
        self._stack_buffer = self._s_inputs  # step stacks its checked inputs straight into s
        self._ex_first, self._ex_rest = self._excitation[:p], self._excitation[p:]
        r = _R
        self._L_factors = self._L[r["u_r"] * n : (r["dalpha2"] + 1) * n]  # (u_r, x1 − q, α̇2)
        self._L_signals = self._L[r["r1"] * n : (r["z2_again"] + 1) * n]  # (r1, z2, z2)
        self._L_defl_da2 = self._L[r["deflection"] * n : (r["dalpha2"] + 1) * n]  # (x1 − q, α̇2)
        self._L_c_da = self._L[r["c_da1"] * n : (r["c_da2"] + 1) * n].reshape(2, n)
        super().__init__(reference)

    # -- constants from the gains -------------------------------------------------
    def _constants_at(self, t: float) -> _Constants:
        g = self.gains.at(t)
        gamma = np.concatenate([g["Gamma1"], g["Gamma2"], g["Gamma3"], g["Gamma4"]])
        eta = np.concatenate([np.broadcast_to(g[f"eta{i}"], np.shape(g[f"Gamma{i}"])) for i in range(1, 5)])
        if self._linear is None or not self._lambdas_constant:
            self._linear = (
                _linear_rows(self.n, g),
                np.vstack([1.0 / g["tau1"], 1.0 / (g["tau1"] * g["tau2"])]),
                np.asarray(g["Lambda3"], dtype=float),
            )
        M, filter_factors, Lambda3 = self._linear
        return _Constants(M=M, filter_factors=filter_factors, neg_gamma=-gamma, neg_leak=-(eta * gamma), Lambda3=Lambda3)

    # -- the law ---------------------------------------------------------------
    def _evaluate(self, t: float, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Eqs. (9)-(38) for the inputs in ``self._s[:7n]`` and state x: (u, ẋ_c, Y over the base parameters).

        Intermediates stay in the scratch buffers (``self._L``, ``self._k_ur``) until
        the next evaluation.
        """
        c = self._constant if self._constant is not None else self._constants_at(t)
        n, p = self.n, self.p
        blk = self._blk
        self._s_alpha[:] = x[: 2 * n]
        np.matmul(c.M, self._s, out=self._L)  # the linear terms of eqs. (10)-(26)
        Y = self.rigid.regressor_halves(self._q, blk["x_plus"], blk["x_minus"], blk["a1"])
        Y = Y.take(self._columns, axis=1)  # Y(q, q̇, v1, a1) over the base parameters, eq. (11)
        th = x[2 * n :]
        th1, th2 = th[:p], th[p : p + n]
        out = np.empty(n + self.state_size)  # (u, ẋ_c), fresh for the caller
        u, dx = out[:n], out[n:]
        u_r = np.matmul(Y, th1, out=blk["u_r"])
        u_r += blk["c_ur"]  # u_r = Y θ̂1 − Λ2 r1, eq. (11)
        k_ur = np.multiply(th2, u_r, out=self._k_ur)  # K̂⁻¹ u_r = diag(u_r) θ̂2, eq. (16)
        # (α̇1, α̇2) = (c_da1, c_da2) + (1/τ1, 1/(τ1 τ2)) K̂⁻¹u_r: eqs. (9), (12) and (20), (21)
        dalphas = dx[: 2 * n].reshape(2, n)
        np.multiply(c.filter_factors, k_ur, out=dalphas)
        dalphas += self._L_c_da
        blk["dalpha2"][:] = dalphas[1]
        prod = np.multiply(self._L_defl_da2, th[p + n :], out=self._products)  # (diag(x1 − q) θ̂3, diag(α̇2) θ̂4)
        np.add(prod[:n], prod[n:], out=u)
        u += blk["c_u"]  # u = diag(x1 − q) θ̂3 + diag(α̇2) θ̂4 − Λ4 z2, eq. (28)
        np.matmul(blk["r1"], Y, out=self._ex_first)  # Yᵀ r1
        np.multiply(self._L_factors, self._L_signals, out=self._ex_rest)  # diag(u_r) r1, diag(x1 − q) z2, diag(α̇2) z2
        dth = np.multiply(c.neg_gamma, self._excitation, out=dx[2 * n :])
        dth += c.neg_leak * th  # θ̂' = −Γ (excitation) − η Γ θ̂, eq. (38)
        return u, dx, Y

    def _load_inputs(self, y: Measurement, ref: ReferenceSample) -> None:
        np.concatenate((*y, *ref), out=self._s_inputs)

    def signals(self, t: float, x: np.ndarray, y: Measurement, ref: ReferenceSample) -> DSCSignals:
        """Evaluate eqs. (9)-(38) at time t [s], with every intermediate (copies)."""
        x = np.asarray(x, dtype=float)
        self._load_inputs(y, ref)
        u, dx, Y = self._evaluate(t, x)
        n = self.n
        blk = {k: v.copy() for k, v in self._blk.items()}
        c = self._constant if self._constant is not None else self._constants_at(t)
        alpha1, alpha2 = x[:n].copy(), x[n : 2 * n].copy()
        alpha1_bar = self._q + self._k_ur  # eqs. (9), (16)
        dalpha1 = dx[:n].copy()
        alpha2_bar = dalpha1 - c.Lambda3 * blk["z1"]  # eq. (20)
        return DSCSignals(
            blk["q_tilde"], blk["v1"], blk["a1"], blk["r1"], Y, blk["u_r"], alpha1, alpha1_bar, dalpha1,
            blk["z1"], alpha2, alpha2_bar, blk["dalpha2"], blk["z2"], u, dx,
        )

    def law(self, t: float, x: np.ndarray, y: Measurement, ref: ReferenceSample) -> LawOutput:
        self._load_inputs(y, ref)
        u, dx, _ = self._evaluate(t, np.asarray(x, dtype=float))
        return LawOutput(u, dx)

    def _law_stacked(self, t: float, x: np.ndarray, s: np.ndarray) -> LawOutput:
        """``law`` for inputs already stacked and checked by ``step``: s = (q, q̇, q_m, q̇_m, q_d, q̇_d, q̈_d)."""
        if s is not self._s_inputs:
            self._s_inputs[:] = s
        u, dx, _ = self._evaluate(t, x)
        return LawOutput(u, dx)

    def initial_state(self, t: float, y: Measurement, ref: ReferenceSample) -> np.ndarray:
        """x_c(t0) with α1(0) = ᾱ1(0) (eq. 12) and α2(0) = ᾱ2(0) (eq. 21)."""
        n = self.n
        x = np.concatenate([np.zeros(2 * n), self.theta_hat0.stacked()])
        x[:n] = self.signals(t, x, y, ref).alpha1_bar  # ᾱ1 does not depend on α1, α2
        x[n : 2 * n] = self.signals(t, x, y, ref).alpha2_bar  # with α̇1 = 0 now
        return x

    def advance(self, x: np.ndarray, out: LawOutput, h: float) -> np.ndarray:
        """Filters exactly (ᾱ held: α ← α + τ α̇ (1 − e^(−h/τ))), estimates by one Euler step.

        A period within 1e-9 of the previous one reuses its factors: a fixed-rate loop's
        ``t_k − t_(k−1)`` differs from its period only by the round-off of t.
        """
        if self._advance_h is None or abs(h - self._advance_h) > 1e-9 * self._advance_h:
            k = 2 * self.n
            self._advance_scale[:k] = self._tau * (-np.expm1(-h / self._tau))
            self._advance_scale[k:] = h
            self._advance_h = h
        return x + self._advance_scale * out.dx

    # -- views of the state ------------------------------------------------------
    def estimates(self, x: np.ndarray) -> np.ndarray:
        """θ̂1..θ̂4 stacked, from internal states x (shape (..., s)): x_c after α1, α2."""
        return x[..., 2 * self.n :]

    def theta_hat(self, x: np.ndarray | None = None) -> ThetaHat:
        """θ̂1..θ̂4 in state x (default: the state of the last ``step``)."""
        x = self._x if x is None else x
        n, p = self.n, self.p
        th = x[2 * n :]
        return ThetaHat(th[:p].copy(), th[p : p + n].copy(), th[p + n : p + 2 * n].copy(), th[p + 2 * n :].copy())
