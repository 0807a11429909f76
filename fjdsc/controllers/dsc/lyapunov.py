"""The DSC's own diagnostics: the Lyapunov function V = V1 + V2 + V3 of eqs. (34)-(37) along a run.

.. math::
    V_1 = \\tfrac12 r_1^T D(q) r_1 + \\tfrac12 z_1^T z_1 + \\tfrac12 z_2^T J z_2      \\qquad (35)

    V_2 = \\tfrac12 s_1^T s_1 + \\tfrac12 s_2^T s_2, \\quad s_i = \\alpha_i - \\bar\\alpha_i   \\qquad (36)

    V_3 = \\tfrac12 \\tilde\\theta_1^T \\Gamma_1^{-1} \\tilde\\theta_1
        + \\tfrac12 \\tilde\\theta_2^T K \\Gamma_2^{-1} \\tilde\\theta_2
        + \\tfrac12 \\tilde\\theta_3^T \\Gamma_3^{-1} \\tilde\\theta_3
        + \\tfrac12 \\tilde\\theta_4^T \\Gamma_4^{-1} \\tilde\\theta_4                 \\qquad (37)

with θ̃ = θ̂ − θ (the convention of eqs. 17, 29, 39-44; see ``dsc_law``) and the true θ; V3 is
quadratic in θ̃, so the sign does not change it. Where a scheduled Γ is not positive, V3 is
undefined and reported as NaN. ``AdaptiveDSC.diagnostics`` calls this module.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from fjdsc.controllers.base import Measurement, ReferenceSample, block_slices
from fjdsc.controllers.dsc.law import estimates_slice, state_blocks

if TYPE_CHECKING:
    from fjdsc.controllers.dsc.controller import AdaptiveDSC
    from fjdsc.plant import FlexibleJointPlant

#: the names of the series ``lyapunov_terms`` returns, in order
LYAPUNOV_NAMES = ("V1", "V2", "V3")


def lyapunov_function(ctrl: AdaptiveDSC, plant: FlexibleJointPlant, theta_true: np.ndarray):
    """V1, V2, V3 as one CasADi function of (t, y, x_c, q_d, q̇_d, q̈_d) -> 3-vector.

    The law's signals are ``AdaptiveDSC.symbolic_signals`` on SX; D(q) is the true plant's.
    """
    import casadi as ca

    from fjdsc.model.symbolic import SymbolicRigidModel

    n, p = ctrl.n, ctrl.p
    sym = SymbolicRigidModel(plant.rigid.model)
    t = ca.SX.sym("t")
    y = ca.SX.sym("y", 4 * n)
    xc = ca.SX.sym("xc", ctrl.state_size)
    ref = ReferenceSample(ca.SX.sym("q_d", n), ca.SX.sym("dq_d", n), ca.SX.sym("ddq_d", n))
    meas = Measurement(y[:n], y[n : 2 * n], y[2 * n : 3 * n], y[3 * n :])
    s = ctrl.symbolic_signals(t, xc, meas, ref, sym)
    K, J = ca.DM(plant.stiffness), ca.DM(plant.motor_inertia)
    D = sym.inertia(meas.q)  # the true D(q)
    g = ctrl.symbolic_gains(t)
    err = xc[estimates_slice(n, p)] - ca.DM(theta_true)  # θ̃ = θ̂ − θ
    estimates = [block for block in state_blocks(n, p) if block.estimate]
    e1, e2, e3, e4 = (err[where] for where in block_slices(estimates).values())

    V1 = 0.5 * s.r1.T @ D @ s.r1 + 0.5 * s.z1.T @ s.z1 + 0.5 * s.z2.T @ (J * s.z2)  # eq. (35)
    s1, s2 = s.alpha1 - s.alpha1_bar, s.alpha2 - s.alpha2_bar  # eq. (30)
    V2 = 0.5 * s1.T @ s1 + 0.5 * s2.T @ s2  # eq. (36)
    V3 = 0.5 * (e1.T @ (e1 / g.Gamma1) + e2.T @ (K * e2 / g.Gamma2)
                + e3.T @ (e3 / g.Gamma3) + e4.T @ (e4 / g.Gamma4))  # eq. (37)

    gammas_positive = ca.mmin(ca.vertcat(g.Gamma1, g.Gamma2, g.Gamma3, g.Gamma4)) > 0
    V3 = ca.if_else(gammas_positive, V3, np.nan)  # V3 is undefined where a scheduled Γ is not positive
    return ca.Function("lyapunov", [t, y, xc, *ref], [ca.vertcat(V1, V2, V3)])


def lyapunov_terms(ctrl: AdaptiveDSC, plant: FlexibleJointPlant, theta_true: np.ndarray,
                   t: np.ndarray, y: np.ndarray, x: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """V1, V2, V3 at every sample, shape (N, 3), the function mapped over the samples in one call.

    Args:
        ctrl: the controller of the run.
        plant: the true plant.
        theta_true: the true θ1..θ4 stacked.
        t: times [s], shape (N,); y: plant states, shape (N, 4n); x: x_c, shape (N, s);
        ref: (q_d, q̇_d, q̈_d) stacked per sample, shape (N, 3n).
    """
    if len(t) == 0:
        return np.zeros((0, 3))
    n = ctrl.n
    V = lyapunov_function(ctrl, plant, theta_true).map(len(t))
    with np.errstate(all="ignore"):
        out = V(t[None, :], y.T, x.T, ref[:, :n].T, ref[:, n : 2 * n].T, ref[:, 2 * n :].T)
    return np.array(out).T
