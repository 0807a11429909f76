"""The rigid-body model of an arm: D(q), C(q, q̇), G(q) and the regressor Y, from Pinocchio.

.. math::  D(q) a + C(q, \\dot q) v + G(q) = Y(q, \\dot q, v, a)\\,\\theta      \\qquad (5)

with θ the standard inertial parameters of every body,
``[m, mcx, mcy, mcz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]`` about its joint frame
(Pinocchio's order: Iyy before Ixz).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..errors import RobotModelError
from ..resources import example_robot_data_share, example_robot_urdf, urdf_dir
from .urdf_check import CheckedURDF, check_urdf

#: Names of the ten standard parameters of one body, in Pinocchio's order.
BODY_PARAMETER_NAMES = ("m", "mx", "my", "mz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz")


@dataclass(frozen=True)
class RobotSpec:
    """Which arm to load.

    Attributes:
        urdf: a URDF path, or None when ``name`` is given.
        name: an example-robot-data robot name (``ur5``, ``panda``) or a bundled URDF stem
            (``two_link_fj``), or None when ``urdf`` is given.
        locked_joints: joints held fixed (grippers), removed from the model.
        locked_positions: position [rad or m] at which each locked joint is held (default 0).
        gravity: gravity vector in the base frame [m/s^2].
    """

    urdf: str | None = None
    name: str | None = None
    locked_joints: tuple[str, ...] = ()
    locked_positions: tuple[float, ...] = ()
    gravity: tuple[float, float, float] = (0.0, 0.0, -9.81)

    def __post_init__(self) -> None:
        if (self.urdf is None) == (self.name is None):
            raise RobotModelError("a robot needs exactly one of 'urdf' (a path) or 'name' (a robot name)")
        if len(self.gravity) != 3:
            raise RobotModelError(f"gravity must have 3 entries [m/s^2], got {len(self.gravity)}")
        if self.locked_positions and len(self.locked_positions) != len(self.locked_joints):
            raise RobotModelError(
                f"locked_positions has {len(self.locked_positions)} entries, "
                f"expected one per locked joint ({len(self.locked_joints)})"
            )

    @classmethod
    def from_argument(
        cls, target: str, locked_joints=None, gravity=None
    ) -> "RobotSpec":
        """A spec from a command-line argument: a URDF path (``*.urdf`` or an existing file) or a robot name.

        Args:
            target: the path or name.
            locked_joints: joints to lock, or None.
            gravity: gravity [m/s^2], or None for (0, 0, −9.81).
        """
        is_path = target.endswith(".urdf") or Path(target).is_file()
        return cls(
            urdf=target if is_path else None,
            name=None if is_path else target,
            locked_joints=tuple(locked_joints or ()),
            gravity=tuple(float(g) for g in gravity) if gravity else (0.0, 0.0, -9.81),
        )

    def urdf_path(self) -> Path:
        """The URDF file this spec names."""
        if self.urdf is not None:
            return Path(self.urdf)
        bundled = urdf_dir() / f"{self.name}.urdf"
        if bundled.is_file():
            return bundled
        return example_robot_urdf(self.name)

    def package_dirs(self) -> tuple[Path, ...]:
        """Folders searched for ``package://`` mesh URIs: the URDF's own ancestors and example-robot-data."""
        path = self.urdf_path().resolve()
        dirs = [p for p in path.parents][:4]
        dirs.append(example_robot_data_share())
        dirs.append(example_robot_data_share() / "example-robot-data" / "robots")
        return tuple(dirs)


@dataclass
class RigidModel:
    """A fixed-base arm with one coordinate per joint, built from a checked URDF.

    Attributes:
        spec: what was loaded.
        urdf: the checked URDF.
        model: the Pinocchio model (locked joints removed, armature zero, gravity from ``spec``).
        joint_names: actuated joint names, in coordinate order.
    """

    spec: RobotSpec
    urdf: CheckedURDF
    model: pin.Model
    joint_names: tuple[str, ...]
    _full_model: pin.Model = field(repr=False)
    _locked_ids: list[int] = field(repr=False)
    _q_lock: np.ndarray = field(repr=False)

    def __post_init__(self) -> None:
        self.data = self.model.createData()
        self._model_no_gravity = self.model.copy()
        self._model_no_gravity.gravity.linear = np.zeros(3)
        self._data_no_gravity = self._model_no_gravity.createData()

    # -- sizes and metadata -------------------------------------------------
    @property
    def n(self) -> int:
        """Number of joints (degrees of freedom)."""
        return self.model.nv

    @property
    def n_standard_parameters(self) -> int:
        """Number of standard inertial parameters, 10 per body."""
        return 10 * self.n

    def standard_parameter_names(self) -> list[str]:
        """Names such as ``mx1``, ``Izz2``: parameter, then the joint index from 1."""
        return [f"{p}{i + 1}" for i in range(self.n) for p in BODY_PARAMETER_NAMES]

    def standard_parameters(self) -> np.ndarray:
        """θ: the stacked ``toDynamicParameters()`` of every body, about its joint frame."""
        return np.concatenate([self.model.inertias[i].toDynamicParameters() for i in range(1, self.model.njoints)])

    def effort_limits(self) -> np.ndarray:
        """The URDF's effort limit per joint [N.m or N]; NaN where the URDF states none (0)."""
        limits = np.array(self.model.effortLimit, dtype=float)
        return np.where(limits > 0, limits, np.nan)

    def position_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper position limits per joint [rad or m]."""
        return np.array(self.model.lowerPositionLimit), np.array(self.model.upperPositionLimit)

    # -- dynamics ------------------------------------------------------------
    def inertia(self, q: np.ndarray) -> np.ndarray:
        """D(q), the joint-space inertia matrix [kg.m^2], symmetric."""
        D = pin.crba(self.model, self.data, q)
        return np.triu(D) + np.triu(D, 1).T

    def coriolis(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """C(q, q̇), the Christoffel-consistent Coriolis matrix (D' − 2C skew-symmetric)."""
        return pin.computeCoriolisMatrix(self.model, self.data, q, dq).copy()

    def gravity(self, q: np.ndarray) -> np.ndarray:
        """G(q), the generalised gravity torque [N.m]."""
        return pin.computeGeneralizedGravity(self.model, self.data, q).copy()

    def forward_dynamics(self, q: np.ndarray, dq: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """q̈ = D⁻¹ (τ − C q̇ − G), by the articulated-body algorithm."""
        return pin.aba(self.model, self.data, q, dq, tau).copy()

    def inverse_dynamics(self, q: np.ndarray, dq: np.ndarray, ddq: np.ndarray) -> np.ndarray:
        """τ = D q̈ + C q̇ + G, by the recursive Newton-Euler algorithm."""
        return pin.rnea(self.model, self.data, q, dq, ddq).copy()

    def regressor(self, q: np.ndarray, dq: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """Y(q, q̇, v, a) of eq. (5) over the standard parameters, shape (n, 10 n).

        Pinocchio's regressor gives ``rnea(q, x, a) = D a + h(x) + G`` with
        ``h(x) = C(q, x) x``; C(q, x) y is symmetric bilinear, so polarisation gives
        ``C(q, q̇) v = h((q̇+v)/2) − h((q̇−v)/2)``, and with a gravity-free copy of
        the model for the second call, two regressor calls give D a + C v + G.
        """
        x_minus = 0.5 * (dq - v)
        return self.regressor_halves(q, dq - x_minus, x_minus, a)

    def regressor_halves(self, q: np.ndarray, x_plus: np.ndarray, x_minus: np.ndarray, a: np.ndarray) -> np.ndarray:
        """Y(q, q̇, v, a) from the half-sum ``x_plus = (q̇+v)/2`` and half-difference ``x_minus = (q̇−v)/2``.

        ``regressor`` with its two velocity arguments already formed, for callers that have
        them (the DSC gets both from one matrix product):
        ``Y = Y_g(q, x_plus, a) − Y_0(q, x_minus, 0)``, Y_0 without gravity.
        """
        with_gravity = pin.computeJointTorqueRegressor(self.model, self.data, q, x_plus, a)
        without = pin.computeJointTorqueRegressor(
            self._model_no_gravity, self._data_no_gravity, q, x_minus, self._regressor_zero
        )
        return with_gravity - without

    @cached_property
    def _regressor_zero(self) -> np.ndarray:
        return np.zeros(self.model.nv)

    def kinetic_energy(self, q: np.ndarray, dq: np.ndarray) -> float:
        """½ q̇ᵀ D(q) q̇ [J]."""
        return float(pin.computeKineticEnergy(self.model, self.data, q, dq))

    def potential_energy(self, q: np.ndarray) -> float:
        """Gravitational potential energy [J] (zero reference at the base)."""
        return float(pin.computePotentialEnergy(self.model, self.data, q))

    # -- geometry for viewers --------------------------------------------------
    def visual_model(self) -> pin.GeometryModel:
        """The visual geometry of the URDF, reduced like the model (meshes resolved)."""
        dirs = [str(p) for p in self.urdf.package_dirs]
        geom = pin.buildGeomFromUrdfString(self._full_model, self.urdf.xml, pin.GeometryType.VISUAL, package_dirs=dirs)
        if self._locked_ids:
            _, geom = pin.buildReducedModel(self._full_model, geom, self._locked_ids, self._q_lock)
        return geom


def load_robot(spec: RobotSpec) -> RigidModel:
    """Build the rigid model of an arm from a URDF path or a robot name.

    Raises:
        RobotModelError: the URDF fails its checks, a locked joint does not exist, or the
            model has a joint with more than one coordinate.
    """
    path = spec.urdf_path()
    checked = check_urdf(path, spec.package_dirs(), spec.locked_joints)
    try:
        full = pin.buildModelFromXML(checked.xml)
    except (RuntimeError, ValueError) as e:
        raise RobotModelError(f"{path}: Pinocchio could not build the model: {e}") from e

    locked_ids = []
    for name in spec.locked_joints:
        if not full.existJointName(name):
            movable = ", ".join(full.names[1:])
            raise RobotModelError(f"{path}: locked joint '{name}' does not exist; movable joints: {movable}")
        locked_ids.append(full.getJointId(name))
    q_lock = pin.neutral(full)
    for name, value in zip(spec.locked_joints, spec.locked_positions):
        q_lock[full.joints[full.getJointId(name)].idx_q] = value
    model = pin.buildReducedModel(full, locked_ids, q_lock) if locked_ids else full.copy()
    if model.nv == 0:
        raise RobotModelError(f"{path}: no actuated joint is left after locking {list(spec.locked_joints)}")
    if model.nq != model.nv or model.njoints - 1 != model.nv:
        raise RobotModelError(f"{path}: every joint must have one coordinate (nq={model.nq}, nv={model.nv})")
    model.armature[:] = 0.0  # motor inertia is J of the flexible-joint plant, never armature
    model.gravity.linear = np.asarray(spec.gravity, dtype=float)
    return RigidModel(
        spec=spec,
        urdf=checked,
        model=model,
        joint_names=tuple(model.names[1:]),
        _full_model=full,
        _locked_ids=locked_ids,
        _q_lock=q_lock,
    )
