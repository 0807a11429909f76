"""Values checked against the arm's sizes: one number for all entries, or exactly one per entry."""

from __future__ import annotations

from typing import Any

import numpy as np

from fjdsc.errors import ConfigError, GainError


def sized(value: Any, size: int, key: str, source: str | None = None, what: str = "",
          gain: str | None = None) -> np.ndarray:
    """A scalar broadcast to ``size`` entries, or a list that has exactly ``size``.

    Args:
        value: a checked number or vector of the config.
        size: the entries expected.
        key: the dotted key named in errors; source: the file (or ``--set``) named in errors.
        what: what one entry is for (``joint``, ``base parameter``), named in errors.
        gain: the controller gain the value belongs to: the error is then a ``GainError``.

    Raises:
        ConfigError: a list of another length, naming the key and the size expected.
    """
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        return np.full(size, float(arr))
    if arr.shape != (size,):
        per = f" (one per {what})" if what else ""
        facts = {"source": source, "key": key, "expected": f"{size} entries", "got": str(arr.size)}
        message = f"expected a scalar or {size} entries{per}, got {arr.size}"
        raise GainError(message, gain=gain, **facts) if gain else ConfigError(message, **facts)
    return arr.copy()


def vector_for_joints(value: Any, n: int, src: str | None, key: str) -> np.ndarray:
    """A scalar or list given for each of n joints, as an array of length n."""
    return sized(value, n, key, src, "joint")
