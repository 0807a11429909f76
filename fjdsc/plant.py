"""Spong's flexible-joint arm: a rigid arm driven through joint springs by motors.

.. math::
    D(q)\\ddot q + C(q,\\dot q)\\dot q + G(q) + K(q - q_m) = \\tau_{ext}   \\qquad (1)

    J \\ddot q_m + K(q_m - q) = u                                            \\qquad (2)

State ``x = (q, q̇, q_m, q̇_m)``, each of length n; ``τ_ext`` is an optional
link-side torque (the paper's joint disturbances).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from fjdsc.validation.arguments import per_joint
from fjdsc.model.rigid import RigidModel


@dataclass
class FlexibleJointPlant:
    """The flexible-joint arm of eqs. (1)-(2).

    Attributes:
        rigid: the link-side rigid model.
        stiffness: K, the joint stiffness per joint [N.m/rad].
        motor_inertia: J, the motor inertia per joint, reflected to the joint [kg.m^2].
        friction: joint friction (``fjdsc.loop_effects.Friction``), or None: the plant's only; no controller knows it.
    """

    rigid: RigidModel
    stiffness: np.ndarray
    motor_inertia: np.ndarray
    friction: Any = None

    def __post_init__(self) -> None:
        n = self.rigid.n
        self.stiffness = per_joint(self.stiffness, n, "stiffness K", "N.m/rad", positive=True)
        self.motor_inertia = per_joint(self.motor_inertia, n, "motor inertia J", "kg.m^2", positive=True)

    @property
    def n(self) -> int:
        """Number of joints."""
        return self.rigid.n

    @property
    def state_size(self) -> int:
        """Length of the state (q, q̇, q_m, q̇_m)."""
        return 4 * self.rigid.n

    def split(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(q, q̇, q_m, q̇_m) from a state vector."""
        n = self.n
        return x[:n], x[n : 2 * n], x[2 * n : 3 * n], x[3 * n : 4 * n]

    def spring_torque(self, q: np.ndarray, q_m: np.ndarray) -> np.ndarray:
        """K (q_m − q) [N.m]: the torque the joint spring puts on the link."""
        return self.stiffness * (q_m - q)

    def derivative(self, x: np.ndarray, u: np.ndarray, tau_ext: np.ndarray | None = None) -> np.ndarray:
        """ẋ for motor torque u [N.m] and link-side torque τ_ext [N.m], eqs. (1)-(2)."""
        q, dq, q_m, dq_m = self.split(x)
        spring = self.stiffness * (q_m - q)
        tau = spring if tau_ext is None else spring + tau_ext
        motor = u - spring
        if self.friction is not None:  # loop effect: friction (fjdsc.loop_effects.friction)
            tau = tau - self.friction.link_torque(dq)
            motor = motor - self.friction.motor_torque(dq_m)
        ddq = self.rigid.forward_dynamics(q, dq, tau)  # eq. (1)
        ddq_m = motor / self.motor_inertia  # eq. (2)
        return np.concatenate((dq, ddq, dq_m, ddq_m))

    def energy(self, x: np.ndarray) -> float:
        """Total energy [J]: link and motor kinetic, spring and gravity potential."""
        q, dq, q_m, dq_m = self.split(x)
        deflection = q_m - q
        return (
            self.rigid.kinetic_energy(q, dq)
            + 0.5 * float(dq_m @ (self.motor_inertia * dq_m))
            + 0.5 * float(deflection @ (self.stiffness * deflection))
            + self.rigid.potential_energy(q)
        )

    def nominal_theta(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The true θ2 = diag(K⁻¹), θ3 = diag(K), θ4 = diag(J) of section 3.1."""
        return 1.0 / self.stiffness, self.stiffness.copy(), self.motor_inertia.copy()
