"""Rigid-model computed torque, applied as motor torque as though the joints were rigid.

.. math::
    u = D(q) (\\ddot q_d - K_d \\dot e - K_p e) + C(q, \\dot q) \\dot q + G(q), \\qquad e = q - q_d

with the true D, C, G of the arm (the RNEA of the rigid model at q, q̇ and the
commanded acceleration). On a rigid arm it gives ë + Kd ė + Kp e = 0 (Spong,
Hutchinson and Vidyasagar, *Robot Modeling and Control*, 2006, section 8.3;
Luh, Walker and Paul 1980); on a flexible-joint arm the springs and motors
stand between u and the links, which is what ignoring the flexibility costs.

Gains (the rule, not tuned per plot): Kp = ω², Kd = 2 ζ ω per joint, ω = 20 rad/s
and ζ = 1 unless ``controller.gains`` gives ``bandwidth``, ``damping``, ``Kp`` or ``Kd``.
"""

from __future__ import annotations

from functools import partial

from fjdsc.controllers.baselines.build import for_arm
from fjdsc.controllers.baselines.sections import ComputedTorqueSection
from fjdsc.controllers.baselines.stateless import StatelessController, link_gains
from fjdsc.controllers.plugin import ControllerType


class ComputedTorqueRigid(StatelessController):
    """u = D(q)(q̈_d − Kd ė − Kp e) + C(q, q̇) q̇ + G(q), the true rigid model.

    Args:
        rigid: the arm's rigid model (true parameters).
        Kp: position gain per joint [1/s^2].
        Kd: velocity gain per joint [1/s].
        reference: the desired trajectory used when ``step`` is given none.
    """

    #: The numbers that are inputs of a compiled loop (``fjdsc.simulation.compiled.parameters``).
    __parameters__ = ("Kp", "Kd")

    def __init__(self, rigid, Kp, Kd, reference=None) -> None:
        self.Kp, self.Kd = link_gains(rigid.n, Kp=Kp, Kd=Kd)
        super().__init__(rigid, reference)

    @classmethod
    def for_arm(cls, rigid, plant, reference, **gains) -> ComputedTorqueRigid:
        """The rule's gains (module docstring), overridden by the keys of ``gains``."""
        return cls(rigid, *link_gains(rigid.n, **gains), reference)

    def torque(self, ops, dynamics, y, ref):
        e, de = y.q - ref.q_d, y.dq - ref.dq_d
        a = ref.ddq_d - ops.const(self.Kd) * de - ops.const(self.Kp) * e  # ë + Kd ė + Kp e = 0
        return dynamics.rnea(y.q, y.dq, a)  # D(q) a + C(q, q̇) q̇ + G(q)


#: ``controller.type: computed_torque_rigid``: given the true model, shown for scale.
TYPE = ControllerType("computed_torque_rigid", ComputedTorqueSection, partial(for_arm, ComputedTorqueRigid),
                      "model_based", ComputedTorqueRigid)
