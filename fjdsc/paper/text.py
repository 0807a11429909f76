"""Numbers as the report's text writes them: percentages and per-link lists."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def pct(x: float) -> str:
    """A fraction as a percentage with three significant digits."""
    return f"{100 * x:.3g} %"


def per_link(values: ArrayLike, fmt: str = "{:.3g}", unit: str = "") -> str:
    """``link 1: …, link 2: …`` for a per-joint vector."""
    suffix = f" {unit}" if unit else ""
    return ", ".join(f"link {j + 1}: {fmt.format(v)}{suffix}" for j, v in enumerate(np.asarray(values)))


def per_link_pct(ratios: ArrayLike) -> str:
    """``link 1: 1.2 %, link 2: 0.8 %``."""
    return ", ".join(f"link {j + 1}: {pct(v)}" for j, v in enumerate(np.asarray(ratios)))


def pair(values: ArrayLike, fmt: str = "{:.4g}") -> str:
    """``1.2 / 0.8``: a per-joint vector for a table cell headed per link (link 1 / link 2)."""
    return " / ".join(fmt.format(v) for v in np.asarray(values))


def pair_pct(values: ArrayLike) -> str:
    """``1.2 % / 0.8 %``: per-joint fractions as percentages for a table cell."""
    return " / ".join(f"{100 * v:.3g} %" for v in np.asarray(values))
