"""A run of a ``ClosedLoop`` as a ``Result``: the states on the output grid, the torque, the reference."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from fjdsc.simulation.loop import ClosedLoop
from fjdsc.simulation.result import Result, SolverStats

#: Called with the fraction of a run done, for progress bars.
Progress = Callable[[float], None]
#: A clock [s] read for the wall-time budget (``simulation.max_wall_time``) and the run's wall time.
Clock = Callable[[], float]


def _torques(loop: ClosedLoop, t: np.ndarray, y: np.ndarray) -> np.ndarray:
    k = loop.k
    u = np.array([loop.controller.law(ti, yi[k:], *loop.inputs(ti, yi[:k])).u for ti, yi in zip(t, y)])
    return loop.effects.applied(u) if loop.effects.active else u


def record(loop: ClosedLoop, grid: np.ndarray, y_grid: np.ndarray, step_t: np.ndarray, step_y: np.ndarray,
           stats: SolverStats, diverged: bool, message: str, u: np.ndarray | None = None,
           u_steps: np.ndarray | None = None) -> Result:
    """The Result of a run; u [N.m] on the grid and at other instants (solver steps) for the peak torque,
    from the law at each grid point and solver step when not given."""
    plant, k, n = loop.plant, loop.k, loop.plant.n
    with np.errstate(all="ignore"):
        u_steps = u_steps if u_steps is not None else _torques(loop, step_t, step_y)
        u = u if u is not None else _torques(loop, grid, y_grid)
    ref = np.hstack(loop.reference.on_grid(grid)) if len(grid) else np.zeros((0, 3 * n))
    q, dq, q_m, dq_m = (y_grid[:, i * n : (i + 1) * n] for i in range(4))
    xc = y_grid[:, k:]
    peak = np.nanmax(np.abs(np.vstack([u, u_steps])), axis=0)
    return Result(
        joint_names=plant.rigid.joint_names,
        t=grid,
        q_d=ref[:, :n],
        dq_d=ref[:, n : 2 * n],
        q=q,
        dq=dq,
        q_m=q_m,
        dq_m=dq_m,
        u=u,
        spring_torque=plant.stiffness * (q_m - q),
        tau_ext=(_sampled(lambda t: (loop.tau_ext(t),), grid, n) if loop.disturbance is not None
                 else np.zeros((len(grid), n))),
        controller_state=xc,
        theta_hat=loop.controller.estimates(xc),
        estimate_blocks=loop.controller.estimate_blocks(),
        diagnostic_names=tuple(loop.controller.diagnostic_names),
        peak_abs_torque=peak,
        stats=stats,
        diverged=diverged,
        message=message,
    )


def _sampled(sample, grid: np.ndarray, width: int) -> np.ndarray:
    """Rows of ``np.concatenate(sample(t))`` for every t of the grid, shape (N, width).

    The sinusoids of fjdsc broadcast over a column of times in one call; anything else is sampled one time at a time.
    """
    try:
        parts = [np.asarray(v, dtype=float) for v in sample(grid[:, None])]
        out = np.hstack([np.broadcast_to(v, (len(grid), v.shape[-1])) for v in parts])
        if out.shape == (len(grid), width):
            return out
    except (ValueError, TypeError, IndexError):
        pass
    return np.array([np.concatenate(sample(t)) for t in grid]).reshape(len(grid), width)
