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

import casadi as ca
import numpy as np

from ..errors import FjdscWarning
from ..native import NativeError, compiler, native
from ..result import SolverStats
from .graph import loop_functions

#: Samples per compiled call (bounds are checked between calls).
CHUNK = 2000


_NOTICE_GIVEN = False


def sample_period_function(functions, controller, n: int, k: int, h: float, substeps: int, sym=ca.SX) -> ca.Function:
    """z_(k+1) from z_k = (x, x_c, ẋ_c, u), the sample time t_k [s] and the loop's numbers p.

    With ``sym=ca.MX`` the plant and the law stay calls (their code appears once in generated C);
    with ``ca.SX`` they are inlined (faster in CasADi's virtual machine).
    """
    s = controller.state_size
    z, t, p = sym.sym("z", k + 2 * s + n), sym.sym("t"), sym.sym("p", functions.p.size1())
    x, xc, dxc, u = z[:k], z[k : k + s], z[k + s : k + 2 * s], z[k + 2 * s :]
    dt = h / substeps
    for i in range(substeps):  # RK4 on the plant, u held
        ti = t + i * dt
        k1 = functions.plant(ti, x, u, p)
        k2 = functions.plant(ti + 0.5 * dt, x + 0.5 * dt * k1, u, p)
        k3 = functions.plant(ti + 0.5 * dt, x + 0.5 * dt * k2, u, p)
        k4 = functions.plant(ti + dt, x + dt * k3, u, p)
        x = x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    xc = xc + ca.DM(controller.advance_factors(h)) * dxc  # Controller.advance
    u_next, dxc_next = functions.law(t + h, ca.vertcat(x, xc), p)
    return ca.Function("fjdsc_period", [z, t, p], [ca.vertcat(x, xc, dxc_next, u_next)])


def _samples(period: ca.Function, sym=ca.MX) -> ca.Function:
    """(z_0, 1 x CHUNK sample times, p) -> z after each sample, p the same for every sample."""
    z, times, p = sym.sym("z", period.size1_in(0)), sym.sym("t", 1, CHUNK), sym.sym("p", period.size1_in(2))
    accumulated = period.mapaccum("fjdsc_samples_acc", CHUNK)(z, times, ca.repmat(p, 1, CHUNK))
    return ca.Function("fjdsc_samples", [z, times, p], [accumulated])


def chunk_runner(functions, controller, n: int, k: int, h: float, substeps: int):
    """A function (z_0, times of CHUNK sample starts, p) -> z after each of them, shape (CHUNK, len(z)).

    Native or not; built once per structure, period, substeps and filter factors (``functions.cache``).
    """
    key = ("samples", h, substeps, np.asarray(controller.advance_factors(h), dtype=float).tobytes(), compiler())
    if key not in functions.cache:
        functions.cache[key] = _new_chunk_runner(functions, controller, n, k, h, substeps)
    return functions.cache[key]


def _new_chunk_runner(functions, controller, n: int, k: int, h: float, substeps: int):
    global _NOTICE_GIVEN
    period = sample_period_function(functions, controller, n, k, h, substeps, ca.MX)
    try:
        fn = native(_samples(period), ("-O1",))
    except NativeError as e:
        if not _NOTICE_GIVEN:
            warnings.warn(f"sampled mode runs in CasADi's virtual machine (slower): {e}", FjdscWarning, stacklevel=5)
            _NOTICE_GIVEN = True
        vm = sample_period_function(functions, controller, n, k, h, substeps).mapaccum("fjdsc_samples", CHUNK)
        return lambda z0, times, p: np.array(vm(z0, times[None, :], p)).T
    z_in, times_in, p_in = fn.inputs
    (z_out,) = fn.outputs

    def run(z0: np.ndarray, times: np.ndarray, p: np.ndarray) -> np.ndarray:
        z_in[:], times_in[:], p_in[:] = z0, times, p
        fn()
        return z_out.reshape(CHUNK, len(z0)).copy()

    return run


def run_sampled_compiled(loop, x0: np.ndarray, options, progress):
    """The sampled-mode run, compiled; returns (kept times, states, u there, u at every sample, stats, diverged, message)."""
    controller, plant = loop.controller, loop.plant
    n, k, s = plant.n, plant.state_size, controller.state_size
    functions = loop_functions(plant, controller, loop.reference, loop.disturbance)
    h = 1.0 / options.sample_rate
    n_samples = int(round(options.duration * options.sample_rate))
    substeps = max(1, int(np.ceil(h / options.plant_substep - 1e-9)))
    stride = max(1, int(round(options.sample_rate / options.output_rate)))
    run_chunk = chunk_runner(functions, controller, n, k, h, substeps)

    start, cpu_start = time.perf_counter(), time.process_time()
    xc0 = controller.initial_state(0.0, *loop.inputs(0.0, x0))
    u0, dxc0 = (np.array(v).ravel() for v in functions.law(0.0, np.concatenate([x0, xc0]), functions.values))
    last = np.concatenate([x0, xc0, dxc0, u0])  # z = (x, x_c, ẋ_c, u) at the newest sample
    kept = [last[None, :]]  # z at the output samples (every `stride`-th), a block per chunk
    peak = np.abs(u0)  # |u| over every sample, not only the kept ones
    diverged, message = False, ""
    done = 0  # samples computed after the first
    with np.errstate(all="ignore"):
        while done < n_samples and not diverged:
            if time.perf_counter() - start > options.max_wall_time:
                diverged = True
                message = (f"stopped after {options.max_wall_time:g} s of wall time at t={done * h:.6g} s; "
                           "raise simulation.max_wall_time to go on")
                break
            times = (done + np.arange(CHUNK)) * h  # t_k of each period's start; the last chunk runs past the end
            out = run_chunk(last, times, functions.values)[: n_samples - done]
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
                peak = np.fmax(peak, np.nanmax(np.abs(out[:, k + 2 * s :]), axis=0))
                last = out[-1]
            done += len(out)
            if progress is not None:
                progress(done * h / options.duration)
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu_start
    z = np.vstack(kept)
    stats = SolverStats(method=f"sampled-rk4, compiled ({options.sample_rate:g} Hz, {substeps} substeps)",
                        steps=done + 1, nfev=4 * substeps * done, wall_time_s=wall, cpu_time_s=cpu,
                        message=message or "reached the end of the run")
    return np.arange(len(z)) * stride * h, z[:, : k + s], z[:, k + 2 * s :], peak[None, :], stats, diverged, message
