"""Gaussian radial basis functions S(Z) for the NN baseline, written once for numpy and CasADi SX.

.. math::
    s_j(Z) = \\exp\\Big(-\\sum_k \\frac{(Z_k - c_{jk})^2}{b_k^2}\\Big), \\qquad j = 1..l

with centres c_j (rows of an (l, m) array) and one width b_k per input. The sum is
expanded as Σ w Z² − 2 (c w) Z + Σ w c² (w = 1/b²), so it is a product with constant
matrices: the same lines serve numpy vectors and SX columns (``ArrayOps``).
``ideal_motion`` gives the extremes of the ideal motion q = q_d that size the default ranges.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from fjdsc.controllers.ops import NUMPY, Array, ArrayOps

#: The smallest range of an input signal (its unit) when the ideal motion leaves it still.
RANGE_FLOOR = 1e-3


def exp_of(ops: ArrayOps):
    """The exponential of the namespace ``ops`` (numpy's, or CasADi's for SX)."""
    if ops is NUMPY:
        return np.exp
    import casadi as ca

    return ca.exp


class GaussianBasis(NamedTuple):
    """l Gaussians over m inputs.

    Attributes:
        centres: c, shape (l, m), in the units of each input.
        widths: b, shape (m,), in the units of each input.
    """

    centres: np.ndarray
    widths: np.ndarray

    @property
    def size(self) -> int:
        """l, the number of nodes."""
        return self.centres.shape[0]

    def __call__(self, ops: ArrayOps, z: Array) -> Array:
        """S(z), length l, for an input z of length m (numpy vector or SX column)."""
        w = 1.0 / self.widths**2
        c = self.centres
        ones = np.ones((1, c.shape[1]))
        d = ops.const(ones) @ (z * z * ops.const(w)) - ops.const(2.0 * c * w) @ z + ops.const((c * c) @ w)
        return exp_of(ops)(-d)


def diagonal_centres(nodes: int, ranges: np.ndarray) -> np.ndarray:
    """``nodes`` centres on the diagonal of the input box: c_j = ξ_j × range_k, ξ_j evenly spaced in [−1, 1]."""
    xi = np.linspace(-1.0, 1.0, nodes) if nodes > 1 else np.zeros(1)
    return xi[:, None] * np.asarray(ranges, dtype=float)[None, :]


def grid_centres(nodes_per_input: int, ranges: np.ndarray) -> np.ndarray:
    """A full grid, ``nodes_per_input`` values per input evenly spaced in [−range_k, range_k]; shape (nodes^m, m)."""
    xi = np.linspace(-1.0, 1.0, nodes_per_input) if nodes_per_input > 1 else np.zeros(1)
    axes = [xi * r for r in np.asarray(ranges, dtype=float)]
    mesh = np.meshgrid(*axes, indexing="ij")
    return np.stack([m.ravel() for m in mesh], axis=1)


class IdealMotion(NamedTuple):
    """Extremes of the ideal motion q = q_d over one period of the slowest joint."""

    link_ranges: np.ndarray  # max |q_d|, |q̇_d|, |q̇_d|, |q̈_d| over the joints
    torque: np.ndarray  # max |τ_i| per joint, τ = D q̈_d + C q̇_d + G [N.m]
    ddq: float  # max |q̈_d| [rad/s^2]

    def motor_ranges(self, stiffness) -> np.ndarray:
        """max |τ_i / K_i| [rad] and max |q̈_d| [rad/s^2] (α̇2 ≈ q̈_m ≈ q̈_d), each at least RANGE_FLOOR."""
        return np.maximum([float(np.max(self.torque / np.asarray(stiffness, dtype=float))), self.ddq], RANGE_FLOOR)


def ideal_motion(rigid, reference, samples: int = 200) -> IdealMotion:
    """The extremes of q = q_d (``reference`` over its ``horizon``) on the rigid arm, whence the default ranges."""
    qs, dqs, ddqs = reference.on_grid(np.linspace(0.0, reference.horizon(), samples))
    tau = np.array([rigid.inverse_dynamics(q, dq, ddq) for q, dq, ddq in zip(qs, dqs, ddqs)])
    peaks = np.max(np.abs(tau), axis=0)
    dq_max = float(np.max(np.abs(dqs)))
    ranges = np.maximum([float(np.max(np.abs(qs))), dq_max, dq_max, float(np.max(np.abs(ddqs)))], RANGE_FLOOR)
    return IdealMotion(ranges, peaks, float(np.max(np.abs(ddqs))))
