"""A payload picked up and released during a run: the plant's links change; the controller is not told.

A rigid body of mass m (centre at a frame's origin plus an offset, inertia about it) is fixed to the body of the
joint that carries the frame, with a weight w(t) in [0, 1]:

.. math::
    w(t) = s\\big((t - t_1)/T\\big) - s\\big((t - t_2)/T\\big)

s the quintic smoothstep clipped to [0, 1] (``fjdsc.reference.smooth.smooth_rise``), t1 ``pick_up``, t2 ``release``
(never: the second term left out), T ``transition``. The rigid dynamics are linear in the standard inertial
parameters θ (eq. 5), so the arm holding w·(the payload) is the arm whose carrying body has θ_j + w(t) Δθ:

.. math::
    D_w(q) = D(q) + w(t)\\,\\Delta D(q), \\qquad (C q̇ + G)_w = C q̇ + G + w(t)\\,\\Delta(C q̇ + G)

with ΔD, Δ(Cq̇ + G) those of the payload alone: at w = 1 exactly the loaded model (``Payload.loaded``, the arm with
the payload's inertia added to the parent body, as ``mismatch.payload``). ``PayloadPlant`` evaluates q̈ of eq. (1)
with this blended model, on numbers (Pinocchio's ABA on a model whose carrying body holds θ_j + w Δθ, and the
unloaded model itself while w = 0) and on CasADi symbols (``SymbolicRigidModel.forward_dynamics`` with θ + w Δθ).
The smooth w keeps the right-hand side C² in t, so CVODES and the RK4 substeps meet no jump: the mass grows over T
(default 0.02 s), as a gripper closing. The payload's Δθ and its times are inputs of the compiled loop: runs that
differ only in mass, offset, inertia or times share it.

The controller is sized from the arm without the payload and never sees it: the adaptive law must learn it.
Static check: a payload at rest adds G_w(q) − G(q) = w J_p(q)ᵀ (−m g) (J_p the payload centre's translational
Jacobian), tested in ``tests/experiment/test_payload.py``.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pinocchio as pin

from fjdsc.errors import ConfigError, quoted
from fjdsc.loop_effects.mismatch import payload_body
from fjdsc.model.rigid import RigidModel
from fjdsc.plant import FlexibleJointPlant
from fjdsc.reference.smooth import smooth_rise

#: The payload's mass is blended in over this time when none is given [s].
DEFAULT_TRANSITION = 0.02


@dataclass
class Payload:
    """A payload on one joint's body, held with weight w(t) between ``pick_up`` and ``release``.

    Attributes:
        joint: the Pinocchio index (from 1) of the joint whose body carries it.
        parameters: Δθ, its 10 standard inertial parameters in that joint's frame at full mass
            ([m, mc, I] in Pinocchio's order) [kg, kg.m, kg.m^2].
        pick_up: t1, when the blend-in starts, shape (1,) [s].
        release: t2 > t1, when the blend-out starts, shape (1,) [s]; None: never released.
        transition: T, the length of each blend, shape (1,) [s] (> 0).
        frame: the frame it was placed at (for messages and run files).
    """

    joint: int
    parameters: np.ndarray
    pick_up: np.ndarray
    release: np.ndarray | None = None
    transition: np.ndarray = field(default_factory=lambda: np.array([DEFAULT_TRANSITION]))
    frame: str = ""

    def __post_init__(self) -> None:
        self.parameters = np.asarray(self.parameters, dtype=float).reshape(10)
        self.pick_up, self.transition = _time(self.pick_up, "pick_up"), _time(self.transition, "transition")
        if self.transition[0] <= 0.0:
            raise ConfigError(f"expected a duration > 0 [s], got {quoted(float(self.transition[0]))}",
                              key="payload.transition")
        if self.release is not None:
            self.release = _time(self.release, "release")
            if not self.release[0] > self.pick_up[0]:
                raise ConfigError(f"the payload is released at {float(self.release[0]):g} s, not after its pick-up "
                                  f"at {float(self.pick_up[0]):g} s: expected release > pick_up",
                                  key="payload.release")

    @classmethod
    def at_frame(cls, rigid: RigidModel, frame: str, mass: float, offset: Any = (0.0, 0.0, 0.0),
                 inertia: Any = (0.0,) * 6, pick_up: float = 0.0, release: float | None = None,
                 transition: float = DEFAULT_TRANSITION) -> Payload:
        """A payload of ``mass`` [kg] centred at ``frame``'s origin plus ``offset`` (in the frame) [m], with
        ``inertia`` about its centre in the frame's axes (ixx, ixy, ixz, iyy, iyz, izz) [kg.m^2] (default: a point
        mass), held from ``pick_up`` to ``release`` [s] with blends of ``transition`` [s].

        Raises:
            ConfigError: an unknown frame (the frames listed), a mass not > 0, a non-physical inertia, release
                not after pick-up, a transition not > 0 (each naming its key ``payload.<name>``).
        """
        joint, body = payload_body(rigid, frame, mass, offset, inertia, key="payload")
        return cls(joint, body.toDynamicParameters(), np.array([pick_up], dtype=float),
                   None if release is None else np.array([release], dtype=float),
                   np.array([transition], dtype=float), frame)

    @property
    def mass(self) -> float:
        """m [kg]."""
        return float(self.parameters[0])

    def weight(self, t: Any, ops: Any = None) -> Any:
        """w(t) in [0, 1]: how much of the payload the arm holds at t [s]; numbers, or in the namespace ``ops``."""
        const = (lambda v: v) if ops is None else ops.const
        T = const(self.transition)
        w = smooth_rise((t - const(self.pick_up)) / T, ops)
        if self.release is not None:
            w = w - smooth_rise((t - const(self.release)) / T, ops)
        return w if ops is not None else float(np.asarray(w).reshape(-1)[0])

    def loaded(self, rigid: RigidModel) -> RigidModel:
        """The arm holding the whole payload (w = 1): its carrying body's inertia plus the payload's."""
        model = rigid.model.copy()
        body = model.inertias[self.joint].toDynamicParameters() + self.parameters  # θ_j + Δθ (Δθ = 0 is no payload)
        model.inertias[self.joint] = pin.Inertia.FromDynamicParameters(body)
        return dataclasses.replace(rigid, model=model)


def _time(value: Any, name: str) -> np.ndarray:
    """A time [s] as a finite array of shape (1,) (an input of the compiled loop, not a baked constant)."""
    arr = np.asarray(value, dtype=float).reshape(-1)
    if arr.shape != (1,) or not np.isfinite(arr[0]):
        raise ConfigError(f"expected one finite time [s], got {quoted(value)}", key=f"payload.{name}")
    return arr


@dataclass
class PayloadPlant(FlexibleJointPlant):
    """The flexible-joint arm of eqs. (1)-(2) whose links hold ``payload`` with weight w(t) (module docstring).

    ``rigid`` is the arm without the payload (the controller's, unless ``mismatch`` changes it too).
    """

    payload: Payload | None = None

    #: The numbers that are inputs of a compiled loop: K, J and the payload's Δθ and times.
    __parameters__ = ("stiffness", "motor_inertia", "payload")
    #: The working copy of the model (its carrying body rewritten at each w) is a cache, not a number of the loop.
    graph_ignored = ("_blended",)

    def __post_init__(self) -> None:
        super().__post_init__()
        if not isinstance(self.payload, Payload):
            raise ConfigError(f"PayloadPlant: payload must be a Payload, got {type(self.payload).__name__}")
        model = self.rigid.model.copy()
        self._blended = (model, model.createData(), self.rigid.model.inertias[self.payload.joint].toDynamicParameters())

    def link_dynamics(self, t: Any, ops: Any = None, dynamics: Any = None) -> Any:
        """q̈ of the links holding w(t) of the payload: numbers (``dynamics`` None) or the symbolic model's."""
        assert self.payload is not None
        w = self.payload.weight(t, ops)
        if dynamics is None:
            return _NumericBlend(self, w)
        return _SymbolicBlend(dynamics, self.payload, w, ops)

    def loaded(self) -> RigidModel:
        """The arm holding the whole payload (w = 1)."""
        assert self.payload is not None
        return self.payload.loaded(self.rigid)


def holding(plant: FlexibleJointPlant, payload: Payload) -> PayloadPlant:
    """``plant`` (its arm, K, J and friction) holding ``payload`` with weight w(t)."""
    return PayloadPlant(**{f.name: getattr(plant, f.name) for f in dataclasses.fields(FlexibleJointPlant)},
                        payload=payload)


@dataclass(frozen=True)
class _NumericBlend:
    """``forward_dynamics`` of the arm holding w of the payload, on numbers (Pinocchio's ABA)."""

    plant: PayloadPlant
    w: float

    def forward_dynamics(self, q: np.ndarray, dq: np.ndarray, tau: np.ndarray) -> np.ndarray:
        if self.w == 0.0:  # not held: the arm itself, bit for bit
            return self.plant.rigid.forward_dynamics(q, dq, tau)
        payload = self.plant.payload
        assert payload is not None
        model, data, body = self.plant._blended
        model.inertias[payload.joint] = pin.Inertia.FromDynamicParameters(body + self.w * payload.parameters)
        return pin.aba(model, data, q, dq, tau).copy()


@dataclass(frozen=True)
class _SymbolicBlend:
    """``forward_dynamics`` of the symbolic model with the carrying body's θ_j + w Δθ (CasADi)."""

    symbolic: Any
    payload: Payload
    w: Any
    ops: Any

    def forward_dynamics(self, q: Any, dq: Any, tau: Any) -> Any:
        import casadi as ca

        theta = ca.DM(self.symbolic.theta)  # the model's own, part of the loop's key through its model
        j = 10 * (self.payload.joint - 1)
        body = theta[j : j + 10] + self.w * self.ops.const(self.payload.parameters)
        return self.symbolic.forward_dynamics(q, dq, tau, ca.vertcat(theta[:j], body, theta[j + 10 :]))
