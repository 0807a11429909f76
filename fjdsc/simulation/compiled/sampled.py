"""Sampled mode compiled: the law at each sample, the torque held, the plant by RK4 substeps, all in one graph.

One sample period is one CasADi function of the carried state
``z = (x, x_c, ẋ_c, u)`` (plant state, controller state, and the law's last
output) and the sample time t_k:

1. the plant over [t_k, t_k + h] by ``substeps`` RK4 steps with u held (zero-order hold);
2. x_c advanced as ``Controller.advance`` does (filters exactly for the held input,
   estimates by one Euler step);
3. the law at t_k + h on the new measurement: the new u and ẋ_c.

This is what ``Controller.step`` in a loop does (the scipy engine's sampled
mode), compiled: ``mapaccum`` runs a chunk of samples in one call; between
chunks the run checks its bounds, and a non-finite torque stops it, keeping the
samples before. The chunk runs as native code (``fjdsc.native``: C generated
by CasADi, built once by the system compiler and cached) or, without a C
compiler, in CasADi's virtual machine after a one-line notice.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import casadi as ca
import numpy as np

from fjdsc.controllers.base import Measurement
from fjdsc.errors import FjdscWarning
from fjdsc.native import NativeError, compiler, native
from fjdsc.plant import integrate_held
from fjdsc.simulation.compiled.cache import DEFAULT_CACHE, LoopCache
from fjdsc.simulation.compiled.graph import loop_functions
from fjdsc.simulation.loop import ClosedLoop
from fjdsc.simulation.result import SolverStats

#: Samples per compiled call (bounds are checked between calls), fewer for a long carried state:
CHUNK = 2000
#: at most this many numbers of z per call's output (a delay line of 10^5 samples made 3 GB outputs).
CHUNK_VALUES = 1_000_000
#: Most plant substeps per sample written out in line by default (``LoopCache.unrolled_substeps``); more run as a
#: loop, so that generated C stays bounded.
UNROLLED_SUBSTEPS = 16


def sample_period_function(functions, controller, n: int, k: int, h: float, substeps: int, sym=ca.SX,
                           effects=None, unrolled_substeps: int = UNROLLED_SUBSTEPS) -> ca.Function:
    """z_(k+1) from z_k = (x, x_c, ẋ_c, u), the sample time t_k [s] and the loop's numbers p.

    With ``sym=ca.MX`` the plant and the law stay calls (their code appears once in generated C);
    with ``ca.SX`` they are inlined (faster in CasADi's virtual machine). With loop ``effects``
    (``fjdsc.loop_effects.LoopEffects``), z also carries the delay line and the velocity estimator, u is the
    applied torque, and with sensors the function takes the next sample's noise as a fourth input (after p).
    More than ``unrolled_substeps`` plant substeps per sample run as a loop (a fold) instead of in line.
    """
    s = controller.state_size
    c = effects.carried_size(n) if effects is not None else 0
    if substeps > unrolled_substeps:
        sym = ca.MX  # the substeps as a loop (a fold), not inlined
    z, t, p = sym.sym("z", k + 2 * s + n + c), sym.sym("t"), sym.sym("p", functions.p.size1())
    x, xc, dxc, u = z[:k], z[k : k + s], z[k + s : k + 2 * s], z[k + 2 * s : k + 2 * s + n]
    dt = h / substeps
    if substeps > unrolled_substeps:
        x = _substeps_folded(functions, k, n, dt, substeps)(x, t, u, p)
    else:  # RK4 on the plant, u held
        x = integrate_held(_held(functions, u, p), t, x, dt, substeps)
    xc = xc + ca.DM(controller.advance_factors(h)) * dxc  # Controller.advance
    if functions.clip is not None:  # the estimates kept in their projection intervals, as advance does
        xc = functions.clip(xc, p)
    if effects is None:
        u_next, dxc_next = functions.law(t + h, ca.vertcat(x, xc), p)
        return ca.Function("fjdsc_period", [z, t, p], [ca.vertcat(x, xc, dxc_next, u_next)])
    # loop effects (fjdsc.loop_effects): measured state -> law -> delay line -> saturation
    carried = z[k + 2 * s + n :]
    line, est = carried[: effects.delay * n], carried[effects.delay * n :]
    inputs, measured = [z, t, p], x
    if effects.sensors is not None:
        noise = sym.sym("noise", 4 * n)
        meas, est = effects.sensors.step(x, noise, est, ca)
        inputs, measured = [z, t, p, noise], ca.vertcat(*meas)
    command, dxc_next = functions.law(t + h, ca.vertcat(measured, xc), p)
    u_next, line = effects.delayed_symbolic(line, command, n)
    return ca.Function("fjdsc_period", inputs, [ca.vertcat(x, xc, dxc_next, u_next, line, est)])


def _held(functions, u, p):
    """ẋ = f(t, x) of the compiled plant with u held and the loop's numbers p."""
    return lambda t, x: functions.plant(t, x, u, p)


def _substeps_folded(functions, k: int, n: int, dt: float, substeps: int) -> ca.Function:
    """(x, t, u, p) -> x after ``substeps`` RK4 steps of dt [s] from t, as one CasADi fold: a loop in
    generated C whatever the count (inlined, 10^4 substeps of a 1 Hz loop made 26 MB of C)."""
    x, i, t = ca.MX.sym("x", k), ca.MX.sym("i"), ca.MX.sym("t")
    u, p = ca.MX.sym("u", n), ca.MX.sym("p", functions.p.size1())
    carried = ca.vertcat(x, i, t, u, p)  # the step's index i counts up exactly: t_i = t + i dt as unrolled
    step = ca.Function("fjdsc_rk4_step", [carried],
                       [ca.vertcat(integrate_held(_held(functions, u, p), t + i * dt, x, dt), i + 1, t, u, p)])
    xs, ts, us, ps = (ca.MX.sym(name, size)
                      for name, size in (("x", k), ("t", 1), ("u", n), ("p", functions.p.size1())))
    out = step.fold(substeps)(ca.vertcat(xs, 0, ts, us, ps))
    return ca.Function("fjdsc_substeps", [xs, ts, us, ps], [out[:k]])


def chunk_length(period: ca.Function) -> int:
    """Samples per call for a period function: ``CHUNK``, fewer when z is long (``CHUNK_VALUES``)."""
    return max(1, min(CHUNK, CHUNK_VALUES // max(1, period.size1_in(0))))


def _samples(period: ca.Function, sym=ca.MX) -> ca.Function:
    """(z_0, 1 x N sample times, p[, 4 n x N noise]) -> z after each sample, p the same for every sample
    (N = ``chunk_length(period)``)."""
    count = chunk_length(period)
    z, times, p = sym.sym("z", period.size1_in(0)), sym.sym("t", 1, count), sym.sym("p", period.size1_in(2))
    noise = [sym.sym("noise", period.size1_in(3), count)] if period.n_in() > 3 else []
    accumulated = period.mapaccum("fjdsc_samples_acc", count)(z, times, ca.repmat(p, 1, count), *noise)
    return ca.Function("fjdsc_samples", [z, times, p, *noise], [accumulated])


def chunk_runner(functions, controller, n: int, k: int, h: float, substeps: int, effects=None,
                 unrolled_substeps: int = UNROLLED_SUBSTEPS):
    """A function (z_0, times of N sample starts, p[, their next samples' noise, shape (N, 4 n)]) -> z after
    each of them, shape (N, len(z)); N is its ``count`` attribute (``chunk_length``).

    Native or not; built once per structure (effects included), period, substeps and filter factors
    (``functions.cache``).
    """
    key = ("samples", h, substeps, unrolled_substeps, np.asarray(controller.advance_factors(h), dtype=float).tobytes(),
           compiler())
    if key not in functions.cache:
        functions.cache[key] = _new_chunk_runner(functions, controller, n, k, h, substeps, effects, unrolled_substeps)
    return functions.cache[key]


def _new_chunk_runner(functions, controller, n: int, k: int, h: float, substeps: int, effects=None,
                      unrolled_substeps: int = UNROLLED_SUBSTEPS):
    period = sample_period_function(functions, controller, n, k, h, substeps, ca.MX, effects, unrolled_substeps)
    try:
        fn = native(_samples(period), ("-O1",))
    except NativeError as e:
        # once per calling line, as warnings go
        warnings.warn(f"sampled mode runs in CasADi's virtual machine (slower): {e}", FjdscWarning, stacklevel=5)
        vm_period = sample_period_function(functions, controller, n, k, h, substeps, ca.SX, effects, unrolled_substeps)
        vm = vm_period.mapaccum("fjdsc_samples", chunk_length(vm_period))

        def run_vm(z0: np.ndarray, times: np.ndarray, p: np.ndarray, *noise: np.ndarray) -> np.ndarray:
            return np.array(vm(z0, times[None, :], p, *(rows.T for rows in noise))).T

        return _ChunkRunner(run_vm, chunk_length(vm_period))
    z_in, times_in, p_in, *noise_in = fn.inputs
    (z_out,) = fn.outputs
    count = chunk_length(period)

    def run(z0: np.ndarray, times: np.ndarray, p: np.ndarray, *noise: np.ndarray) -> np.ndarray:
        z_in[:], times_in[:], p_in[:] = z0, times, p
        for buffer, rows in zip(noise_in, noise):
            buffer[:] = rows.ravel()  # column j of the (4 n, CHUNK) input: sample j's noise
        fn()
        return z_out.reshape(count, len(z0)).copy()

    return _ChunkRunner(run, count)


@dataclass(frozen=True)
class _ChunkRunner:
    """One chunk of samples: ``run(z0, times, p, *noise)`` -> z after each of its ``count`` samples."""

    run: Callable[..., np.ndarray]
    count: int

    def __call__(self, z0: np.ndarray, times: np.ndarray, p: np.ndarray, *noise: np.ndarray) -> np.ndarray:
        return self.run(z0, times, p, *noise)


def run_sampled_compiled(loop: ClosedLoop, x0: np.ndarray, options, progress, clock=time.perf_counter,
                         cache: LoopCache = DEFAULT_CACHE):
    """The sampled-mode run, compiled.

    Returns (kept times, states, u there, u at every sample, stats, diverged, message).

    ``clock`` [s] is read for the wall-time budget ``options.max_wall_time`` and the stats' wall time;
    ``cache`` keeps the loop's functions and its compiled chunks.
    """
    controller, plant = loop.controller, loop.plant
    n, k, s = plant.n, plant.state_size, controller.state_size
    effects = loop.effects_or_none
    functions = loop_functions(plant, controller, loop.reference, loop.disturbance, effects, cache)
    h = 1.0 / options.sample_rate
    n_samples = int(round(options.duration * options.sample_rate))
    substeps = max(1, int(np.ceil(h / options.plant_substep - 1e-9)))
    stride = max(1, int(round(options.sample_rate / options.output_rate)))
    run_chunk = chunk_runner(functions, controller, n, k, h, substeps, effects, cache.unrolled_substeps)
    sensors = effects.sensors if effects is not None else None

    start, cpu_start = clock(), time.process_time()
    if effects is None:
        xc0 = controller.initial_state(0.0, *loop.inputs(0.0, x0))
        u0, dxc0 = (np.array(v).ravel() for v in functions.law(0.0, np.concatenate([x0, xc0]), functions.values))
        last = np.concatenate([x0, xc0, dxc0, u0])  # z = (x, x_c, ẋ_c, u) at the newest sample
    else:
        last = _first_sample(loop, functions, effects, x0)  # z = (x, x_c, ẋ_c, u, delay line, estimator)
    kept = [last[None, :]]  # z at the output samples (every `stride`-th), a block per chunk
    peak = np.abs(last[k + 2 * s : k + 2 * s + n])  # |u| over every sample, not only the kept ones
    diverged, message = False, ""
    done = 0  # samples computed after the first
    with np.errstate(all="ignore"):
        while done < n_samples and not diverged:
            if clock() - start > options.max_wall_time:
                diverged = True
                message = (f"stopped after {options.max_wall_time:g} s of wall time at t={done * h:.6g} s; "
                           "raise simulation.max_wall_time to go on")
                break
            # t_k of each period's start; the last chunk runs past the end
            times = (done + np.arange(run_chunk.count)) * h
            noise = () if sensors is None else (sensors.noise_rows(done + 1, run_chunk.count),)  # samples done+1 ...
            out = run_chunk(last, times, functions.values, *noise)[: n_samples - done]
            x_part = out[:, :k]
            left = ~np.all(np.isfinite(x_part), axis=1) | (np.max(np.abs(x_part), axis=1) > options.divergence_limit)
            failed = ~np.all(np.isfinite(out[:, k:]), axis=1) & ~left
            bad = left | failed
            if bad.any():
                first = int(np.argmax(bad))
                t_bad = (done + first + 1) * h
                diverged = True
                if left[first]:
                    message = f"state left |x| <= {options.divergence_limit:g} at t={t_bad:.6g} s"
                else:
                    message = f"controller failed at t={t_bad:.6g} s: the control law gave a non-finite torque"
                out = out[:first]
            if len(out):
                kept.append(out[(-(done + 1)) % stride :: stride])  # global sample index done+1+j
                peak = np.fmax(peak, np.nanmax(np.abs(out[:, k + 2 * s : k + 2 * s + n]), axis=0))
                last = out[-1]
            done += len(out)
            if progress is not None:
                progress(done * h / options.duration)
    wall, cpu = clock() - start, time.process_time() - cpu_start
    z = np.vstack(kept)
    stats = SolverStats(method=f"sampled-rk4, compiled ({options.sample_rate:g} Hz, {substeps} substeps)",
                        steps=done + 1, nfev=4 * substeps * done, wall_time_s=wall, cpu_time_s=cpu,
                        message=message or "reached the end of the run")
    return (np.arange(len(z)) * stride * h, z[:, : k + s], z[:, k + 2 * s : k + 2 * s + n], peak[None, :], stats,
            diverged, message)


def _first_sample(loop, functions, effects, x0: np.ndarray) -> np.ndarray:
    """z at sample 0 under loop effects: the first measurement, the law on it, the delay line filled with its
    command."""
    sensors = effects.sensors
    if sensors is None:
        measured, est = x0, np.zeros(0)
    else:
        meas, est = sensors.start(x0, sensors.noise(0))
        measured = np.concatenate(meas)
    _, ref = loop.inputs(0.0, x0)
    xc0 = loop.controller.initial_state(0.0, Measurement(*np.split(measured, 4)), ref)
    command, dxc0 = (np.array(v).ravel() for v in functions.law(0.0, np.concatenate([measured, xc0]), functions.values))
    line = np.tile(command, effects.delay)
    return np.concatenate([x0, xc0, dxc0, effects.applied(command), line, est])
