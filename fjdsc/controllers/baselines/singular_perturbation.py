"""Spong's composite control of stiff flexible joints (singular perturbation, 1987).

.. math::
    u = \\underbrace{(D(q) + J)(\\ddot q_d - K_d \\dot e - K_p e) + C(q, \\dot q) \\dot q + G(q)}_{u_s}
        + \\underbrace{K_v (\\dot q - \\dot q_m)}_{u_f}, \\qquad e = q - q_d

M. W. Spong, "Modeling and control of elastic joint robots", ASME J. Dynamic
Systems, Measurement and Control 109, 1987 (and Spong, Khorasani, Kokotović,
IEEE J. Robotics and Automation 3(4), 1987): as K → ∞ the slow subsystem is the
rigid arm with the motor inertia added, (D + J) q̈ + C q̇ + G = u_s, controlled
by computed torque; the fast term damps the spring's oscillation
J δ̈ + K_v δ̇ + K δ ≈ 0 of the deflection δ = q_m − q.

Gains (the rule, not tuned per plot): Kp = ω², Kd = 2 ζ ω (ω = 20 rad/s, ζ = 1)
as ``computed_torque_rigid``; Kv_i = 2 ζ_f √(K_i J_i) [N.m.s/rad] with ζ_f = 0.7,
the fast loop's damping ratio. ``controller.gains`` may give ``bandwidth``,
``damping``, ``fast_damping``, ``Kp``, ``Kd`` or ``Kv``.
"""

from __future__ import annotations

from functools import partial

import numpy as np

from fjdsc.controllers.baselines.build import for_arm
from fjdsc.controllers.baselines.sections import SingularPerturbationSection
from fjdsc.controllers.baselines.stateless import StatelessController, gain_vector, link_gains
from fjdsc.controllers.plugin import ControllerType
from fjdsc.validation.arguments import per_joint

#: Damping ratio ζ_f of the fast (spring) loop when none is given.
DEFAULT_FAST_DAMPING = 0.7


class SingularPerturbation(StatelessController):
    """u = (D + J)(q̈_d − Kd ė − Kp e) + C q̇ + G + Kv (q̇ − q̇_m).

    Args:
        rigid: the arm's rigid model (true D, C, G).
        motor_inertia: J per joint [kg.m^2].
        Kp, Kd: link error gains [1/s^2], [1/s].
        Kv: fast damping per joint [N.m.s/rad].
        reference: the desired trajectory used when ``step`` is given none.
    """

    #: The numbers that are inputs of a compiled loop (``fjdsc.simulation.compiled.parameters``).
    __parameters__ = ("Kp", "Kd", "Kv", "motor_inertia")

    GAIN_NAMES = ("Kp", "Kd", "Kv")

    def __init__(self, rigid, motor_inertia, Kp, Kd, Kv, reference=None) -> None:
        n = rigid.n
        self.motor_inertia = per_joint(motor_inertia, n, "motor inertia J", "kg.m^2", positive=True)
        self.Kp, self.Kd = link_gains(n, Kp=Kp, Kd=Kd)
        self.Kv = gain_vector(Kv, n, "Kv", "N.m.s/rad")
        super().__init__(rigid, reference)

    @classmethod
    def for_arm(cls, rigid, plant, reference, bandwidth=None, damping=None, fast_damping=None,
                Kp=None, Kd=None, Kv=None) -> SingularPerturbation:
        """The rule's gains (module docstring) on the arm's K and J, overridden by the given ones."""
        zf = DEFAULT_FAST_DAMPING if fast_damping is None else fast_damping
        Kv = 2 * zf * np.sqrt(plant.stiffness * plant.motor_inertia) if Kv is None else Kv
        return cls(rigid, plant.motor_inertia, *link_gains(rigid.n, bandwidth, damping, Kp, Kd), Kv, reference)

    def torque(self, ops, dynamics, y, ref):
        e, de = y.q - ref.q_d, y.dq - ref.dq_d
        a = ref.ddq_d - ops.const(self.Kd) * de - ops.const(self.Kp) * e
        u_s = dynamics.rnea(y.q, y.dq, a) + ops.const(self.motor_inertia) * a  # (D + J) a + C q̇ + G
        return u_s + ops.const(self.Kv) * (y.dq - y.dq_m)  # u_f = Kv (q̇ − q̇_m)


#: ``controller.type: singular_perturbation``: given the true model, shown for scale.
TYPE = ControllerType("singular_perturbation", SingularPerturbationSection, partial(for_arm, SingularPerturbation),
                      "model_based", SingularPerturbation)
