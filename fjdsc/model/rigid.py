"""The rigid-body model of an arm: D(q), C(q, q̇), G(q) and the regressor Y, from Pinocchio.

.. math::  D(q) a + C(q, \\dot q) v + G(q) = Y(q, \\dot q, v, a)\\,\\theta      \\qquad (5)

with θ the standard inertial parameters of every body,
``[m, mcx, mcy, mcz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]`` about its joint frame
(Pinocchio's order: Iyy before Ixz).
"""

from __future__ import annotations

import ctypes
import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import pinocchio as pin

from fjdsc.errors import RobotModelError, ViewerError, quoted
from fjdsc.model.spec import RobotSpec
from fjdsc.model.urdf_check import CheckedURDF, check_urdf

__all__ = ["BODY_PARAMETER_NAMES", "RigidModel", "RobotSpec", "load_robot"]

#: Names of the ten standard parameters of one body, in Pinocchio's order.
BODY_PARAMETER_NAMES = ("m", "mx", "my", "mz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz")

#: Units of a joint's coordinate and of its effort, by joint kind.
JOINT_UNITS = {"revolute": ("rad", "N.m"), "prismatic": ("m", "N")}

#: Smallest eigenvalue of D(q), relative to its largest, of an arm whose joints all move inertia.
_SINGULAR_RTOL = 1e-12


#: A position range this wide [rad or m] is no range (Pinocchio's stand-in for a joint stated without limits).
NO_RANGE = 1e3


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

    def velocity_limits(self) -> np.ndarray:
        """The URDF's velocity limit per joint [rad/s or m/s] (``<limit velocity>``, Pinocchio's ``velocityLimit``
        of the actuated joints: locked joints are gone from ``model``); NaN where the URDF states none (0 or inf)."""
        limits = np.array(self.model.velocityLimit, dtype=float)
        return np.where((limits > 0) & np.isfinite(limits), limits, np.nan)

    def position_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper position limits per joint [rad or m]."""
        return np.array(self.model.lowerPositionLimit), np.array(self.model.upperPositionLimit)

    def stated_position_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """``position_limits`` where the URDF states a range, NaN elsewhere: a joint without limits has Pinocchio's
        [0, 0] or a range of ``NO_RANGE`` or more (a NaN limit compares False: nothing is ever outside it)."""
        lower, upper = self.position_limits()
        bounded = (upper > lower) & (upper - lower < NO_RANGE)
        return np.where(bounded, lower, np.nan), np.where(bounded, upper, np.nan)

    def joint_kinds(self) -> tuple[str, ...]:
        """``'revolute'`` or ``'prismatic'`` per joint, in coordinate order."""
        return tuple("prismatic" if "Prismatic" in j.shortname() or j.shortname().startswith("JointModelP")
                     else "revolute" for j in self.model.joints[1:])

    def joint_units(self) -> tuple[tuple[str, str], ...]:
        """(coordinate unit, effort unit) per joint: ``('rad', 'N.m')`` or ``('m', 'N')``."""
        return tuple(JOINT_UNITS[kind] for kind in self.joint_kinds())

    def excitation_ranges(self) -> tuple[np.ndarray, np.ndarray]:
        """Ranges [rad or m] sampled to identify the model, whatever the URDF's limits say.

        Revolute joints: the whole circle [−π, π], so that a joint without limits
        (Pinocchio's [0, 0]) or with narrow ones is excited like any other. Prismatic
        joints: the stated range widened to at least ±L, L the arm's size (the sum of
        its joint offsets, at least 0.1 m), so that the regressor's columns are of
        comparable size; the rank (a property of an open set of states) does not
        depend on the width.
        """
        lower, upper = self.position_limits()
        size = max(0.1, float(sum(np.linalg.norm(p.translation) for p in self.model.jointPlacements[1:])))
        prismatic = np.array([k == "prismatic" for k in self.joint_kinds()])
        lo = np.where(prismatic, np.minimum(np.where(np.abs(lower) < 1e3, lower, 0.0), -size), -np.pi)
        hi = np.where(prismatic, np.maximum(np.where(np.abs(upper) < 1e3, upper, 0.0), size), np.pi)
        return lo, hi

    # -- dynamics ------------------------------------------------------------
    def inertia(self, q: np.ndarray) -> np.ndarray:
        """D(q), the joint-space inertia matrix [kg.m^2], symmetric."""
        D = np.reshape(pin.crba(self.model, self.data, q), (self.n, self.n))
        return np.triu(D) + np.triu(D, 1).T

    def coriolis(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """C(q, q̇), the Christoffel-consistent Coriolis matrix (D' − 2C skew-symmetric)."""
        return np.reshape(pin.computeCoriolisMatrix(self.model, self.data, q, dq), (self.n, self.n)).copy()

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
        return np.reshape(with_gravity - without, (self.n, 10 * self.n))  # Pinocchio gives 1-D for n = 1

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
        """The visual geometry of the URDF, reduced like the model (meshes resolved).

        Raises:
            ViewerError: a mesh file that cannot be loaded (corrupt, empty, unknown format).
        """
        dirs = [str(p) for p in self.urdf.package_dirs]
        try:
            with native_output_silenced():
                geom = pin.buildGeomFromUrdfString(self._full_model, self.urdf.xml, pin.GeometryType.VISUAL,
                                                   package_dirs=dirs)
        except Exception as e:  # coal's mesh loader: a corrupt or empty mesh file
            reason = str(e).split("message:", 1)[-1]
            raise ViewerError(f"{self.urdf.path}: a visual mesh cannot be loaded: "
                              f"{' '.join(reason.split())[:200]}") from e
        if self._locked_ids:
            _, geom = pin.buildReducedModel(self._full_model, geom, self._locked_ids, self._q_lock)
        return geom


@contextmanager
def native_output_silenced() -> Iterator[None]:
    """Send file descriptors 1 and 2 to /dev/null while Pinocchio's C++ parser runs.

    Pinocchio prints its own lines (at C++ level, below Python's ``sys.stdout``)
    before raising; fjdsc's one-line error says what they would. The descriptors
    are restored in every case, and both C and Python buffers are flushed first so
    that nothing written before or during the call comes out after it.
    """
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (AttributeError, OSError, ValueError):
            pass
    try:
        saved = (os.dup(1), os.dup(2))
    except OSError:  # no descriptors 1 and 2 to silence
        yield
        return
    try:
        libc_flush = ctypes.CDLL(None).fflush
    except (OSError, AttributeError, TypeError):  # no C library to flush (not a POSIX system)
        libc_flush = None
    try:
        null = os.open(os.devnull, os.O_WRONLY)
        try:
            os.dup2(null, 1)
            os.dup2(null, 2)
        finally:
            os.close(null)
        yield
    finally:
        if libc_flush is not None:
            libc_flush(None)
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        os.close(saved[0])
        os.close(saved[1])


def _check_moves_inertia(rigid: RigidModel, samples: int = 4, seed: int = 0) -> None:
    """Refuse an arm whose D(q) is singular: a joint that moves no mass or inertia.

    Raises:
        RobotModelError: naming the joint whose subtree has no mass or inertia acting
            through it (or the joints that move the same inertia).
    """
    rng = np.random.default_rng(seed)
    lower, upper = rigid.excitation_ranges()
    path = rigid.urdf.path
    for _ in range(samples):
        q = rng.uniform(lower, upper)
        D = rigid.inertia(q)
        if not np.all(np.isfinite(D)):
            raise RobotModelError(f"{path}: D(q) is not finite at q = {np.round(q, 3).tolist()}", path=str(path))
        eigenvalues, vectors = np.linalg.eigh(D)
        if eigenvalues[0] < -_SINGULAR_RTOL * abs(eigenvalues[-1]):
            raise RobotModelError(
                f"{path}: D(q) is not positive definite at q = {np.round(q, 3).tolist()} (eigenvalue "
                f"{eigenvalues[0]:.3g}): a link's inertia is not physical (the warning before this names it); "
                "balance it with robot.balance_inertia: true (fjdsc params --balance-inertia)", path=str(path))
        scale = max(float(np.max(np.abs(np.diag(D)))), 1e-300)
        for i in np.flatnonzero(np.diag(D) <= _SINGULAR_RTOL * scale):
            name = rigid.joint_names[i]
            raise RobotModelError(
                f"{path}: joint {quoted(name)} moves no mass or inertia (its child link and everything beyond it "
                "have none about its axis), so D(q) is singular: lock it (robot.locked_joints in a config, --lock "
                "for fjdsc params) or give that link an <inertial>", path=str(path), joint=name)
        if eigenvalues[0] <= _SINGULAR_RTOL * eigenvalues[-1]:
            involved = [rigid.joint_names[i] for i in np.flatnonzero(np.abs(vectors[:, 0]) > 0.1)]
            raise RobotModelError(
                f"{path}: joints {', '.join(quoted(j) for j in involved)} move the same inertia, so D(q) is "
                "singular: give the links between them an <inertial> or make one of them fixed",
                path=str(path), joint=involved[0])


def load_robot(spec: RobotSpec) -> RigidModel:
    """Build the rigid model of an arm from a URDF path or a robot name.

    Pinocchio's own printing is silenced (:func:`native_output_silenced`); the model
    is refused when D(q) is singular at random postures (:func:`_check_moves_inertia`).

    Raises:
        RobotModelError: the URDF fails its checks, a locked joint does not exist, a joint
            moves no inertia, or the model has a joint with more than one coordinate.
    """
    path = spec.urdf_path()
    checked = check_urdf(path, spec.package_dirs(), spec.locked_joints, spec.balance_inertia)
    try:
        with native_output_silenced():
            full = pin.buildModelFromXML(checked.xml)
    except Exception as e:  # Pinocchio's C++ exceptions arrive as several Python types
        raise RobotModelError(f"{path}: Pinocchio could not build the model: {' '.join(str(e).split())}",
                              path=str(path)) from e

    unknown = [name for name in spec.locked_joints if not full.existJointName(name)]
    if unknown:
        raise RobotModelError(f"locked joint(s) {', '.join(map(repr, unknown))} not movable joints of {path}; "
                              f"movable joints: {', '.join(full.names[1:])}",
                              path=str(path), joint=unknown[0], key="locked_joints")
    locked_ids = [full.getJointId(name) for name in spec.locked_joints]
    q_lock = pin.neutral(full)
    for name, value in zip(spec.locked_joints, spec.locked_positions):
        q_lock[full.joints[full.getJointId(name)].idx_q] = value
    model = pin.buildReducedModel(full, locked_ids, q_lock) if locked_ids else full.copy()
    if model.nv == 0:
        raise RobotModelError(f"{path}: no actuated joint is left after locking {list(spec.locked_joints)}",
                              path=str(path), key="locked_joints")
    if model.nq != model.nv or model.njoints - 1 != model.nv:
        raise RobotModelError(f"{path}: every joint must have one coordinate (nq={model.nq}, nv={model.nv})",
                              path=str(path))
    model.armature[:] = 0.0  # motor inertia is J of the flexible-joint plant, never armature
    model.gravity.linear = np.asarray(spec.gravity, dtype=float)
    rigid = RigidModel(
        spec=spec,
        urdf=checked,
        model=model,
        joint_names=tuple(model.names[1:]),
        _full_model=full,
        _locked_ids=locked_ids,
        _q_lock=q_lock,
    )
    _check_moves_inertia(rigid)
    return rigid
