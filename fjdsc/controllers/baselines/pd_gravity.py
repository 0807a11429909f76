"""Motor-side PD with gravity compensation and feed-forward (Tomei 1991), the industrial default, for tracking.

.. math::
    q_{md} = q_d + K^{-1} G(q_d), \\qquad
    u = K_p (q_{md} - q_m) + K_d (\\dot q_d - \\dot q_m) + G(q_d)

P. Tomei, "A simple PD controller for robots with elastic joints", IEEE Trans.
Automatic Control 36(10), 1991: PD on the motor positions only, with the
gravity torque at the desired position and the motor position that holds it
through the springs (exact for regulation; for a moving q_d it is the static
feed-forward of the desired position, without inertial terms). Tomei damps
−K_d q̇_m, which for regulation is the same thing; on a moving reference it is
a drag of K_d q̇_d that makes the motor lag by about 2ζ/ω of the reference's
rate, so the D term here acts on the velocity error q̇_d − q̇_m, as a user
tracking a trajectory writes it (q̇_md's K⁻¹ Ġ(q_d) term left out).

Gains (a rule, not tuned per plot). Each joint's motor loop is critically
damped (ζ = 1) on the inertia it moves, M_i = D_ii(q_d(0)) + J_i [kg.m^2], at
the bandwidth

    ω_i = min(ω, √(K_i / M_i))  [rad/s],   ω = 20 rad/s (``stateless.DEFAULT_BANDWIDTH``),

so Kp_i = ω_i² M_i [N.m/rad], Kd_i = 2 ζ ω_i M_i [N.m.s/rad]. ω is the link
bandwidth the examples give the DSC's ``gains: suggest``; the cap keeps the
motor loop no faster than the spring-link mode √(K_i / M_i): a faster motor
loop only pushes against the spring (and at 1 kHz sampling a larger K_d on the
small J diverges: 20 rad/s uncapped did on the paper arm). Measured (worst
joint's max |e|, CVODES; Tomei's −K_d q̇_m at ω = 10 rad/s → this rule): UR5
4 s, 0.39 → 0.03 rad (the cap does not bind; the D term on the velocity error
removes the lag); the paper arm sampled at 1 kHz on 0.5 sin(πt), 0.71 →
0.62 rad; the paper arm on its 1 Hz baseline, 3.1 → 3.4 rad. There the
spring mode (≈ 8 rad/s on joint 1) lies next to the reference's 2π rad/s and
no gain of this law tracks it (ω from 2 to 60 rad/s, ζ from 1 to 4, either
D term: max |e| above 1 rad on a 1 rad reference): the method's limit, not
its tuning.
``controller.gains`` may give ``bandwidth`` (ω), ``damping`` (ζ), ``Kp`` or ``Kd``.
"""

from __future__ import annotations

from functools import partial

import numpy as np

from fjdsc.controllers.baselines.build import for_arm
from fjdsc.controllers.baselines.sections import PDGravitySection
from fjdsc.controllers.baselines.stateless import DEFAULT_BANDWIDTH, DEFAULT_DAMPING, StatelessController, gain_vector
from fjdsc.controllers.plugin import ControllerType
from fjdsc.validation.arguments import per_joint

#: The motor loop's bandwidth is at most this multiple of the spring-link mode √(K/M).
SPRING_SEPARATION = 1.0


class PDGravity(StatelessController):
    """u = Kp (q_d + K⁻¹G(q_d) − q_m) + Kd (q̇_d − q̇_m) + G(q_d).

    Args:
        rigid: the arm's rigid model (true G).
        stiffness: the joints' K [N.m/rad].
        Kp: motor position gain per joint [N.m/rad].
        Kd: motor velocity gain per joint [N.m.s/rad].
        reference: the desired trajectory used when ``step`` is given none.
    """

    #: The numbers that are inputs of a compiled loop (``fjdsc.simulation.compiled.parameters``).
    __parameters__ = ("Kp", "Kd", "stiffness")

    def __init__(self, rigid, stiffness, Kp, Kd, reference=None) -> None:
        n = rigid.n
        self.stiffness = per_joint(stiffness, n, "stiffness K", "N.m/rad", positive=True)
        self.Kp, self.Kd = gain_vector(Kp, n, "Kp", "N.m/rad"), gain_vector(Kd, n, "Kd", "N.m.s/rad")
        super().__init__(rigid, reference)

    @staticmethod
    def bandwidth(stiffness: np.ndarray, inertia: np.ndarray, bandwidth: float | None = None) -> np.ndarray:
        """ω_i = min(ω, SPRING_SEPARATION √(K_i / M_i)) per joint [rad/s]; a given ``bandwidth`` is ω."""
        w = DEFAULT_BANDWIDTH if bandwidth is None else bandwidth
        return np.minimum(w, SPRING_SEPARATION * np.sqrt(np.asarray(stiffness) / np.asarray(inertia)))

    @classmethod
    def for_arm(cls, rigid, plant, reference, bandwidth=None, damping=None, Kp=None, Kd=None) -> PDGravity:
        """The rule's gains (module docstring) on the arm's D(q_d(0)), K and J, overridden by the given ones."""
        z = DEFAULT_DAMPING if damping is None else damping
        M = np.diag(rigid.inertia(np.asarray(reference.sample(0.0)[0], dtype=float))) + plant.motor_inertia
        w = cls.bandwidth(plant.stiffness, M, bandwidth)
        return cls(rigid, plant.stiffness, w * w * M if Kp is None else Kp, 2 * z * w * M if Kd is None else Kd,
                   reference)

    def torque(self, ops, dynamics, y, ref):
        G_d = dynamics.gravity(ref.q_d)  # G(q_d)
        q_md = ref.q_d + G_d / ops.const(self.stiffness)  # q_md = q_d + K⁻¹ G(q_d)
        return ops.const(self.Kp) * (q_md - y.q_m) + ops.const(self.Kd) * (ref.dq_d - y.dq_m) + G_d


#: ``controller.type: pd_gravity``: given the true model, shown for scale.
TYPE = ControllerType("pd_gravity", PDGravitySection, partial(for_arm, PDGravity), "model_based", PDGravity)
