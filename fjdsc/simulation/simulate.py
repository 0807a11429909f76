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
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from fjdsc.simulation import interrupts
from fjdsc.controllers.base import Controller, Measurement, ReferenceSample
from fjdsc.errors import FjdscError, SimulationError
from fjdsc.loop_effects import DelayLine, LoopEffects, Sensors
from fjdsc.plant import FlexibleJointPlant
from fjdsc.reference import Reference
from fjdsc.simulation.result import Result, SolverStats

_SOLVERS = ("BDF", "Radau", "LSODA")  # scipy.integrate's stiff solvers (imported when a scipy run starts)
MODES = ("continuous", "sampled")
ENGINES = ("cvodes", "scipy")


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

    duration: float = 5.0
    mode: str = "continuous"
    engine: str = "cvodes"
    method: str = "BDF"
    rtol: float = 1e-6
    atol: float = 1e-8
    max_step: float = np.inf
    output_rate: float = 1000.0
    sample_rate: float = 1000.0
    plant_substep: float = 1e-4
    divergence_limit: float = 1e4
    max_wall_time: float = 600.0

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise SimulationError(f"simulation mode must be one of {', '.join(MODES)}, got '{self.mode}'")
        if self.engine not in ENGINES:
            raise SimulationError(f"simulation engine must be one of {', '.join(ENGINES)}, got '{self.engine}'")
        if self.method not in _SOLVERS:
            raise SimulationError(f"integrator must be one of {', '.join(_SOLVERS)}, got '{self.method}'")
        for name in ("duration", "rtol", "atol", "max_step", "output_rate", "sample_rate", "plant_substep", "divergence_limit", "max_wall_time"):
            if not getattr(self, name) > 0:
                raise SimulationError(f"simulation {name} must be positive, got {getattr(self, name)}")


Disturbance = Callable[[float], np.ndarray]
Progress = Callable[[float], None]
#: A clock [s] read for the wall-time budget (``simulation.max_wall_time``) and the run's wall time.
Clock = Callable[[], float]


class _Loop:
    """The closed loop's pieces, with the right-hand side of the co-simulation."""

    def __init__(self, plant, controller, reference, disturbance, effects=None):
        self.plant, self.controller, self.reference, self.disturbance = plant, controller, reference, disturbance
        self.effects = effects if effects is not None else LoopEffects()  # loop effects (fjdsc.loop_effects), off by default
        self.k = plant.state_size
        self.zero = np.zeros(plant.n)
        self.evaluations = 0  # right-hand sides, the finite-difference Jacobian's columns included

    def inputs(self, t: float, x: np.ndarray) -> tuple[Measurement, ReferenceSample]:
        return Measurement(*self.plant.split(x)), ReferenceSample(*self.reference.sample(t))

    @property
    def effects_or_none(self) -> LoopEffects | None:
        """The loop effects when any is on, else None (the engines then build the ideal loop)."""
        return self.effects if self.effects.active else None

    def tau_ext(self, t: float) -> np.ndarray:
        return self.zero if self.disturbance is None else np.asarray(self.disturbance(t), dtype=float)

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        self.evaluations += 1
        x, xc = y[: self.k], y[self.k :]
        out = self.controller.law(t, xc, *self.inputs(t, x))
        u = self.effects.applied(out.u) if self.effects.active else out.u
        return np.concatenate((self.plant.derivative(x, u, self.tau_ext(t)), out.dx))

    def exceeded(self, x: np.ndarray, limit: float) -> bool:
        return not np.all(np.isfinite(x)) or bool(np.max(np.abs(x)) > limit)


@interrupts.kept()  # Ctrl-C / SIGTERM inside CasADi stays an interrupt, never a failed step
def simulate(
    plant: FlexibleJointPlant,
    controller: Controller,
    reference: Reference,
    x0: np.ndarray,
    options: SimulationOptions = SimulationOptions(),
    disturbance: Disturbance | None = None,
    progress: Progress | None = None,
    effects: LoopEffects | None = None,
    clock: Clock = time.perf_counter,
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
    loop = _Loop(plant, controller, reference, disturbance, effects)
    if options.engine == "scipy":
        run = _run_sampled if options.mode == "sampled" else _run_continuous
        return run(loop, x0, options, progress, clock)
    if options.mode == "sampled":
        from fjdsc.simulation.compiled.sampled import run_sampled_compiled as run_compiled
    else:
        from fjdsc.simulation.compiled.cvodes import run_cvodes as run_compiled
    grid, y, u, u_more, stats, diverged, message = run_compiled(loop, x0, options, progress, clock)
    return _result(loop, grid, y, grid, y, stats, diverged, message, u=u, u_steps=u_more)


def _run_continuous(loop: _Loop, x0: np.ndarray, options: SimulationOptions, progress: Progress | None,
                    clock: Clock) -> Result:
    import scipy.integrate

    y0 = np.concatenate([x0, loop.controller.initial_state(0.0, *loop.inputs(0.0, x0))])
    solver = getattr(scipy.integrate, options.method)(
        loop.rhs, 0.0, y0, options.duration, rtol=options.rtol, atol=options.atol, max_step=options.max_step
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
        nfev=loop.evaluations,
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
    return _result(loop, grid, y_grid, np.array(ts), np.array(ys), stats, diverged, message)


def _run_sampled(loop: _Loop, x0: np.ndarray, options: SimulationOptions, progress: Progress | None,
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
            for i in range(substeps):  # RK4 on the plant, u held (zero-order hold)
                ti = t + i * dt
                k1 = plant.derivative(x, u, loop.tau_ext(ti))
                k2 = plant.derivative(x + 0.5 * dt * k1, u, loop.tau_ext(ti + 0.5 * dt))
                k3 = plant.derivative(x + 0.5 * dt * k2, u, loop.tau_ext(ti + 0.5 * dt))
                k4 = plant.derivative(x + dt * k3, u, loop.tau_ext(ti + dt))
                x = x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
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
    return _result(loop, step_t[keep], step_y[keep], step_t, step_y, stats, diverged, message,
                   u=None if u_all is None else u_all[keep], u_steps=u_all)


def _sampled_effects(effects: LoopEffects, n: int) -> tuple[Sensors | None, DelayLine | None]:
    """The sensors (reset) and a fresh delay line of a sampled run's effects (None where off)."""
    if effects.sensors is not None:
        effects.sensors.reset()
    return effects.sensors, DelayLine(effects.delay, n) if effects.delay else None


def output_grid(t_end: float, rate: float) -> np.ndarray:
    """Times 0, 1/rate, 2/rate, ... up to t_end [s], and t_end itself."""
    n = int(np.floor(t_end * rate + 1e-9))
    grid = np.arange(n + 1) / rate
    if t_end - grid[-1] > 1e-12:
        grid = np.append(grid, t_end)
    return grid


def _torques(loop: _Loop, t: np.ndarray, y: np.ndarray) -> np.ndarray:
    k = loop.k
    u = np.array([loop.controller.law(ti, yi[k:], *loop.inputs(ti, yi[:k])).u for ti, yi in zip(t, y)])
    return loop.effects.applied(u) if loop.effects.active else u


def _result(loop, grid, y_grid, step_t, step_y, stats, diverged, message, u=None, u_steps=None) -> Result:
    """The Result of a run; u [N.m] on the grid and at other instants (solver steps) for the peak torque,
    from the law at each grid point and solver step when not given."""
    plant, k, n = loop.plant, loop.k, loop.plant.n
    with np.errstate(all="ignore"):
        u_steps = u_steps if u_steps is not None else _torques(loop, step_t, step_y)
        u = u if u is not None else _torques(loop, grid, y_grid)
    ref = _sampled(loop.reference.sample, grid, 3 * n)
    q, dq, q_m, dq_m = (y_grid[:, i * n : (i + 1) * n] for i in range(4))
    xc = y_grid[:, k:]
    peak = np.nanmax(np.abs(np.vstack([u, u_steps])), axis=0)
    return Result(
        joint_names=plant.rigid.joint_names,
        t=grid,
        q_d=ref[:, :n],
        dq_d=ref[:, n : 2 * n],
        q=q,
        dq=dq,
        q_m=q_m,
        dq_m=dq_m,
        u=u,
        spring_torque=plant.stiffness * (q_m - q),
        tau_ext=_sampled(lambda t: (loop.tau_ext(t),), grid, n) if loop.disturbance is not None else np.zeros((len(grid), n)),
        controller_state=xc,
        theta_hat=loop.controller.estimates(xc),
        estimate_blocks=loop.controller.estimate_blocks(),
        diagnostic_names=tuple(loop.controller.diagnostic_names),
        peak_abs_torque=peak,
        stats=stats,
        diverged=diverged,
        message=message,
    )


def _sampled(sample, grid: np.ndarray, width: int) -> np.ndarray:
    """Rows of ``np.concatenate(sample(t))`` for every t of the grid, shape (N, width).

    The sinusoids of fjdsc broadcast over a column of times in one call; anything else is sampled one time at a time.
    """
    try:
        parts = [np.asarray(v, dtype=float) for v in sample(grid[:, None])]
        out = np.hstack([np.broadcast_to(v, (len(grid), v.shape[-1])) for v in parts])
        if out.shape == (len(grid), width):
            return out
    except (ValueError, TypeError, IndexError):
        pass
    return np.array([np.concatenate(sample(t)) for t in grid]).reshape(len(grid), width)
