"""The rigid dynamics as a CasADi SX graph, generated from the loaded Pinocchio model.

The recursive Newton-Euler algorithm is transcribed from ``pin.Model`` itself:
``parents``, ``jointPlacements``, each joint's type and axis (revolute or
prismatic, any axis; a URDF's continuous joints are revolute after fjdsc's
check), and the bodies' inertias, which enter as the 10 n standard parameters

    θ = [m, mcx, mcy, mcz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz] per body, about its joint frame

(Pinocchio's ``toDynamicParameters`` order). RNEA is linear in θ, so the
regressor Y = ∂τ/∂θ is its exact Jacobian; the base regressor is Pinocchio-side
``BaseParameters``' column selection of it. Pinocchio stays the source of truth:
``tests/model/test_symbolic.py`` compares every function with ``pin.rnea``,
``computeJointTorqueRegressor`` and ``pin.aba``. (``pinocchio.casadi`` would give
the same graph, but the PyPI ``pin`` wheel does not ship it.)

Spatial vectors are pairs of 3-vectors in the joint frame, linear part first
(Pinocchio's convention): a motion (v, ω), a force (f, n).
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np
import pinocchio as pin

from fjdsc.errors import RobotModelError

_AXES = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0), "Z": (0.0, 0.0, 1.0)}


def _joint_kind(joint) -> tuple[str, np.ndarray]:
    """('revolute' | 'prismatic', unit axis in the joint frame) of a one-coordinate Pinocchio joint."""
    name = joint.shortname()
    for kind, prefix in (("revolute", "JointModelR"), ("prismatic", "JointModelP")):
        if name in (prefix + "X", prefix + "Y", prefix + "Z"):
            return kind, np.array(_AXES[name[-1]])
        if name in ("JointModelRevoluteUnaligned", "JointModelPrismaticUnaligned") and name.startswith(prefix):
            axis = np.asarray(joint.extract().axis, dtype=float)
            return kind, axis / np.linalg.norm(axis)
    raise RobotModelError(f"joint type {name} has no symbolic form (revolute or prismatic joints only)")


def _skew(k: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])


def _body_inertia(pi: ca.SX) -> tuple[ca.SX, ca.SX, ca.SX]:
    """(m, h = m c, I_o) of one body from its 10 standard parameters (inertia about the joint frame)."""
    m, h = pi[0], pi[1:4]
    Ixx, Ixy, Iyy, Ixz, Iyz, Izz = (pi[k] for k in range(4, 10))
    I_o = ca.vertcat(ca.horzcat(Ixx, Ixy, Ixz), ca.horzcat(Ixy, Iyy, Iyz), ca.horzcat(Ixz, Iyz, Izz))
    return m, h, I_o


class SymbolicRigidModel:
    """RNEA, regressor and forward dynamics of a Pinocchio model as CasADi SX expressions.

    Every method takes SX (or DM) column vectors of length n and returns SX.

    Args:
        model: a fixed-base Pinocchio model with one coordinate per joint.

    Raises:
        RobotModelError: a joint that is neither revolute nor prismatic.
    """

    def __init__(self, model: pin.Model) -> None:
        self.n = model.nv
        self.parents = [int(p) for p in model.parents]
        self.joints = [_joint_kind(j) for j in model.joints[1:]]
        self.placements = [(np.array(M.rotation), np.array(M.translation)) for M in model.jointPlacements]
        self.gravity = np.array(model.gravity.linear, dtype=float)
        self.theta = np.concatenate([model.inertias[i].toDynamicParameters() for i in range(1, model.njoints)])

    # -- the recursion -----------------------------------------------------------
    def _joint_transform(self, i: int, qi):
        """(R, p) of joint i's frame in its parent's frame at coordinate qi."""
        kind, k = self.joints[i - 1]
        R0, p0 = self.placements[i]
        if kind == "revolute":  # Rodrigues: R_j = I + sin q [k]x + (1 − cos q) [k]x²
            K = _skew(k)
            return ca.DM(R0) @ (ca.DM(np.eye(3)) + ca.sin(qi) * ca.DM(K) + (1 - ca.cos(qi)) * ca.DM(K @ K)), ca.DM(p0)
        return ca.DM(R0), ca.DM(p0) + ca.DM(R0 @ k) * qi

    def rnea(self, q, dq, ddq, theta=None, gravity: bool = True) -> ca.SX:
        """τ = D(q) q̈ + C(q, q̇) q̇ + G(q) [N.m or N] for standard parameters θ (default: the model's)."""
        n = self.n
        theta = ca.DM(self.theta) if theta is None else theta
        g = self.gravity if gravity else np.zeros(3)
        zero = ca.DM.zeros(3, 1)
        v, w, a, al = [zero] * (n + 1), [zero] * (n + 1), [ca.DM(-g)] + [zero] * n, [zero] * (n + 1)
        X: list[Any] = [None] * (n + 1)
        f, nn = [zero] * (n + 1), [zero] * (n + 1)
        for i in range(1, n + 1):  # forward pass: velocities and accelerations in each joint frame
            par, (kind, k) = self.parents[i], self.joints[i - 1]
            R, p = self._joint_transform(i, q[i - 1])
            X[i] = (R, p)
            s_lin, s_ang = (ca.DM(k), zero) if kind == "prismatic" else (zero, ca.DM(k))
            w_i = R.T @ w[par] + s_ang * dq[i - 1]
            v_i = R.T @ (v[par] - ca.cross(p, w[par])) + s_lin * dq[i - 1]
            vj_lin, vj_ang = s_lin * dq[i - 1], s_ang * dq[i - 1]
            al[i] = R.T @ al[par] + s_ang * ddq[i - 1] + ca.cross(w_i, vj_ang)
            a[i] = (R.T @ (a[par] - ca.cross(p, al[par])) + s_lin * ddq[i - 1]
                    + ca.cross(w_i, vj_lin) + ca.cross(v_i, vj_ang))
            v[i], w[i] = v_i, w_i
            m, h, I_o = _body_inertia(theta[10 * (i - 1) : 10 * i])
            p_lin = m * v_i - ca.cross(h, w_i)  # momentum I (v, ω)
            p_ang = I_o @ w_i + ca.cross(h, v_i)
            f[i] = m * a[i] - ca.cross(h, al[i]) + ca.cross(w_i, p_lin)  # I a + (v, ω) ×* I (v, ω)
            nn[i] = I_o @ al[i] + ca.cross(h, a[i]) + ca.cross(w_i, p_ang) + ca.cross(v_i, p_lin)
        tau: list[Any] = [None] * n
        for i in range(n, 0, -1):  # backward pass: joint torques, forces carried to the parent
            kind, k = self.joints[i - 1]
            tau[i - 1] = ca.dot(ca.DM(k), f[i] if kind == "prismatic" else nn[i])
            R, p = X[i]
            par = self.parents[i]
            if par > 0:
                f_par = R @ f[i]
                f[par] = f[par] + f_par
                nn[par] = nn[par] + R @ nn[i] + ca.cross(p, f_par)
        return ca.vertcat(*tau)

    # -- what the controller and the plant use ----------------------------------------
    def regressor(self, q, dq, v, a) -> ca.SX:
        """Y(q, q̇, v, a) with Y θ = D a + C(q, q̇) v + G, shape (n, 10 n): ∂τ/∂θ of RNEA.

        C is the Christoffel-consistent Coriolis matrix, by polarisation (as ``RigidModel.regressor``):
        D a + C v + G = τ_g(q, (q̇+v)/2, a) − τ_0(q, (q̇−v)/2, 0), τ_0 without gravity.
        """
        theta = ca.SX.sym("theta", 10 * self.n)
        x_minus = 0.5 * (dq - v)
        tau = self.rnea(q, dq - x_minus, a, theta) - self.rnea(q, x_minus, ca.DM.zeros(self.n, 1), theta, gravity=False)
        return ca.jacobian(tau, theta)

    def base_regressor(self, q, dq, v, a, columns) -> ca.SX:
        """Y over the base parameters: the columns ``BaseParameters.columns`` of ``regressor``."""
        return self.regressor(q, dq, v, a)[:, [int(c) for c in columns]]

    def base_regressor_map(self, q, dq, v, a, columns) -> RegressorMap:
        """The base regressor as a linear map: ``Y @ β`` and ``Y.T @ r`` without forming Y (smaller graphs)."""
        x_minus = 0.5 * (dq - v)
        zero = ca.DM.zeros(self.n, 1)

        def tau(theta):  # Y θ = τ_g(q, (q̇+v)/2, a) − τ_0(q, (q̇−v)/2, 0), as in ``regressor``
            return self.rnea(q, dq - x_minus, a, theta) - self.rnea(q, x_minus, zero, theta, gravity=False)

        return RegressorMap(tau, 10 * self.n, [int(c) for c in columns])


    def inertia(self, q, theta=None) -> ca.SX:
        """D(q) [kg.m^2]: the Jacobian of RNEA in q̈ (exact, RNEA is linear in q̈)."""
        ddq = ca.SX.sym("ddq", self.n)
        zero = ca.DM.zeros(self.n, 1)
        return ca.jacobian(self.rnea(q, zero, ddq, theta, gravity=False), ddq)

    def forward_dynamics(self, q, dq, tau, theta=None) -> ca.SX:
        """q̈ = D(q)⁻¹ (τ − C(q, q̇) q̇ − G(q)), by a Cholesky factorisation of D (symmetric positive)."""
        bias = self.rnea(q, dq, ca.DM.zeros(self.n, 1), theta)
        return cholesky_solve(self.inertia(q, theta), tau - bias)


def cholesky_solve(A: ca.SX, b: ca.SX) -> ca.SX:
    """x with A x = b for a symmetric positive definite A, by A = L Lᵀ written out (no pivoting needed)."""
    n = A.shape[0]
    L: list[list[Any]] = [[None] * n for _ in range(n)]
    for j in range(n):
        L[j][j] = ca.sqrt(A[j, j] - sum((L[j][k] ** 2 for k in range(j)), ca.SX(0)))
        for i in range(j + 1, n):
            L[i][j] = (A[i, j] - sum((L[i][k] * L[j][k] for k in range(j)), ca.SX(0))) / L[j][j]
    y: list[Any] = [None] * n
    for i in range(n):  # L y = b
        y[i] = (b[i] - sum((L[i][k] * y[k] for k in range(i)), ca.SX(0))) / L[i][i]
    x: list[Any] = [None] * n
    for i in reversed(range(n)):  # Lᵀ x = y
        x[i] = (y[i] - sum((L[k][i] * x[k] for k in range(i + 1, n)), ca.SX(0))) / L[i][i]
    return ca.vertcat(*x)


class RegressorMap:
    """Y over the base parameters as a linear map of SX: Y @ β by RNEA with θ = β on the base columns
    (zero elsewhere), Yᵀ @ r by reverse-mode differentiation of rᵀ Y θ in θ.

    Args:
        tau: θ (length ``size``, standard parameters) -> Y θ.
        size: number of standard parameters, 10 n.
        columns: the base columns.
    """

    def __init__(self, tau, size: int, columns: list[int]) -> None:
        self._tau, self._size, self._columns = tau, size, columns

    def __matmul__(self, beta):
        theta = ca.SX.zeros(self._size, 1)
        theta[self._columns] = beta
        return self._tau(theta)

    @property
    def T(self) -> _TransposedMap:
        return _TransposedMap(self)


class _TransposedMap:
    """Yᵀ of a ``RegressorMap``: ``Y.T @ r`` = ∂(rᵀ Y θ)/∂θ on the base columns (exact: Y θ is linear in θ)."""

    def __init__(self, Y: RegressorMap) -> None:
        self._Y = Y

    def __matmul__(self, r):
        theta = ca.SX.sym("theta", self._Y._size)
        return ca.gradient(ca.dot(r, self._Y._tau(theta)), theta)[self._Y._columns]
