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

if TYPE_CHECKING:
    from .experiment import Setup
    from .result import Result


def lyapunov_terms(setup: "Setup", result: "Result") -> np.ndarray:
    """V1, V2, V3 at every sample of a run, shape (N, 3).

    Evaluated by the closed loop's compiled graph (``fjdsc.engine.graph``), mapped over the
    samples: the law's signals at each sample, D(q) of the true model, the true θ.
    """
    import casadi as ca

    from .engine.graph import loop_functions, on_grid

    f = loop_functions(setup.plant, setup.controller, setup.reference, setup.disturbance)
    ctrl, s = setup.controller, f.signals
    n, p = ctrl.n, ctrl.p
    K, J = ca.DM(setup.plant.stiffness), ca.DM(setup.plant.motor_inertia)
    D = f.sym.inertia(f.y[:n])  # the true D(q)
    g = ctrl.symbolic_gains(f.t)
    err = ca.DM(setup.nominal.stacked()) - f.y[setup.plant.state_size + 2 * n :]  # θ̃ = θ − θ̂
    e1, e2, e3, e4 = err[:p], err[p : p + n], err[p + n : p + 2 * n], err[p + 2 * n :]

    V1 = 0.5 * s.r1.T @ D @ s.r1 + 0.5 * s.z1.T @ s.z1 + 0.5 * s.z2.T @ (J * s.z2)  # eq. (35)
    s1, s2 = s.alpha1 - s.alpha1_bar, s.alpha2 - s.alpha2_bar  # eq. (30)
    V2 = 0.5 * s1.T @ s1 + 0.5 * s2.T @ s2  # eq. (36)
    V3 = 0.5 * (e1.T @ (e1 / g.Gamma1) + e2.T @ (K * e2 / g.Gamma2)
                + e3.T @ (e3 / g.Gamma3) + e4.T @ (e4 / g.Gamma4))  # eq. (37)

    gammas_positive = ca.mmin(ca.vertcat(g.Gamma1, g.Gamma2, g.Gamma3, g.Gamma4)) > 0
    V3 = ca.if_else(gammas_positive, V3, np.nan)  # V3 is undefined where a scheduled Γ is not positive
    V = ca.Function("lyapunov", [f.t, f.y], [ca.vertcat(V1, V2, V3)])
    y = np.hstack([result.q, result.dq, result.q_m, result.dq_m, result.controller_state])
    with np.errstate(all="ignore"):
        return on_grid(V, result.t, y)[0]
