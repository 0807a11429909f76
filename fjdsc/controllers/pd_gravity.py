"""Motor-side PD with gravity compensation and feed-forward (Tomei 1991): the industrial default.

.. math::
    q_{md} = q_d + K^{-1} G(q_d), \\qquad
    u = K_p (q_{md} - q_m) - K_d \\dot q_m + G(q_d)

P. Tomei, "A simple PD controller for robots with elastic joints", IEEE Trans.
Automatic Control 36(10), 1991: PD on the motor positions only, with the
gravity torque at the desired position and the motor position that holds it
through the springs (exact for regulation; for a moving q_d it is the static
feed-forward of the desired position, without inertial terms).

Gains (the rule, not tuned per plot): each joint's motor loop is given bandwidth
ω = 10 rad/s and damping ζ = 1 on the inertia it moves,
M_i = D_ii(q_d(0)) + J_i [kg.m^2]: Kp_i = ω² M_i [N.m/rad], Kd_i = 2 ζ ω M_i
[N.m.s/rad]. ``controller.gains`` may give ``bandwidth``, ``damping``, ``Kp`` or ``Kd``.
"""

from __future__ import annotations

import numpy as np

from ..checks import per_joint
from .stateless import DEFAULT_BANDWIDTH, DEFAULT_DAMPING, StatelessController, gain_vector


class PDGravity(StatelessController):
    """u = Kp (q_d + K⁻¹G(q_d) − q_m) − Kd q̇_m + G(q_d).

    Args:
        rigid: the arm's rigid model (true G).
        stiffness: the joints' K [N.m/rad].
        Kp: motor position gain per joint [N.m/rad].
        Kd: motor velocity gain per joint [N.m.s/rad].
        reference: the desired trajectory used when ``step`` is given none.
    """

    def __init__(self, rigid, stiffness, Kp, Kd, reference=None) -> None:
        n = rigid.n
        self.stiffness = per_joint(stiffness, n, "stiffness K", "N.m/rad", positive=True)
        self.Kp, self.Kd = gain_vector(Kp, n, "Kp", "N.m/rad"), gain_vector(Kd, n, "Kd", "N.m.s/rad")
        super().__init__(rigid, reference)

    @classmethod
    def for_arm(cls, rigid, plant, reference, bandwidth=None, damping=None, Kp=None, Kd=None) -> "PDGravity":
        """The rule's gains (module docstring) on the arm's D(q_d(0)) and J, overridden by the given ones."""
        w = DEFAULT_BANDWIDTH if bandwidth is None else bandwidth
        z = DEFAULT_DAMPING if damping is None else damping
        M = np.diag(rigid.inertia(np.asarray(reference.sample(0.0)[0], dtype=float))) + plant.motor_inertia
        return cls(rigid, plant.stiffness, w * w * M if Kp is None else Kp, 2 * z * w * M if Kd is None else Kd,
                   reference)

    def torque(self, ops, dynamics, y, ref):
        G_d = dynamics.gravity(ref.q_d)  # G(q_d)
        q_md = ref.q_d + G_d / ops.const(self.stiffness)  # q_md = q_d + K⁻¹ G(q_d)
        return ops.const(self.Kp) * (q_md - y.q_m) - ops.const(self.Kd) * y.dq_m + G_d
