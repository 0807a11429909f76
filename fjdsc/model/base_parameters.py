"""Minimal (base) inertial parameters by Gautier's QR method.

The regressor stacked over random states, W, has rank r < 10 n: some
standard parameters never act, others act only in combinations. The base
set keeps r independent columns, taken left to right in the standard order
(so the paper arm gets the paper's order), and folds the dependent ones in:

.. math::  W_d = W_b K_d, \\qquad \\beta = \\theta_b + K_d \\theta_d, \\qquad Y\\theta = Y_b \\beta

β is θ1 of the paper (eq. 4); ``Y_b`` is a column selection of Y.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from threadpoolctl import threadpool_limits

from fjdsc.errors import RobotModelError
from fjdsc.model.rigid import RigidModel

#: Entries of K_d smaller than this are numerical noise and are dropped.
_COEFFICIENT_TOL = 1e-9

#: Relative size [-] under which a direction of the (column-scaled) stacked regressor counts as
#: zero. Kept directions of example-robot-data's arms are above 0.4, dropped ones below 1e-9:
#: the largest dropped (kinova, 9e-10) come from π written with 12 digits, and vanish when π
#: is exact. A URDF's numbers carry about that precision, so directions below it are not the arm.
RANK_RTOL = 1e-8


@dataclass(frozen=True)
class BaseParameters:
    """The base-parameter set of an arm.

    Attributes:
        columns: indices of the kept standard parameters (base regressor = ``Y[:, columns]``).
        dependent: indices of the folded standard parameters.
        K_d: coefficients, shape (r, len(dependent)): β = θ[columns] + K_d θ[dependent].
        names: standard-parameter names.
        nominal: β of the model's own inertial data.
    """

    columns: np.ndarray
    dependent: np.ndarray
    K_d: np.ndarray
    names: tuple[str, ...]
    nominal: np.ndarray

    @property
    def count(self) -> int:
        """r, the number of base parameters."""
        return len(self.columns)

    def from_standard(self, theta: np.ndarray) -> np.ndarray:
        """β for any standard-parameter vector θ (length 10 n)."""
        theta = np.asarray(theta, dtype=float)
        return theta[self.columns] + self.K_d @ theta[self.dependent]

    def base_regressor(self, Y: np.ndarray) -> np.ndarray:
        """Y_b from the full regressor Y (a column selection)."""
        return Y[:, self.columns]

    def expressions(self, digits: int = 6) -> list[str]:
        """Each base parameter as a readable expression of the standard ones, e.g. ``Izz1 + 0.09*m2``."""
        out = []
        for row, col in enumerate(self.columns):
            terms = [self.names[col]]
            for k, dep in enumerate(self.dependent):
                c = self.K_d[row, k]
                if abs(c) < _COEFFICIENT_TOL:
                    continue
                mag = f"{abs(c):.{digits}g}"
                factor = "" if mag == "1" else f"{mag}*"
                terms.append(f"{'-' if c < 0 else '+'} {factor}{self.names[dep]}")
            out.append(" ".join(terms))
        return out


def _stacked_regressor(model: RigidModel, samples: int, rng: np.random.Generator) -> np.ndarray:
    # The URDF's joint limits are ignored: a joint without <limit> (range [0, 0]) or with a
    # narrow range would hide parameters that act elsewhere (RigidModel.excitation_ranges).
    lower, upper = model.excitation_ranges()
    rows = []
    for _ in range(samples):
        q = rng.uniform(lower, upper)
        dq, v, a = (rng.standard_normal(model.n) for _ in range(3))
        rows.append(model.regressor(q, dq, v, a))
    return np.vstack(rows)


def compute_base_parameters(model: RigidModel, samples: int | None = None, seed: int = 0) -> BaseParameters:
    """Find the base parameters of an arm from its regressor at random states.

    Args:
        model: the rigid arm.
        samples: random states to stack (default: ``max(100, 20 n)``).
        seed: seed of the random states (the result does not depend on it beyond round-off).

    Returns:
        The base set, with β for the model's own inertial data.
    """
    rng = np.random.default_rng(seed)
    W = _stacked_regressor(model, samples or max(100, 20 * model.n), rng)
    if not np.all(np.isfinite(W)):
        raise RobotModelError(f"{model.urdf.path}: the regressor is not finite at random states: an inertial value, "
                              "a joint offset or the gravity is far out of range")
    # One BLAS thread: these matrices are a few hundred rows by p columns, where OpenBLAS's threads on a
    # shared machine cost more than they give (measured 14x slower on 2 cores at load 2).
    with threadpool_limits(limits=1, user_api="blas"):
        norms = np.linalg.norm(W, axis=0)
        scale = norms.max()
        # Rank from QR with column pivoting (Gautier), on columns scaled to unit norm.
        active = norms > 1e-10 * scale
        Wn = W[:, active] / norms[active]
        _, R, _ = scipy.linalg.qr(Wn, mode="economic", pivoting=True)
        diag = np.abs(np.diag(R))
        rank = int(np.sum(diag > RANK_RTOL * diag[0]))
        # Independent columns in standard order: a column is kept when the unpivoted
        # QR finds a new direction in it.
        _, R0 = np.linalg.qr(Wn, mode="reduced")
        keep_active = np.abs(np.diag(R0)) > RANK_RTOL * diag[0]
        active_idx = np.flatnonzero(active)
        columns = active_idx[keep_active]
        if len(columns) != rank:  # pragma: no cover - ill-conditioned sampling
            raise RobotModelError(
                f"{model.urdf.path}: the base-parameter identification is ill-conditioned ({len(columns)} "
                f"independent columns for rank {rank}); try another seed or more samples", path=str(model.urdf.path))
        dependent = np.setdiff1d(np.arange(W.shape[1]), columns)
        K_d, *_ = np.linalg.lstsq(W[:, columns], W[:, dependent], rcond=None)
        K_d = np.where(np.abs(K_d) < _COEFFICIENT_TOL, 0.0, K_d)
    names = tuple(model.standard_parameter_names())
    theta = model.standard_parameters()
    nominal = theta[columns] + K_d @ theta[dependent]
    return BaseParameters(columns=columns, dependent=dependent, K_d=K_d, names=names, nominal=nominal)
