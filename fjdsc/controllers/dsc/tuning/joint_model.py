"""One joint of the closed loop, linearised: the DSC with exact estimates on a single flexible joint.

``fjdsc.controllers.dsc.tuning.suggest`` checks its suggested gains against this model (poles, steady
error for a sinusoidal reference).
"""

from __future__ import annotations

import numpy as np


def joint_closed_loop(
    d: float, k: float, j: float, Lambda1: float, Lambda2: float, Lambda3: float, Lambda4: float,
    tau1: float, tau2: float,
) -> tuple[np.ndarray, np.ndarray]:
    """The linear closed loop of one joint under the DSC with exact estimates (no gravity, D = d).

    State ``(q, q̇, q_m, q̇_m, α1, α2)``, input ``(q_d, q̇_d, q̈_d)``; the law is eqs. (9)-(28)
    with θ̂ = θ, the plant eqs. (1)-(2) for one joint.

    Args:
        d: link inertia [kg.m^2].
        k: joint stiffness [N.m/rad].
        j: motor inertia reflected to the joint [kg.m^2].
        Lambda1, Lambda2, Lambda3, Lambda4, tau1, tau2: the joint's gains (units of ``DSCGains``).

    Returns:
        (A, B) with ẋ = A x + B (q_d, q̇_d, q̈_d).
    """
    rows = np.eye(9)
    q, dq, qm, dqm, al1, al2, qd, dqd, ddqd = rows
    q_tilde = q - qd  # eq. (10)
    v1 = dqd - Lambda1 * q_tilde
    a1 = ddqd - Lambda1 * (dq - dqd)
    r1 = dq - v1
    u_r = d * a1 - Lambda2 * r1  # eq. (10), C = G = 0
    alpha1_bar = q + u_r / k  # eq. (9)
    dalpha1 = (alpha1_bar - al1) / tau1  # eq. (12)
    z1 = qm - al1  # eq. (13)
    alpha2_bar = dalpha1 - Lambda3 * z1  # eq. (20)
    dalpha2 = (alpha2_bar - al2) / tau2  # eq. (21)
    z2 = dqm - al2  # eq. (22)
    u = k * (qm - q) + j * dalpha2 - Lambda4 * z2  # eq. (26)
    ddq = k * (qm - q) / d  # eq. (1)
    ddqm = (u - k * (qm - q)) / j  # eq. (2)
    M = np.vstack([dq, ddq, dqm, ddqm, dalpha1, dalpha2])
    return M[:, :6], M[:, 6:]


def sinusoid_error_ratio(A: np.ndarray, B: np.ndarray, omega: float) -> float:
    """|q − q_d| / |q_d| in steady state for q_d = sin(ω t) through the linear loop (A, B)."""
    b = B[:, 0] + 1j * omega * B[:, 1] - omega**2 * B[:, 2]
    x = np.linalg.solve(1j * omega * np.eye(A.shape[0]) - A, b)
    return float(abs(x[0] - 1.0))
