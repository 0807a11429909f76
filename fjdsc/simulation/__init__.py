"""Closed-loop runs of a controller on the flexible-joint plant.

Two modes share the controller's one law:

- ``continuous``: plant and controller states integrated together by a stiff
  solver: the paper's continuous-time loop, whose filters (τ = 1 ms) and gains
  make it stiff.
- ``sampled``: the law at a fixed rate, torque held between samples, the
  plant integrated between samples by fixed-step RK4.

Two engines run them:

- ``cvodes`` (default): the closed loop compiled into one CasADi graph
  (``fjdsc.simulation.compiled``); continuous mode on SUNDIALS CVODES with the exact
  Jacobian, sampled mode as a compiled loop over the samples.
- ``scipy``: the reference engine in Python: scipy's BDF, Radau or LSODA on
  the law's numpy evaluation, and sampled mode through ``Controller.step``.

A run that leaves its bounds, or whose integrator fails, stops and returns
what it computed, marked ``diverged``.

This module validates a run and dispatches it; the pieces are ``options`` (``SimulationOptions``),
``loop`` (``ClosedLoop``, ``output_grid``), ``scipy_engine``, ``compiled`` (the cvodes engine and its
``LoopCache``), ``record`` and ``result`` (``Result``).
"""

from __future__ import annotations

import time

import numpy as np

from fjdsc.controllers.base import Controller
from fjdsc.errors import SimulationError
from fjdsc.loop_effects import LoopEffects
from fjdsc.plant import FlexibleJointPlant
from fjdsc.reference import Reference
from fjdsc.simulation import interrupts
from fjdsc.simulation.compiled.cache import DEFAULT_CACHE, LoopCache
from fjdsc.simulation.loop import ClosedLoop, Disturbance, output_grid
from fjdsc.simulation.options import ENGINES, MODES, SimulationOptions
from fjdsc.simulation.record import Clock, Progress, record
from fjdsc.simulation.result import Result

__all__ = ["DEFAULT_CACHE", "ENGINES", "MODES", "Clock", "ClosedLoop", "Disturbance", "LoopCache", "Progress",
           "SimulationOptions", "output_grid", "simulate"]


_DEFAULT_OPTIONS = SimulationOptions()  # frozen: one shared default, as a default argument would be


@interrupts.kept()  # Ctrl-C / SIGTERM inside CasADi stays an interrupt, never a failed step
def simulate(
    plant: FlexibleJointPlant,
    controller: Controller,
    reference: Reference,
    x0: np.ndarray,
    options: SimulationOptions = _DEFAULT_OPTIONS,
    disturbance: Disturbance | None = None,
    progress: Progress | None = None,
    effects: LoopEffects | None = None,
    clock: Clock = time.perf_counter,
    cache: LoopCache = DEFAULT_CACHE,
) -> Result:
    """Run the closed loop from plant state x0 = (q, q̇, q_m, q̇_m) at t = 0.

    Args:
        plant: the flexible-joint arm.
        controller: the control law (its ``reference`` is not used; ``reference`` is).
        reference: the desired trajectory.
        x0: the initial plant state, length 4 n.
        options: integration and recording options.
        disturbance: link-side torque τ_ext(t) [N.m], or None.
        progress: called with the fraction of the run done, for progress bars.
        effects: torque limit, sensors and delay between law and plant (``fjdsc.loop_effects.LoopEffects``),
            or None; sensors and delay need sampled mode. ``Result.u`` is then the applied torque.
        clock: the wall clock [s] that the budget ``options.max_wall_time`` and ``stats.wall_time_s``
            are read from (a test passes a fake one).
        cache: the compiled loops the cvodes engine keeps and shares (``LoopCache``: its limits, whether
            runs share loops); ``DEFAULT_CACHE`` unless given.

    Returns:
        The run on the output grid; ``diverged`` is set when it stopped early.

    Raises:
        SimulationError: sensors or delay in continuous mode.
    """
    x0 = np.asarray(x0, dtype=float)
    if x0.shape != (plant.state_size,):
        raise SimulationError(f"initial state must have {plant.state_size} entries (q, dq, q_m, dq_m), got {x0.shape}")
    if effects is not None and effects.per_sample and options.mode != "sampled":
        raise SimulationError("sensors and delay act per sample: use simulation mode 'sampled'")
    loop = ClosedLoop(plant, controller, reference, disturbance, effects if effects is not None else LoopEffects())
    if options.engine == "scipy":
        from fjdsc.simulation.scipy_engine import run_continuous, run_sampled

        run = run_sampled if options.mode == "sampled" else run_continuous
        return run(loop, x0, options, progress, clock)
    if options.mode == "sampled":
        from fjdsc.simulation.compiled.sampled import (
            run_sampled_compiled as run_compiled,
        )
    else:
        from fjdsc.simulation.compiled.cvodes import run_cvodes as run_compiled
    grid, y, u, u_more, stats, diverged, message = run_compiled(loop, x0, options, progress, clock, cache)
    return record(loop, grid, y, grid, y, stats, diverged, message, u=u, u_steps=u_more)
