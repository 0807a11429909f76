"""A trajectory made of polynomial pieces: the form every sampled, planned or interpolated reference takes.

On each interval [t_k, t_{k+1}] of ``breaks`` the joint j follows a polynomial of the local time
τ = t − t_k, ``q_d,j(t) = Σ_i c[k·d + i, j] τ^i`` (d coefficients per piece), evaluated with its
first two derivatives by Horner's rule. Outside [t_0, t_S] the trajectory holds its end posture
at rest (q̇_d = q̈_d = 0): a trajectory that ends at rest stays C², one that does not jumps in q̇_d.

The waypoints, move, file and Cartesian references are built into this form; ``breaks`` and
``coefficients`` are declared inputs of a compiled loop, so runs of one number of pieces and degree
share one loop. On CasADi symbols the piece is found by a call of one small CasADi function
(``lookup``: a binary search of the breaks and indexing by a symbolic index) with the breaks and
coefficients as arguments, so that the cost of an evaluation is a copy of the table, not a branch per
piece (~1.8 µs against ~17 µs for a branch per piece at 128 pieces; 15 µs against 300 µs at 2,048). The
compiled loop composes that call with the law and plant in MX (``tabled``, ``fjdsc.simulation.compiled.graph``),
so that the integrator's Jacobian calls it once, not once per state with a copy of the table each time.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from typing import Any

import numpy as np

from fjdsc.errors import ConfigError
from fjdsc.reference.base import Reference


@dataclass(frozen=True, eq=False)
class PiecewisePolynomialReference(Reference):
    """q_d, q̇_d, q̈_d from polynomial pieces.

    Attributes:
        breaks: (S+1,) the times the pieces start and the last ends [s], increasing.
        coefficients: (S·d, n): row k·d + i holds the coefficient of τ^i of piece k, per joint [rad/s^i].
    """

    breaks: np.ndarray
    coefficients: np.ndarray

    #: The numbers that are inputs of a compiled loop (the number of pieces and their degree are its structure).
    __parameters__ = ("breaks", "coefficients")
    #: On symbols one call of ``lookup``: the compiled loop composes it in MX (``Reference.tabled``).
    tabled = True

    def __post_init__(self) -> None:
        b = np.ascontiguousarray(self.breaks, dtype=float)
        c = np.asfortranarray(self.coefficients, dtype=float)
        if b.ndim != 1 or len(b) < 2 or not np.all(np.isfinite(b)) or np.any(np.diff(b) < 0.0):
            raise ConfigError(f"expected at least 2 finite, non-decreasing break times, got {len(b)}", key="reference")
        pieces = len(b) - 1
        if c.ndim != 2 or c.shape[0] % pieces or c.shape[0] == 0 or not np.all(np.isfinite(c)):
            raise ConfigError(f"expected finite coefficients of shape (pieces·d, n) with {pieces} pieces, "
                              f"got shape {c.shape}", key="reference")
        object.__setattr__(self, "breaks", b)
        object.__setattr__(self, "coefficients", c)

    @property
    def n(self) -> int:  # type: ignore[override]
        return self.coefficients.shape[1]

    @property
    def pieces(self) -> int:
        """S, the number of pieces."""
        return len(self.breaks) - 1

    @property
    def order(self) -> int:
        """d, the coefficients per piece (degree + 1)."""
        return self.coefficients.shape[0] // self.pieces

    @property
    def duration(self) -> float:
        """t_S [s], the time the trajectory ends (and holds from on)."""
        return float(self.breaks[-1])

    def horizon(self) -> float:
        """t_S [s]: the trajectory holds its end from then on."""
        return max(self.duration, 1e-3)

    def sample(self, t: Any, ops: Any = None) -> tuple[Any, Any, Any]:
        if ops is not None:
            out = lookup(self.pieces, self.order, self.n)(t, ops.const(self.breaks), ops.const(self.coefficients))
            n = self.n
            return out[:n], out[n : 2 * n], out[2 * n :]
        q, dq, ddq = self.on_grid(np.array([float(t)]))
        return q[0], dq[0], ddq[0]

    def on_grid(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """q_d, q̇_d, q̈_d at every time of ``t`` [s], each shape (len(t), n)."""
        b, d, n = self.breaks, self.order, self.n
        t = np.asarray(t, dtype=float)
        inside = ((t >= b[0]) & (t <= b[-1]))[:, None]
        tc = np.clip(t, b[0], b[-1])
        k = np.clip(np.searchsorted(b, tc, side="right") - 1, 0, self.pieces - 1)
        tau = (tc - b[k])[:, None]
        c = self.coefficients.reshape(self.pieces, d, n)[k]  # (N, d, n)
        q, dq, ddq = c[:, d - 1], np.zeros((len(t), n)), np.zeros((len(t), n))
        for i in range(d - 2, -1, -1):
            ddq = ddq * tau + 2.0 * dq
            dq = dq * tau + q
            q = q * tau + c[:, i]
        return q, dq * inside, ddq * inside

    def position_range(self, duration: float | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The lowest and highest q_d per joint [rad] over [t_0, t_S] (the breaks and 4,001 times between):
        the trajectory holds its ends outside, so ``duration`` does not change it."""
        t = np.union1d(self.breaks, np.linspace(self.breaks[0], self.breaks[-1], 4001))
        q = self.on_grid(t)[0]
        return q.min(axis=0), q.max(axis=0)

    def amplitude_per_joint(self) -> np.ndarray:
        """Half the peak-to-peak range of q_d per joint [rad] over [t_0, t_S], the scale of relative errors."""
        low, high = self.position_range()
        return 0.5 * (high - low)

    @classmethod
    def from_ppoly(cls, ppoly: Any) -> PiecewisePolynomialReference:
        """From scipy's ``PPoly`` (or a spline converted by ``PPoly.from_spline``) of shape (d, S, n)."""
        c = np.asarray(ppoly.c, dtype=float)
        if c.ndim == 2:
            c = c[:, :, None]
        d, pieces, n = c.shape
        ours = c[::-1].transpose(1, 0, 2).reshape(pieces * d, n)  # scipy: highest power first
        return cls(breaks=np.asarray(ppoly.x, dtype=float), coefficients=ours)


def quintic_hermite(t: np.ndarray, q: np.ndarray, dq: np.ndarray, ddq: np.ndarray) -> PiecewisePolynomialReference:
    """The pieces of degree 5 through (q, q̇, q̈) at every time of ``t``: C² by construction.

    Args:
        t: (m,) increasing times [s], m >= 2.
        q, dq, ddq: (m, n) positions, velocities and accelerations at those times [rad, rad/s, rad/s²].
    """
    t = np.asarray(t, dtype=float)
    q, dq, ddq = (np.atleast_2d(np.asarray(a, dtype=float)) for a in (q, dq, ddq))
    h = np.diff(t)[:, None]
    if np.any(h <= 0.0):
        raise ConfigError("expected strictly increasing times for the pieces", key="reference")
    q0, v0, a0, q1, v1, a1 = q[:-1], dq[:-1], ddq[:-1], q[1:], dq[1:], ddq[1:]
    # τ^3..τ^5 from the end conditions (the standard quintic boundary-value solution)
    c3 = (20 * (q1 - q0) - (8 * v1 + 12 * v0) * h - (3 * a0 - a1) * h**2) / (2 * h**3)
    c4 = (30 * (q0 - q1) + (14 * v1 + 16 * v0) * h + (3 * a0 - 2 * a1) * h**2) / (2 * h**4)
    c5 = (12 * (q1 - q0) - 6 * (v1 + v0) * h - (a0 - a1) * h**2) / (2 * h**5)
    c = np.stack([q0, v0, 0.5 * a0, c3, c4, c5], axis=1)  # (S, 6, n)
    return PiecewisePolynomialReference(breaks=t, coefficients=c.reshape(-1, q.shape[1]))


@cache
def lookup(pieces: int, order: int, n: int) -> Any:
    """The CasADi function (t, breaks, coefficients) -> [q_d; q̇_d; q̈_d] of S pieces of d coefficients, n joints.

    A binary search of the breaks (``low``) and indexing by the found piece; an SX graph calls it as one node
    (``never_inline``), so its cost does not grow with a branch per piece. Built once per (S, d, n).
    """
    import casadi as ca

    t = ca.MX.sym("t")
    breaks = ca.MX.sym("breaks", pieces + 1)
    coefficients = ca.MX.sym("coefficients", pieces * order, n)
    tc = ca.fmin(ca.fmax(t, breaks[0]), breaks[pieces])
    inside = (t >= breaks[0]) * (t <= breaks[pieces])
    k = ca.fmin(ca.fmax(ca.low(breaks, tc), 0), pieces - 1)
    tau = tc - breaks[k]
    flat = ca.vec(coefficients)  # column-major: entry (row, j) at row + j·S·d
    joints = ca.DM(np.arange(n) * pieces * order)

    def row(i: int) -> Any:
        return flat[k * order + i + joints]

    q, dq, ddq = row(order - 1), ca.MX.zeros(n, 1), ca.MX.zeros(n, 1)
    for i in range(order - 2, -1, -1):
        ddq = ddq * tau + 2.0 * dq
        dq = dq * tau + q
        q = q * tau + row(i)
    return ca.Function(f"fjdsc_pieces_{pieces}x{order}x{n}", [t, breaks, coefficients],
                       [ca.vertcat(q, dq * inside, ddq * inside)], {"never_inline": True})
