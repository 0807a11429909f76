"""How a run is integrated and recorded: ``SimulationOptions``, the one declaration of the options.

Each field says which values it takes in its metadata (``values``: the allowed strings, or
``POSITIVE``); the dataclass checks them, and the config schema builds its ``simulation``
section from the same fields (``fjdsc.config.schema.SimulationSection``).
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

from fjdsc.errors import SimulationError

MODES = ("continuous", "sampled")
ENGINES = ("cvodes", "scipy")
SOLVERS = ("BDF", "Radau", "LSODA")  # scipy.integrate's stiff solvers (imported when a scipy run starts)
#: The ``values`` of a number that must be > 0 (inf allowed where the field's default is inf-capable).
POSITIVE = "positive"
#: A positive number that may also be inf (no limit).
POSITIVE_OR_INF = "positive or inf"


def _option(default: Any, values: Any, what: str) -> Any:
    """A field with its default, the values it takes and its name in messages ("mode", "integrator", ...)."""
    return field(default=default, metadata={"values": values, "what": what})


@dataclass(frozen=True)
class SimulationOptions:
    """How a run is integrated and recorded.

    Attributes:
        duration: simulated time [s].
        mode: ``continuous`` (co-simulation) or ``sampled`` (``Controller.step`` at ``sample_rate``).
        engine: ``cvodes`` (the compiled closed loop) or ``scipy`` (the reference engine in Python).
        method: stiff integrator of the scipy engine in continuous mode: ``BDF``, ``Radau`` or ``LSODA``.
        rtol: relative tolerance of the integrator.
        atol: absolute tolerance of the integrator.
        max_step: largest integrator step [s].
        output_rate: rate of the recorded time series [Hz].
        sample_rate: control rate in sampled mode [Hz].
        plant_substep: largest RK4 step of the plant between samples [s].
        divergence_limit: a run whose |q|, |q̇|, |q_m| or |q̇_m| exceeds this [rad, rad/s] has diverged.
        max_wall_time: a run still going after this long [s] (continuous or sampled) stops, marked
            diverged (a loop going unstable makes the stiff integrator crawl); the cvodes engine
            checks it between chunks of 0.5 s simulated, and stops a chunk that needs more than
            5000 steps in one output interval by itself.
    """

    duration: float = _option(5.0, POSITIVE, "simulation duration")
    mode: str = _option("continuous", MODES, "simulation mode")
    engine: str = _option("cvodes", ENGINES, "simulation engine")
    method: str = _option("BDF", SOLVERS, "integrator")
    rtol: float = _option(1e-6, POSITIVE, "simulation rtol")
    atol: float = _option(1e-8, POSITIVE, "simulation atol")
    max_step: float = _option(np.inf, POSITIVE_OR_INF, "simulation max_step")
    output_rate: float = _option(1000.0, POSITIVE, "simulation output_rate")
    sample_rate: float = _option(1000.0, POSITIVE, "simulation sample_rate")
    plant_substep: float = _option(1e-4, POSITIVE, "simulation plant_substep")
    divergence_limit: float = _option(1e4, POSITIVE, "simulation divergence_limit")
    max_wall_time: float = _option(600.0, POSITIVE_OR_INF, "simulation max_wall_time")

    def __post_init__(self) -> None:
        for f in fields(self):
            value, allowed, what = getattr(self, f.name), f.metadata["values"], f.metadata["what"]
            if isinstance(allowed, tuple) and value not in allowed:
                raise SimulationError(f"{what} must be one of {', '.join(allowed)}, got '{value}'")
        for f in fields(self):
            if not isinstance(f.metadata["values"], tuple) and not getattr(self, f.name) > 0:
                raise SimulationError(f"{f.metadata['what']} must be positive, got {getattr(self, f.name)}")
