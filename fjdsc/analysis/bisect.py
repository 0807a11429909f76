"""Geometric bisection of a monotone pass/fail predicate on a positive axis (a rate, a gain factor)."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

from fjdsc.errors import ConfigError, quoted


@dataclass(frozen=True)
class Boundary:
    """Where a predicate changes from failing to passing, bracketed.

    Attributes:
        failing: the value nearest the boundary that failed.
        passing: the value nearest the boundary that passed (the answer, on the safe side).
        evaluations: (value, passed) in the order they were tried.
    """

    failing: float
    passing: float
    evaluations: tuple[tuple[float, bool], ...] = field(default=())

    @property
    def relative_width(self) -> float:
        """|passing / failing - 1|: how tightly the boundary is known."""
        return abs(self.passing / self.failing - 1.0)


def check_bracket(
    low: float, high: float, tol: float, names: tuple[str, str, str] = ("--low", "--high", "--tol")
) -> None:
    """Refuse a bracket that cannot be bisected geometrically, naming the option.

    Raises:
        ConfigError: a non-positive or non-finite end, low >= high, or tol outside (0, 1).
    """
    for name, value in zip(names[:2], (low, high)):
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise ConfigError("expected a finite positive number", key=name, got=quoted(value))
    if low >= high:
        raise ConfigError(f"must be below {names[1]} ({high:g}), got {low:g}", key=names[0], got=quoted(low))
    if not (isinstance(tol, (int, float)) and 0 < tol < 1):
        raise ConfigError("expected a relative tolerance in (0, 1), e.g. 0.05", key=names[2], got=quoted(tol))


#: Most bisection steps (a tolerance near the float resolution would never be reached).
MAX_STEPS = 64


def geometric_bisect(passes: Callable[[float], bool], failing: float, passing: float, tol: float = 0.05) -> Boundary:
    """Narrow [failing, passing] (either order on the axis) until passing/failing is within 1 ± tol, in at most
    ``MAX_STEPS`` steps.

    Each step tries the geometric mean sqrt(failing · passing); the bracket ends are taken
    as given (check them first: ``passes(passing)`` and ``not passes(failing)``).

    Args:
        passes: the predicate, assumed monotone between the ends.
        failing: a value known to fail (> 0).
        passing: a value known to pass (> 0).
        tol: the relative width to reach.

    Returns:
        The final bracket and every value tried.
    """
    tried: list[tuple[float, bool]] = []
    while abs(passing / failing - 1.0) > tol and len(tried) < MAX_STEPS:
        middle = math.sqrt(failing * passing)
        ok = bool(passes(middle))
        tried.append((middle, ok))
        if ok:
            passing = middle
        else:
            failing = middle
    return Boundary(failing, passing, tuple(tried))
