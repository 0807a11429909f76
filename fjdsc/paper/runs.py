"""One finished run of a paper experiment, and the window measurements the claims use.

All errors are e = q − q_d [rad]; relative errors are divided by the reference
amplitude A_j of each joint [rad] (1 rad in the paper's experiments).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fjdsc.controllers import AdaptiveDSC
from fjdsc.controllers.dsc.section import ThetaHat0
from fjdsc.experiment.build import Setup
from fjdsc.paper.criteria import BEGINNING_PHASE_S, STEADY_WINDOW_S
from fjdsc.reference import SinusoidDisturbance
from fjdsc.runs.metrics import Metrics
from fjdsc.simulation.result import Result


@dataclass
class RunRecord:
    """A paper experiment after its run.

    Attributes:
        name: the experiment name (``baseline``, ``initial_50``, ...).
        config_path: the YAML file it came from.
        setup: what ``experiment.build`` made of it.
        result: the run.
        metrics: ``experiment.run``'s metrics.
        run_dir: the folder ``write_run`` wrote, or None.
        cpu_time_s: CPU time of this process during ``experiment.run`` [s] (integration plus V(t)), or None.
    """

    name: str
    config_path: Path
    setup: Setup
    result: Result
    metrics: Metrics
    run_dir: Path | None = None
    cpu_time_s: float | None = None

    @property
    def dsc(self) -> AdaptiveDSC:
        """The run's controller: the paper's adaptive DSC, which every run of the paper's is."""
        ctrl = self.setup.controller
        if not isinstance(ctrl, AdaptiveDSC):
            raise TypeError(f"run {self.name}: expected the paper's adaptive DSC, got a {type(ctrl).__name__}")
        return ctrl

    @property
    def theta_hat0(self) -> ThetaHat0:
        """The config's ``controller.theta_hat0``: how the adaptive DSC's estimates start."""
        start = self.setup.experiment.theta_hat0
        if start is None:
            raise TypeError(f"run {self.name}: its controller section has no theta_hat0 (not the adaptive DSC?)")
        return start

    @property
    def lyapunov(self) -> np.ndarray:
        """V1, V2, V3 of eqs. (34)-(37) per sample, shape (samples, 3): the adaptive DSC's."""
        values = self.result.lyapunov
        if values is None:
            raise TypeError(f"run {self.name}: its result has no Lyapunov function (not the adaptive DSC?)")
        return values

    @property
    def computing_time_s(self) -> float:
        """CPU time of the run when measured, else the integrator's wall time [s]."""
        return self.cpu_time_s if self.cpu_time_s is not None else self.metrics.wall_time_s

    @property
    def amplitude(self) -> np.ndarray:
        """Reference amplitude per joint [rad]."""
        return np.asarray(self.metrics.reference_amplitude, dtype=float)

    @property
    def duration(self) -> float:
        """Simulated time reached [s]."""
        return self.result.sim_time_s

    @property
    def label(self) -> str:
        """A short description of what the run changes from the baseline."""
        parts = []
        if self.theta_hat0.fraction is not None:
            parts.append(f"θ̂(0) = {100 * self.theta_hat0.fraction:g} % of nominal")
        else:
            parts.append("θ̂(0) given explicitly")
        if not self.dsc.gains.is_constant:
            parts.append("Γ, η modulated by sin(t)")
        if isinstance(d := self.setup.disturbance, SinusoidDisturbance):
            terms = ", ".join(f"{a:g} sin(2π·{f:g}t)" for a, f in zip(d.amplitude, d.frequency))
            parts.append(f"disturbance [{terms}] N·m")
        return "; ".join(parts)


def window_max_abs(result: Result, values: np.ndarray, t0: float, t1: float) -> np.ndarray:
    """max |values| per column over samples with t0 ≤ t ≤ t1 (NaN where the window is empty).

    Args:
        result: the run whose time grid ``values`` is on.
        values: shape (N, n), on ``result.t``.
        t0: window start [s].
        t1: window end [s].
    """
    mask = (result.t >= t0 - 1e-12) & (result.t <= t1 + 1e-12)
    if not np.any(mask):
        return np.full(values.shape[1], np.nan)
    return np.max(np.abs(values[mask]), axis=0)


def settle_time(result: Result, level: np.ndarray) -> np.ndarray:
    """Per joint, the last sample time [s] at which |e_j| > level_j (0 if it never is).

    After this time the error stays within the level until the end of the run.

    Args:
        result: the run.
        level: per-joint bound [rad].
    """
    above = np.abs(result.error) > np.asarray(level, dtype=float)
    out = np.zeros(result.n)
    for j in range(result.n):
        idx = np.flatnonzero(above[:, j])
        out[j] = result.t[idx[-1]] if idx.size else 0.0
    return out


def error_difference(a: Result, b: Result) -> np.ndarray:
    """e_a(t) − e_b(t) on a's grid, b interpolated linearly where the grids differ [rad]."""
    if a.t.shape == b.t.shape and np.allclose(a.t, b.t):
        return a.error - b.error
    eb = np.column_stack([np.interp(a.t, b.t, b.error[:, j]) for j in range(b.n)])
    return a.error - eb


def rms(values: np.ndarray) -> np.ndarray:
    """Root mean square per column."""
    return np.sqrt(np.mean(np.asarray(values) ** 2, axis=0))


def peak_time(result: Result, values: np.ndarray) -> np.ndarray:
    """Per column, the sample time [s] of max |values|."""
    return result.t[np.argmax(np.abs(values), axis=0)]


def signals_finite(result: Result) -> bool:
    """True when every recorded signal of the run is finite (V3 may be NaN by definition)."""
    arrays = (result.q, result.dq, result.q_m, result.dq_m, result.u, result.spring_torque, result.theta_hat)
    finite = all(bool(np.all(np.isfinite(a))) for a in arrays)
    if result.lyapunov is not None:
        finite = finite and bool(np.all(np.isfinite(result.lyapunov[:, :2])))
    return finite


def beginning_max(record: RunRecord) -> np.ndarray:
    """max |e_j| over the beginning phase (``criteria.BEGINNING_PHASE_S``), relative to A_j."""
    return window_max_abs(record.result, record.result.error, 0.0, BEGINNING_PHASE_S) / record.amplitude


def steady_max(record: RunRecord) -> np.ndarray:
    """max |e_j| over the last ``criteria.STEADY_WINDOW_S``, relative to A_j."""
    t_end = record.result.t[-1]
    return window_max_abs(record.result, record.result.error, t_end - STEADY_WINDOW_S, t_end) / record.amplitude
