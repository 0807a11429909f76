"""What a closed-loop run produced: time series and solver statistics (its metrics: ``fjdsc.runs.metrics``)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from fjdsc.controllers.base import StateBlock, block_slices


@dataclass
class SolverStats:
    """How the integrator did.

    Attributes:
        method: the integrator (``BDF``, ``Radau``, ``LSODA``, or ``sampled-rk4``).
        steps: accepted steps (sampled mode: control samples).
        nfev: right-hand-side evaluations.
        njev: Jacobian evaluations.
        nlu: LU decompositions.
        wall_time_s: wall-clock time of the integration [s].
        cpu_time_s: CPU time of the integration [s] (less sensitive to other load than wall time).
        message: the integrator's last message.
    """

    method: str
    steps: int = 0
    nfev: int = 0
    njev: int = 0
    nlu: int = 0
    wall_time_s: float = 0.0
    cpu_time_s: float = 0.0
    message: str = ""


@dataclass
class Result:
    """A closed-loop run on a uniform output grid.

    Attributes:
        joint_names: joint names, in coordinate order.
        t: output times [s], shape (N,).
        q_d, dq_d: reference position [rad] and velocity [rad/s], shape (N, n).
        q, dq, q_m, dq_m: link and motor positions [rad] and velocities [rad/s], shape (N, n).
        u: motor torque [N.m], shape (N, n).
        spring_torque: K (q_m − q) [N.m], shape (N, n).
        tau_ext: link-side disturbance torque [N.m], shape (N, n).
        controller_state: x_c, shape (N, s).
        theta_hat: the controller's estimates (``Controller.estimates``: its estimate blocks stacked, shape (N, m)).
        peak_abs_torque: max |u| per joint over the output grid and every solver step [N.m].
        stats: integrator statistics.
        diverged: whether the run stopped early because it left its bounds.
        message: why it stopped, when it did.
        estimate_blocks: the controller's estimate blocks (``Controller.estimate_blocks``), how
            ``theta_hat`` is stacked.
        diagnostic_names: names of the controller's diagnostic series (``Controller.diagnostic_names``).
        diagnostics: those series per sample, shape (N, len(diagnostic_names)), when computed.
        sim_time_s: simulated time actually reached [s].
    """

    joint_names: tuple[str, ...]
    t: np.ndarray
    q_d: np.ndarray
    dq_d: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    q_m: np.ndarray
    dq_m: np.ndarray
    u: np.ndarray
    spring_torque: np.ndarray
    tau_ext: np.ndarray
    controller_state: np.ndarray
    theta_hat: np.ndarray
    peak_abs_torque: np.ndarray
    stats: SolverStats
    diverged: bool = False
    message: str = ""
    estimate_blocks: tuple[StateBlock, ...] = ()
    diagnostic_names: tuple[str, ...] = ()
    diagnostics: np.ndarray | None = field(default=None, repr=False)

    def estimate(self, name: str) -> np.ndarray:
        """The estimate block ``name`` over the run, shape (N, size).

        Raises:
            KeyError: the controller has no estimate block of that name (the message lists them).
        """
        slices = self.estimate_slices
        if name not in slices:
            raise KeyError(f"no estimate block {name!r}; the run has: {', '.join(slices) or 'none'}")
        return self.theta_hat[:, slices[name]]

    @property
    def estimate_slices(self) -> dict[str, slice]:
        """Where each estimate block lies in a row of ``theta_hat``, by name."""
        return block_slices(self.estimate_blocks)

    def diagnostic(self, name: str) -> np.ndarray | None:
        """The diagnostic series ``name`` over the run, shape (N,), or None when the run has none of that name."""
        if self.diagnostics is None or name not in self.diagnostic_names:
            return None
        return self.diagnostics[:, self.diagnostic_names.index(name)]

    @property
    def lyapunov(self) -> np.ndarray | None:
        """The DSC's V1, V2, V3 of eqs. (35)-(37) per sample, shape (N, 3), when the run has them."""
        series = [s for s in (self.diagnostic(name) for name in ("V1", "V2", "V3")) if s is not None]
        return np.column_stack(series) if len(series) == 3 else None

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.joint_names)

    @property
    def error(self) -> np.ndarray:
        """e = q − q_d (the paper's q̃) [rad], shape (N, n)."""
        return self.q - self.q_d

    @property
    def sim_time_s(self) -> float:
        """Simulated time reached [s]."""
        return float(self.t[-1] - self.t[0]) if len(self.t) else 0.0
