"""Spong's flexible-joint arm: a rigid arm driven through joint springs by motors.

.. math::
    D(q)\\ddot q + C(q,\\dot q)\\dot q + G(q) + K(q - q_m) = \\tau_{ext}   \\qquad (1)

    J \\ddot q_m + K(q_m - q) = u                                            \\qquad (2)

State ``x = (q, q̇, q_m, q̇_m)``, each of length n; ``τ_ext`` is an optional
link-side torque (the paper's joint disturbances).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from fjdsc.model.rigid import RigidModel
from fjdsc.validation.arguments import per_joint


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

    #: The numbers that are inputs of a compiled loop (the model and friction are its structure).
    __parameters__: ClassVar[tuple[str, ...]] = ("stiffness", "motor_inertia")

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

    def derivative(self, x: Any, u: Any, tau_ext: Any = None, ops: Any = None, dynamics: Any = None,
                   t: Any = 0.0) -> Any:
        """ẋ for motor torque u [N.m] and link-side torque τ_ext [N.m], eqs. (1)-(2), at time t [s].

        Args:
            x: the state (q, q̇, q_m, q̇_m), numbers or symbols.
            u: the motor torque [N.m].
            tau_ext: the link-side torque [N.m], or None.
            ops: the array operations (``concat``, ``const``) of the law's namespaces, e.g. CasADi's
                (``fjdsc.controllers.ops.casadi_ops``); None: numpy.
            dynamics: what gives q̈ (``forward_dynamics(q, q̇, τ)``), e.g. the symbolic model; None: ``rigid``.
            t: the time [s], a number or a symbol; every engine passes it. This plant's dynamics do not depend
                on it; a plant whose links change during a run does (``fjdsc.loop_effects.payload.PayloadPlant``).
        """
        concat, const = (np.concatenate, np.asarray) if ops is None else (ops.concat, ops.const)
        rigid = self.link_dynamics(t, ops, dynamics)
        q, dq, q_m, dq_m = self.split(x)
        stiffness, motor_inertia = const(self.stiffness), const(self.motor_inertia)
        spring = stiffness * (q_m - q)
        tau = spring if tau_ext is None else spring + tau_ext
        motor = u - spring
        if self.friction is not None:  # loop effect: friction (fjdsc.loop_effects.friction), on numpy or CasADi
            lib = np if ops is None else _casadi()
            tau = tau - self.friction.link_torque(dq, lib)
            motor = motor - self.friction.motor_torque(dq_m, lib)
        ddq = rigid.forward_dynamics(q, dq, tau)  # eq. (1)
        ddq_m = motor / motor_inertia  # eq. (2)
        return concat([dq, ddq, dq_m, ddq_m])

    def link_dynamics(self, t: Any, ops: Any = None, dynamics: Any = None) -> Any:
        """What gives the links' q̈ = D⁻¹(τ − C q̇ − G) at time t [s] (``forward_dynamics(q, q̇, τ)``):
        ``dynamics`` when given (the symbolic model of ``rigid``), else ``rigid``; time-invariant here."""
        return self.rigid if dynamics is None else dynamics

    def integrate_held(self, x: np.ndarray, u: np.ndarray, h: float, substeps: int = 1, t: float = 0.0,
                       tau_ext: Callable[[float], np.ndarray] | None = None) -> np.ndarray:
        """The state after h [s] from x at time t [s] with u [N.m] held, by ``substeps`` RK4 steps (``integrate_held``).

        ``tau_ext``: the link-side torque [N.m] as a function of time, or None.
        """
        def f(ti: float, xi: np.ndarray) -> np.ndarray:
            return self.derivative(xi, u, None if tau_ext is None else tau_ext(ti), t=ti)

        return integrate_held(f, t, x, h / substeps, substeps)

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


def integrate_held(derivative: Callable[[Any, Any], Any], t: Any, x: Any, dt: float, substeps: int = 1) -> Any:
    """x after ``substeps`` classic RK4 steps of dt [s] from time t [s] of ẋ = derivative(t, x).

    The input is held (zero-order hold) inside ``derivative``; numbers or symbols (CasADi) alike.
    """
    for i in range(substeps):
        ti = t + i * dt
        k1 = derivative(ti, x)
        k2 = derivative(ti + 0.5 * dt, x + 0.5 * dt * k1)
        k3 = derivative(ti + 0.5 * dt, x + 0.5 * dt * k2)
        k4 = derivative(ti + dt, x + dt * k3)
        x = x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x


def _casadi() -> Any:
    """The CasADi module (imported on first symbolic use)."""
    import casadi

    return casadi
