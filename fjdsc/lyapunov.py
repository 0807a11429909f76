"""The Lyapunov function V = V1 + V2 + V3 of eqs. (34)-(37), evaluated along a run.

.. math::
    V_1 = \\tfrac12 r_1^T D(q) r_1 + \\tfrac12 z_1^T z_1 + \\tfrac12 z_2^T J z_2      \\qquad (35)

    V_2 = \\tfrac12 s_1^T s_1 + \\tfrac12 s_2^T s_2, \\quad s_i = \\alpha_i - \\bar\\alpha_i   \\qquad (36)

    V_3 = \\tfrac12 \\tilde\\theta_1^T \\Gamma_1^{-1} \\tilde\\theta_1
        + \\tfrac12 \\tilde\\theta_2^T K \\Gamma_2^{-1} \\tilde\\theta_2
        + \\tfrac12 \\tilde\\theta_3^T \\Gamma_3^{-1} \\tilde\\theta_3
        + \\tfrac12 \\tilde\\theta_4^T \\Gamma_4^{-1} \\tilde\\theta_4                 \\qquad (37)

with θ̃ = θ − θ̂ and the true θ. Where a scheduled Γ is not positive, V3 is
undefined and reported as NaN.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .controllers.base import Measurement, ReferenceSample

if TYPE_CHECKING:
    from .experiment import Setup
    from .result import Result


def lyapunov_terms(setup: "Setup", result: "Result") -> np.ndarray:
    """V1, V2, V3 at every sample of a run, shape (N, 3)."""
    ctrl, plant = setup.controller, setup.plant
    K, J = plant.stiffness, plant.motor_inertia
    theta = setup.nominal.stacked()
    n, p = ctrl.n, ctrl.p
    out = np.full((len(result.t), 3), np.nan)
    with np.errstate(all="ignore"):
        for i, t in enumerate(result.t):
            y = Measurement(result.q[i], result.dq[i], result.q_m[i], result.dq_m[i])
            ref = ReferenceSample(result.q_d[i], result.dq_d[i], *setup.reference.sample(t)[2:])
            s = ctrl.signals(t, result.controller_state[i], y, ref)
            D = setup.rigid.inertia(result.q[i])
            v1 = 0.5 * s.r1 @ D @ s.r1 + 0.5 * s.z1 @ s.z1 + 0.5 * s.z2 @ (J * s.z2)
            s1, s2 = s.alpha1 - s.alpha1_bar, s.alpha2 - s.alpha2_bar
            v2 = 0.5 * (s1 @ s1 + s2 @ s2)
            g = ctrl.gains.at(t)
            err = theta - result.theta_hat[i]
            e1, e2, e3, e4 = err[:p], err[p : p + n], err[p + n : p + 2 * n], err[p + 2 * n :]
            gammas = np.concatenate([g["Gamma1"], g["Gamma2"], g["Gamma3"], g["Gamma4"]])
            if np.all(gammas > 0):
                v3 = 0.5 * (e1 @ (e1 / g["Gamma1"]) + e2 @ (K * e2 / g["Gamma2"]) + e3 @ (e3 / g["Gamma3"]) + e4 @ (e4 / g["Gamma4"]))
            else:
                v3 = np.nan
            out[i] = (v1, v2, v3)
    return out
