"""The thresholds and windows the claims are judged by, fixed before any run was looked at.

Every number a verdict depends on is here, with the reading of the paper's
words it encodes. Relative errors are |e_j| / A_j, A_j the reference
amplitude of joint j [rad].
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from enum import Enum
from typing import TYPE_CHECKING

import numpy as np

from fjdsc.paper.records import RunRecord, window_max_abs

if TYPE_CHECKING:
    from fjdsc.paper.sections.comparison import Comparison

#: The paper's "about 5 %" error level of Figure 2 [fraction of A_j].
PAPER_LEVEL = 0.05
#: Tolerance on the paper's "about": ±50 %.
ABOUT_TOLERANCE = 0.5
#: "Small", "slight", "weak": the paper's own 5 % with the tolerance, 7.5 % of A_j.
SMALL = PAPER_LEVEL * (1.0 + ABOUT_TOLERANCE)
#: Lower end of "about 5 %" read as a level, 2.5 % of A_j.
LEVEL_LOW = PAPER_LEVEL * (1.0 - ABOUT_TOLERANCE)
#: The "beginning phase": the first period of q_d = sin(2πt), 0 ≤ t ≤ 1 s.
BEGINNING_PHASE_S = 1.0
#: The paper's bound on errors in the beginning phase [fraction of A_j].
BEGINNING_BOUND = 0.15
#: The final window of "steady" errors [s] (the metrics' ``steady_*``: t ≥ T − 1 s).
STEADY_WINDOW_S = 1.0
#: A run must be this long [s] for its final window to lie after the beginning phase.
STEADY_MIN_DURATION_S = BEGINNING_PHASE_S + STEADY_WINDOW_S
#: The paper's "weak quickly in 0.1 sec" [s].
WEAK_WITHIN_S = 0.1
#: "Equal almost": each wall time within ±20 % of the mean of the compared runs.
EQUAL_TIME_TOLERANCE = 0.2
#: "Not growing": max over the last 1 s ≤ 1.5 × max over the second before.
GROWTH_LIMIT = 1.5
#: The bursts' cause is read from the growth before each burst only when it exceeds the burst-free runs' largest
#: growth by this fraction: a thinner margin is within what a longer run or another integrator can move.
BURST_MARGIN = 0.25
#: The burst-free runs' largest growth counts as their ceiling only if it is not still rising: the largest over
#: the last ``CEILING_TAIL`` of the run exceeds the largest before it by no more than ``CEILING_RISE``.
CEILING_TAIL, CEILING_RISE = 0.25, 0.01

#: The experiments of configs/paper/, by the figure they remake.
BASELINE = "baseline"
INITIAL_RUNS = ("baseline", "initial_50", "initial_80")
VARYING_GAINS = "varying_gains"
DISTURBANCE = "disturbance"


class Verdict(str, Enum):
    """What the measurements say about a claim."""

    HOLDS = "holds"
    #: the measurement is better than the paper's own figure (a smaller error): not a failure to reproduce it
    BETTER = "better than the paper's"
    DOES_NOT_HOLD = "does not hold"
    CANNOT_BE_CHECKED = "cannot be checked"


@dataclass(frozen=True)
class Outcome:
    """A verdict and the numbers it came from (as text for the report)."""

    verdict: Verdict
    measured: str


@dataclass(frozen=True)
class LawCount:
    """Calls into the rigid model during one evaluation of the control law.

    Attributes:
        regressor: calls of Y(q, q̇, v1, a1).
        model: calls of D(q), C(q, q̇), G(q), forward or inverse dynamics.
    """

    regressor: int
    model: int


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


@dataclass
class Evidence:
    """What the claims are judged on.

    Attributes:
        runs: finished paper runs by experiment name.
        law_count: model calls in one law evaluation, or None when not measured.
        convergence: the tolerance check of the baseline, or None.
        comparison: every controller on the baseline experiment (``comparison.Comparison``), or None.
        bursts: the long runs of the burst analysis (``report.bursts.BurstEvidence``), or None.
    """

    runs: Mapping[str, RunRecord]
    law_count: LawCount | None = None
    convergence: ConvergenceCheck | None = None
    comparison: "Comparison | None" = None
    bursts: object | None = None


class NotCheckable(Exception):
    """Raised inside a claim's evaluation when its evidence is missing (a run, a duration)."""


def need(evidence: Evidence, *names: str) -> list[RunRecord]:
    """The named runs, or NotCheckable naming the missing ones."""
    missing = [n for n in names if n not in evidence.runs]
    if missing:
        raise NotCheckable(f"no run of {', '.join(missing)} (not in configs/paper/)")
    return [evidence.runs[n] for n in names]


def need_duration(records: list[RunRecord], seconds: float, why: str) -> None:
    """NotCheckable unless every record ran for at least ``seconds`` [s]."""
    short = [r for r in records if r.duration < seconds - 1e-9]
    if short:
        got = ", ".join(f"{r.name} {r.duration:g} s" for r in short)
        raise NotCheckable(f"runs too short ({got}): {why} needs T ≥ {seconds:g} s")


def pct(x: float) -> str:
    """A fraction as a percentage with three significant digits."""
    return f"{100 * x:.3g} %"


def per_link(values: np.ndarray, fmt: str = "{:.3g}", unit: str = "") -> str:
    """``link 1: …, link 2: …`` for a per-joint vector."""
    suffix = f" {unit}" if unit else ""
    return ", ".join(f"link {j + 1}: {fmt.format(v)}{suffix}" for j, v in enumerate(np.asarray(values)))


def per_link_pct(ratios: np.ndarray) -> str:
    """``link 1: 1.2 %, link 2: 0.8 %``."""
    return ", ".join(f"link {j + 1}: {pct(v)}" for j, v in enumerate(np.asarray(ratios)))


def beginning_max(record: RunRecord) -> np.ndarray:
    """max |e_j| over the beginning phase, relative to A_j."""
    return window_max_abs(record.result, record.result.error, 0.0, BEGINNING_PHASE_S) / record.amplitude


def steady_max(record: RunRecord) -> np.ndarray:
    """max |e_j| over the last ``STEADY_WINDOW_S``, relative to A_j."""
    t_end = record.result.t[-1]
    return window_max_abs(record.result, record.result.error, t_end - STEADY_WINDOW_S, t_end) / record.amplitude
