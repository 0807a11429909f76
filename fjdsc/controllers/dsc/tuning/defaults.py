"""The gain procedure's defaults (``fjdsc.controllers.dsc.tuning.suggest.suggest_gains``), defined once.

Kept apart from ``fjdsc.controllers.dsc.tuning.suggest`` so that ``fjdsc gains --help`` can state them without importing
numpy or Pinocchio; ``suggest_gains``, ``gains: {suggest: {}}`` in a config and the ``gains``
command's flags all take them from here.
"""

from __future__ import annotations

#: Smallest link bandwidth ω [rad/s] (Λ1), as every example in README.md and docs/ uses.
DEFAULT_BANDWIDTH = 20.0

#: Each option of the procedure and its default: the ratio ρ of the nested loops, the filter-lag
#: error budget (a fraction of the amplitude), the fastest adaptation mode's time constant [s],
#: the leakage's largest relative bias, and the largest move of an estimate within one adaptation
#: time (a fraction of its size).
SUGGEST_DEFAULTS: dict[str, float] = {
    "bandwidth": DEFAULT_BANDWIDTH,
    "ratio": 3.0,
    "error_budget": 0.005,
    "adaptation_time": 1.0,
    "leakage_bias": 0.01,
    "drift_fraction": 1.0,
}
