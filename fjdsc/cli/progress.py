"""A progress bar for long commands, on stderr and only on a terminal."""

from __future__ import annotations

import sys
from collections.abc import Callable


def run_description(options) -> str:
    """What a run is integrated by, for its progress line: the mode and the engine actually used.

    Args:
        options: the run's ``SimulationOptions``.
    """
    if options.mode == "sampled":
        how = "compiled loop, RK4" if options.engine == "cvodes" else "scipy engine, Controller.step, RK4"
        return f"sampled at {options.sample_rate:g} Hz, {how}"
    if options.engine == "cvodes":
        return "continuous, CVODES (BDF, exact Jacobian)"
    return f"continuous, scipy {options.method}"


def terminal_progress(label: str) -> Callable[[float], None] | None:
    """A one-line progress bar on stderr, or None when stderr is not a terminal.

    The returned callable takes the fraction of the work done, 0 to 1.
    """
    if not sys.stderr.isatty():
        return None
    state = {"last": -1}

    def update(fraction: float) -> None:
        pct = int(100 * min(max(fraction, 0.0), 1.0))
        if pct != state["last"]:
            state["last"] = pct
            bar = "#" * (pct // 4)
            sys.stderr.write(f"\r{label} [{bar:<25}] {pct:3d}%")
            if pct == 100:
                sys.stderr.write("\n")
            sys.stderr.flush()

    return update
