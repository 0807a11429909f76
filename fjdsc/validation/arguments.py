"""Checks of the values handed to fjdsc's objects from Python (plant, gains, tuning): one helper each.

Experiment files are checked by the config schema (``fjdsc.config``) before any
object is built; these checks guard the Python API, where a caller passes
arrays directly, and give the same one-line messages.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from fjdsc.errors import ConfigError, quoted


def per_joint(value: Any, n: int, name: str, unit: str = "", *, positive: bool = False) -> np.ndarray:
    """A scalar (every joint) or n values, as a float array of length n.

    Args:
        value: a number or a sequence of n numbers.
        n: number of joints (or entries).
        name: what the value is, for the message (``"stiffness K"``).
        unit: its unit, for the message (``"N.m/rad"``).
        positive: every entry must be > 0.

    Raises:
        ConfigError: not numbers, a wrong length, a non-finite or (when ``positive``) non-positive
            entry; ``expected`` and ``got`` say what was expected and what came.
    """
    units = f" [{unit}]" if unit else ""
    kind = "positive and finite" if positive else "finite"
    expected = f"a {'positive ' if positive else ''}number or {n} (one per joint){units}"
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise ConfigError(f"{name} must be {expected}, got {quoted(value)}", expected=expected,
                          got=quoted(value)) from None
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        got = f"{arr.shape[0]} entries" if arr.ndim == 1 else f"an array of shape {arr.shape}"
        raise ConfigError(f"{name} must be a scalar or have {n} entries (one per joint){units}, got {got}",
                          expected=expected, got=got)
    if not np.all(np.isfinite(arr)) or (positive and np.any(arr <= 0)):
        raise ConfigError(f"{name} must be {kind}{units}, got {quoted(arr.tolist())}", expected=expected,
                          got=quoted(arr.tolist()))
    return arr.copy()


def positive_number(value: Any, name: str) -> float:
    """A finite number > 0.

    Raises:
        ConfigError: naming ``name`` and the value given.
    """
    try:
        x = float(value)
    except (TypeError, ValueError, OverflowError):
        x = float("nan")
    if not (np.isfinite(x) and x > 0):
        raise ConfigError(f"{name} must be a positive number, got {quoted(value)}", expected="a positive number",
                          got=quoted(value))
    return x
