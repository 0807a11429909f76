"""Checks of the values handed to fjdsc's objects from Python (plant, gains, tuning): one helper each.

Experiment files are checked by the config schema (``fjdsc.config``) before any
object is built; these checks guard the Python API, where a caller passes
arrays directly, and give the same one-line messages.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .errors import ConfigError, quoted


def per_joint(value: Any, n: int, name: str, unit: str = "", *, positive: bool = False) -> np.ndarray:
    """A scalar (every joint) or n values, as a float array of length n.

    Args:
        value: a number or a sequence of n numbers.
        n: number of joints (or entries).
        name: what the value is, for the message (``"stiffness K"``).
        unit: its unit, for the message (``"N.m/rad"``).
        positive: every entry must be > 0.

    Raises:
        ConfigError: not numbers, a wrong length, a non-finite or (when ``positive``) non-positive entry.
    """
    unit_text = f" [{unit}]" if unit else ""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as e:
        raise ConfigError(f"expected a number or {n} numbers{unit_text}, got {quoted(value)}", key=name) from e
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        raise ConfigError(f"expected a scalar or {n} entries (one per joint){unit_text}, got shape {arr.shape}",
                          key=name, expected=f"{n} entries", got=str(arr.size))
    if not np.all(np.isfinite(arr)) or (positive and np.any(arr <= 0)):
        what = "positive, finite" if positive else "finite"
        raise ConfigError(f"expected {what} values{unit_text}, got {quoted(arr.tolist())}", key=name)
    return arr.copy()


def positive_number(value: Any, name: str) -> float:
    """A finite number > 0.

    Raises:
        ConfigError: naming ``name`` and the value given.
    """
    try:
        x = float(value)
    except (TypeError, ValueError) as e:
        raise ConfigError(f"expected a positive number, got {quoted(value)}", key=name) from e
    if not (np.isfinite(x) and x > 0):
        raise ConfigError(f"expected a positive number, got {quoted(value)}", key=name)
    return x
