"""The reference engine in Python: scipy's stiff solvers (continuous mode) and ``Controller.step`` (sampled).

- continuous: plant and controller states integrated together by scipy's BDF, Radau or LSODA on the
  law's numpy evaluation (``ClosedLoop.rhs``), the Jacobian by finite differences;
- sampled: ``Controller.step`` at each sample, the torque held, the plant by RK4 substeps
  (``fjdsc.plant.integrate_held``).
"""

from __future__ import annotations

import time

import numpy as np

from fjdsc.errors import FjdscError
from fjdsc.loop_effects import DelayLine, LoopEffects, Sensors
from fjdsc.plant import integrate_held
from fjdsc.simulation.loop import ClosedLoop, output_grid
from fjdsc.simulation.options import SimulationOptions
from fjdsc.simulation.record import Clock, Progress, record
from fjdsc.simulation.result import Result, SolverStats


def run_continuous(loop: ClosedLoop, x0: np.ndarray, options: SimulationOptions, progress: Progress | None,
                    clock: Clock) -> Result:
    import scipy.integrate

    y0 = np.concatenate([x0, loop.controller.initial_state(0.0, *loop.inputs(0.0, x0))])
    evaluations = 0  # right-hand sides, the finite-difference Jacobian's columns included

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        nonlocal evaluations
        evaluations += 1
        return loop.rhs(t, y)

    solver = getattr(scipy.integrate, options.method)(
        rhs, 0.0, y0, options.duration, rtol=options.rtol, atol=options.atol, max_step=options.max_step
    )
    ts, ys, interpolants = [0.0], [y0], []
    diverged, message = False, ""
    start, cpu_start = clock(), time.process_time()
    with np.errstate(all="ignore"):
        while solver.status == "running":
            step_message = solver.step()
            if solver.status == "failed":
                diverged, message = True, f"integrator failed at t={solver.t:.6g} s: {step_message}"
                break
            if loop.exceeded(solver.y[: loop.k], options.divergence_limit):
                diverged = True
                message = f"state left |x| <= {options.divergence_limit:g} at t={solver.t:.6g} s"
            elif clock() - start > options.max_wall_time:
                diverged = True
                message = (f"stopped after {options.max_wall_time:g} s of wall time at t={solver.t:.6g} s "
                           f"(step {solver.step_size:.3g} s): the loop is likely unstable; "
                           "raise simulation.max_wall_time to go on")
            ts.append(solver.t)
            ys.append(solver.y.copy())
            interpolants.append(solver.dense_output())
            if progress is not None:
                progress(solver.t / options.duration)
            if diverged:
                break
    wall, cpu = clock() - start, time.process_time() - cpu_start
    stats = SolverStats(
        method=options.method,
        steps=len(ts) - 1,
        nfev=evaluations,
        njev=solver.njev,
        nlu=solver.nlu,
        wall_time_s=wall,
        cpu_time_s=cpu,
        message=message or "reached the end of the run",
    )
    t_end = ts[-1]
    grid = output_grid(t_end, options.output_rate)
    if interpolants:
        dense = scipy.integrate.OdeSolution(np.array(ts), interpolants)
        y_grid = dense(grid).T
    else:
        y_grid = y0[None, :]
        grid = np.array([0.0])
    return record(loop, grid, y_grid, np.array(ts), np.array(ys), stats, diverged, message)


def run_sampled(loop: ClosedLoop, x0: np.ndarray, options: SimulationOptions, progress: Progress | None,
                 clock: Clock) -> Result:
    controller, plant = loop.controller, loop.plant
    controller.reset()
    h = 1.0 / options.sample_rate
    n_samples = int(round(options.duration * options.sample_rate))
    substeps = max(1, int(np.ceil(h / options.plant_substep - 1e-9)))
    dt = h / substeps
    stride = max(1, int(round(options.sample_rate / options.output_rate)))
    x = x0.copy()
    ts, ys, applied = [], [], []
    sensors, line = _sampled_effects(loop.effects, plant.n)
    diverged, message = False, ""
    start, cpu_start = clock(), time.process_time()
    nfev = 0
    with np.errstate(all="ignore"):
        for k in range(n_samples + 1):
            t = k * h
            try:
                measured = plant.split(x) if sensors is None else sensors.measure(x, k)
                u = controller.step(t, *measured, reference=loop.reference.sample(t))
            except FjdscError as e:
                diverged, message = True, f"controller failed at t={t:.6g} s: {e}"
                break
            if loop.effects.active:  # loop effects (fjdsc.loop_effects): delay line, then saturation
                u = loop.effects.applied(u if line is None else line.push(u))
                applied.append(u)
            ts.append(t)
            ys.append(np.concatenate([x, controller.state]))
            if k == n_samples:
                break
            def held(ti: float, xi: np.ndarray, u: np.ndarray = u) -> np.ndarray:  # u held over the period
                return plant.derivative(xi, u, loop.tau_ext(ti), t=ti)

            x = integrate_held(held, t, x, dt, substeps)
            nfev += 4 * substeps
            if loop.exceeded(x, options.divergence_limit):
                diverged = True
                message = f"state left |x| <= {options.divergence_limit:g} at t={t + h:.6g} s"
                break
            if k % 100 == 0:
                if progress is not None:
                    progress(t / options.duration)
                if clock() - start > options.max_wall_time:
                    diverged = True
                    message = (f"stopped after {options.max_wall_time:g} s of wall time at t={t + h:.6g} s; "
                               "raise simulation.max_wall_time to go on")
                    break
    wall, cpu = clock() - start, time.process_time() - cpu_start
    stats = SolverStats(
        method=f"sampled-rk4 ({options.sample_rate:g} Hz, {substeps} substeps)",
        steps=len(ts),
        nfev=nfev,
        wall_time_s=wall,
        cpu_time_s=cpu,
        message=message or "reached the end of the run",
    )
    step_t, step_y = np.array(ts), np.array(ys)
    keep = np.arange(0, len(ts), stride)
    u_all = np.array(applied).reshape(len(ts), plant.n) if loop.effects.active else None
    return record(loop, step_t[keep], step_y[keep], step_t, step_y, stats, diverged, message,
                   u=None if u_all is None else u_all[keep], u_steps=u_all)


def _sampled_effects(effects: LoopEffects, n: int) -> tuple[Sensors | None, DelayLine | None]:
    """The sensors (reset) and a fresh delay line of a sampled run's effects (None where off)."""
    if effects.sensors is not None:
        effects.sensors.reset()
    return effects.sensors, DelayLine(effects.delay, n) if effects.delay else None
