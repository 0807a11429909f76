"""What the claims are judged on, and what judging one gives: ``Evidence`` in, an ``Outcome`` out.

A check that finds its evidence missing (a run, a duration, a comparison) raises ``NotCheckable``,
which becomes the verdict "cannot be checked".
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from enum import Enum
from typing import TYPE_CHECKING

from fjdsc.paper.comparison import Comparison
from fjdsc.paper.convergence import ConvergenceCheck
from fjdsc.paper.law_count import LawCount
from fjdsc.paper.runs import RunRecord

if TYPE_CHECKING:
    from fjdsc.paper.bursts import BurstEvidence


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


@dataclass
class Evidence:
    """What the claims are judged on.

    Attributes:
        runs: finished paper runs by experiment name.
        law_count: model calls in one law evaluation, or None when not measured.
        convergence: the tolerance check of the baseline, or None.
        comparison: every controller on the baseline experiment, or None.
        bursts: the long runs of the burst analysis, or None.
    """

    runs: Mapping[str, RunRecord]
    law_count: LawCount | None = None
    convergence: ConvergenceCheck | None = None
    comparison: Comparison | None = None
    bursts: BurstEvidence | None = None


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
