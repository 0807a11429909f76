"""The closed loop linearised along a run: frozen-time eigenvalues, the lightly damped mode, who carries it.

At each chosen sample t_k of a run the closed loop ẏ = f(t, y) (plant, eqs. 1-2,
and the DSC with its filters and estimates, ``fjdsc.simulation.compiled.graph``) is
linearised about the run's state y(t_k): A_k = ∂f/∂y (t_k, y(t_k)), exact by
CasADi's algorithmic differentiation. Of A_k's eigenvalues λ those whose
frequency |Im λ| / 2π lies in a band (default 30-300 Hz) are the lightly
damped modes of the spring, motor and filter loop; ``growth`` is the largest
Re λ among them [1/s] (positive: growing), ``frequency`` its |Im λ| / 2π [Hz],
and ``participation`` the share of each state in it: the participation
factors |w_i v_i| / Σ_j |w_j v_j| of the right and left eigenvectors v, w
(independent of the states' units).

Frozen-time eigenvalues of a time-varying loop are an indicator, not a
stability proof: a loop whose frozen eigenvalues all lie in the left half-plane
may still grow if it varies fast, and the converse. Here they are read beside
the simulated run (torque bursts), not instead of it.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
import scipy.linalg

from fjdsc.simulation.compiled.graph import loop_functions

#: Band of the lightly damped modes [Hz].
BAND = (30.0, 300.0)


def state_names(plant, controller) -> list[str]:
    """Names of the closed loop's states: q_i, dq_i, q_m_i, dq_m_i (i = 1..n), then the controller's blocks."""
    n = plant.n
    names = [f"{s}_{i}" for s in ("q", "dq", "q_m", "dq_m") for i in range(1, n + 1)]
    for block in controller.state_blocks():
        names += [f"{block.name}_{i}" for i in range(1, block.size + 1)]
    return names


def jacobian_function(plant, controller, reference, disturbance) -> ca.Function:
    """(t, y) -> ∂ẏ/∂y of the closed loop, exact (CasADi AD of the loop graph), this loop's numbers substituted."""
    f = loop_functions(plant, controller, reference, disturbance)
    rhs = f.rhs_in_y(f.t, f.y, f.values)
    return ca.Function("closed_loop_jacobian", [f.t, f.y], [ca.jacobian(rhs, f.y)])


@dataclass
class ModeTrack:
    """The lightly damped mode along a run.

    Attributes:
        t: sample times [s], shape (N,).
        eigenvalues: every eigenvalue of A_k [1/s], shape (N, m), complex.
        growth: largest Re λ in the band [1/s] (NaN where no eigenvalue lies in it), shape (N,).
        frequency: |Im λ| / 2π of that eigenvalue [Hz], shape (N,).
        participation: each state's share in that mode (rows sum to 1), shape (N, m).
        names: the states' names (``state_names``).
        band: the band [Hz].
    """

    t: np.ndarray
    eigenvalues: np.ndarray
    growth: np.ndarray
    frequency: np.ndarray
    participation: np.ndarray
    names: list[str]
    band: tuple[float, float]

    def carriers(self, i: int, share: float = 0.05) -> list[tuple[str, float]]:
        """The states carrying the mode at sample i: (name, share) with share >= ``share``, largest first."""
        p = self.participation[i]
        order = np.argsort(-p)
        return [(self.names[j], float(p[j])) for j in order if p[j] >= share]

    def first_unstable(self, after: float = 0.0) -> float | None:
        """First sample time after ``after`` [s] with growth > 0, or None."""
        hit = np.flatnonzero((self.t > after) & (self.growth > 0))
        return float(self.t[hit[0]]) if hit.size else None


def mode_of(A: np.ndarray, band: tuple[float, float]) -> tuple[np.ndarray, float, float, np.ndarray]:
    """(eigenvalues, growth [1/s], frequency [Hz], participation) of the least damped in-band mode of A."""
    lam, vl, vr = scipy.linalg.eig(A, left=True, right=True)
    freq = np.abs(lam.imag) / (2 * np.pi)
    inband = np.flatnonzero((freq >= band[0]) & (freq <= band[1]))
    if inband.size == 0:
        return lam, np.nan, np.nan, np.full(len(lam), np.nan)
    k = inband[np.argmax(lam.real[inband])]
    weight = np.abs(np.conj(vl[:, k]) * vr[:, k])
    return lam, float(lam.real[k]), float(freq[k]), weight / weight.sum()


def linearise(plant, controller, reference, disturbance, t: np.ndarray, y: np.ndarray,
              band: tuple[float, float] = BAND) -> ModeTrack:
    """The lightly damped mode at each of the run's samples (t_k, y_k).

    Args:
        plant, controller, reference, disturbance: the run's loop (as given to ``simulate``).
        t: sample times [s], shape (N,).
        y: closed-loop states there, (q, q̇, q_m, q̇_m, x_c), shape (N, m).
        band: the frequency band of the modes to track [Hz].

    Returns:
        The ``ModeTrack``.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    jac = jacobian_function(plant, controller, reference, disturbance)
    m = y.shape[1]
    mats = (
        np.array(jac.map(len(t))(t[None, :], y.T)).reshape(m, len(t), m).transpose(1, 0, 2)
        if len(t)
        else np.zeros((0, m, m))
    )
    out = [mode_of(A, band) for A in mats]
    eig = np.array([o[0] for o in out]).reshape(len(t), m)
    return ModeTrack(t, eig, np.array([o[1] for o in out]), np.array([o[2] for o in out]),
                     np.array([o[3] for o in out]).reshape(len(t), m), state_names(plant, controller), band)


def window_peaks(t: np.ndarray, u: np.ndarray, window: float = 0.1) -> tuple[np.ndarray, np.ndarray]:
    """(window start times [s], peak |u| over joints and samples in each window [N.m]) for windows of ``window`` s."""
    index = np.floor(np.asarray(t) / window + 1e-9).astype(int)
    count = int(index.max()) + 1 if len(index) else 0
    peaks = np.zeros(count)
    np.maximum.at(peaks, index, np.max(np.abs(u), axis=1))
    return window * np.arange(count), peaks


def burst_onsets(t: np.ndarray, u: np.ndarray, window: float = 0.1, factor: float = 5.0,
                 settle: float = 1.0) -> list[float]:
    """Start times [s] of torque bursts: windows whose peak |u| exceeds ``factor`` × the median window peak
    after ``settle`` s (the start-up transient excluded), the first of each run of such windows."""
    starts, peaks = window_peaks(t, u, window)
    after = starts >= settle
    if not after.any():
        return []
    level = factor * float(np.median(peaks[after]))
    hot = after & (peaks > level)
    return [float(starts[i]) for i in np.flatnonzero(hot) if i == 0 or not hot[i - 1]]
