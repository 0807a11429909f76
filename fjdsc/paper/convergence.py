"""The tolerance check: the start of the baseline run again with tighter integrator tolerances.

It tells whether the start-up peaks the report quotes are numerically converged, not artefacts of
the integrator's rtol and atol.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fjdsc.config import load_experiment
from fjdsc.experiment.build import build, run
from fjdsc.paper.runs import RunRecord, window_max_abs
from fjdsc.simulation.result import Result

#: The tolerance check: its length [s] and how much tighter its tolerances are.
CONVERGENCE_DURATION_S = 0.3
CONVERGENCE_FACTOR = 100.0


@dataclass(frozen=True)
class ConvergenceCheck:
    """The baseline's beginning re-run with tighter integrator tolerances.

    Attributes:
        duration: simulated time of both runs [s].
        factor: how much smaller rtol and atol were.
        max_abs_error: max |e_j| per joint, normal tolerances [rad].
        max_abs_error_tight: the same with tight tolerances [rad].
        peak_abs_torque: peak |u_j| per joint, normal tolerances [N.m].
        peak_abs_torque_tight: the same with tight tolerances [N.m].
    """

    duration: float
    factor: float
    max_abs_error: np.ndarray
    max_abs_error_tight: np.ndarray
    peak_abs_torque: np.ndarray
    peak_abs_torque_tight: np.ndarray

    @property
    def relative_change(self) -> float:
        """Largest relative change of max |e| between the two tolerances."""
        return float(np.max(np.abs(self.max_abs_error_tight - self.max_abs_error) / np.abs(self.max_abs_error)))


def tight_run(record: RunRecord, duration: float = CONVERGENCE_DURATION_S,
              factor: float = CONVERGENCE_FACTOR) -> Result:
    """The start of a run again with rtol, atol ``factor`` times smaller (``duration`` s at most its own length)."""
    opts = record.setup.experiment.options
    exp = load_experiment(record.config_path, {"simulation": {"duration": min(duration, record.duration),
                                                              "rtol": opts.rtol / factor, "atol": opts.atol / factor}})
    tight, _ = run(build(exp), diagnostics=False)
    return tight


def convergence_check(
    record: RunRecord, duration: float = CONVERGENCE_DURATION_S, factor: float = CONVERGENCE_FACTOR,
    tight: Result | None = None,
) -> ConvergenceCheck:
    """Compare max |e| and peak |u| over the start of a run with its ``tight_run``.

    Args:
        record: the run to check (its config is loaded again).
        duration: how much of its start to re-run [s] (at most its own length).
        factor: tolerance reduction.
        tight: its ``tight_run`` when made already (elsewhere), else it is made here.
    """
    span = min(duration, record.duration)
    tight = tight if tight is not None else tight_run(record, duration, factor)
    r = record.result
    return ConvergenceCheck(
        duration=span,
        factor=factor,
        max_abs_error=window_max_abs(r, r.error, 0.0, span),
        max_abs_error_tight=window_max_abs(tight, tight.error, 0.0, span),
        peak_abs_torque=window_max_abs(r, r.u, 0.0, span),
        peak_abs_torque_tight=window_max_abs(tight, tight.u, 0.0, span),
    )
