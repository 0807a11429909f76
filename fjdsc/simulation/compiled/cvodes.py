"""Continuous mode on SUNDIALS CVODES: the closed-loop graph integrated by CasADi's built-in CVODES.

CVODES (variable-order BDF, Newton iterations with the graph's exact Jacobian)
integrates ``fjdsc.simulation.compiled.graph``'s closed loop onto the output grid in two
calls of one integrator, each over half the run (the wall-time budget and the
bounds are checked after the first; each restart of the integrator costs steps,
and each integrator of another length costs building its Jacobian). A run that
leaves its bounds or fails stops and keeps what it computed, marked diverged:
a failed call is retraced in chunks of ``CHUNK`` seconds, and the failing chunk
output interval by output interval. An interrupt (Ctrl-C, SIGTERM) that CasADi reports as a
failed call is raised as ``KeyboardInterrupt`` (``fjdsc.simulation.interrupts``), never retraced.

Test hook: ``FJDSC_TEST_MARK_INTEGRATING`` names a file created just before each CVODES call, so
that a test can interrupt a run while it integrates.
"""

from __future__ import annotations

import ctypes
import functools
import os
import time
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from fjdsc.simulation import interrupts
from fjdsc.simulation.compiled.cache import DEFAULT_CACHE, LoopCache
from fjdsc.simulation.compiled.graph import (
    columns_as_rows,
    loop_functions,
    on_grid,
    torque_on_grid,
)
from fjdsc.simulation.loop import ClosedLoop, output_grid
from fjdsc.simulation.result import SolverStats

#: Simulated length of the chunks a failed call is retraced in [s].
CHUNK = 0.5
#: Most CVODES steps within one output interval: a loop needing more is crawling (likely unstable).
MAX_STEPS = 5000
#: CVODES linear solver of the Newton iterations.
LINEAR_SOLVER = "lapacklu"
_COUNTERS = {"nsteps": "steps", "nfevals": "nfev", "n_call_jacF": "njev", "nlinsetups": "nlu"}


@functools.cache
def _casadi_openblas() -> ctypes.CDLL | None:
    """The OpenBLAS that CasADi ships for its LAPACK (not numpy's), or None when there is none."""
    try:
        for path in sorted(Path(ca.__file__).parent.glob("libcasadi-tp-openblas.so*")):
            library = ctypes.CDLL(str(path))
            library.openblas_set_num_threads  # noqa: B018 - present, or AttributeError
            return library
    except (OSError, AttributeError):
        pass
    return None


def set_lapack_threads(threads: int | None) -> bool:
    """Run CasADi's LAPACK on ``threads`` threads (``LoopCache.lapack_threads``; None: leave it); True when set."""
    if threads is None:
        return False
    library = _casadi_openblas()
    if library is None:
        return False
    library.openblas_set_num_threads(int(threads))
    return True


def _integrator(functions, rtol: float, atol: float, max_step: float, times: np.ndarray,
                cache: LoopCache) -> ca.Function:
    """CVODES over local times ``times``; its parameter is (chunk start, the loop's p), see ``_parameter``.

    Built once per structure, tolerances and times, and kept in ``functions.cache`` (``LoopCache.kept``).
    """
    key = ("cvodes", rtol, atol, max_step, np.asarray(times, dtype=float).tobytes())
    return cache.kept(functions.cache, key, lambda: _new_integrator(functions, rtol, atol, max_step, times))


def _parameter(functions, start: float) -> np.ndarray:
    """The integrators' parameter: the chunk's start time [s], then the loop's numbers."""
    return np.concatenate([[start], functions.values])


def _new_integrator(functions, rtol: float, atol: float, max_step: float, times: np.ndarray) -> ca.Function:
    symbols: Any = ca.MX if functions.composed else ca.SX  # a composed loop is differentiated in MX (graph._composed)
    tau, start = symbols.sym("tau"), symbols.sym("t_start")
    ode = functions.rhs_in_y(start + tau, functions.y, functions.p)
    dae = {"x": functions.y, "p": ca.vertcat(start, functions.p), "t": tau, "ode": ode}
    opts: dict[str, Any] = {"reltol": rtol, "abstol": atol, "linear_solver": LINEAR_SOLVER, "max_num_steps": MAX_STEPS,
            "error_on_fail": False, "print_stats": False,
            "disable_internal_warnings": True, "show_eval_warnings": False}  # a failure is said once, by fjdsc
    if np.isfinite(max_step):
        opts["max_step_size"] = float(max_step)
    return ca.integrator("closed_loop", "cvodes", dae, 0.0, list(times), opts)


def run_cvodes(loop: ClosedLoop, x0: np.ndarray, options, progress, clock=time.perf_counter,
               cache: LoopCache = DEFAULT_CACHE):
    """The continuous-mode run on CVODES; returns (grid, states on it, u on it, stats, diverged, message).

    ``clock`` [s] is read for the wall-time budget ``options.max_wall_time`` and the stats' wall time;
    ``cache`` keeps the loop's functions and integrators.
    """
    functions = loop_functions(loop.plant, loop.controller, loop.reference, loop.disturbance, loop.effects_or_none,
                               cache)
    set_lapack_threads(cache.lapack_threads)
    y0 = np.concatenate([x0, loop.controller.initial_state(0.0, *loop.inputs(0.0, x0))])
    dt = 1.0 / options.output_rate
    grid = output_grid(options.duration, options.output_rate)
    per_chunk = max(1, int(round(CHUNK / dt)))
    counts = dict.fromkeys(_COUNTERS.values(), 0)
    states = [y0]
    diverged, message = False, ""
    start, cpu_start = clock(), time.process_time()
    i = 0  # index of the grid point reached
    mark = os.environ.get("FJDSC_TEST_MARK_INTEGRATING")

    def integrate(y, i, j, length: int = 0) -> tuple[np.ndarray, str]:
        """States at grid points i+1..j from state y at point i, and the failure ('' when none).

        On a uniform stretch of the grid the integrator covers ``max(length, j − i)`` output intervals
        (the outputs past j dropped), so that calls of one length share one integrator.
        """
        local = grid[i + 1 : j + 1] - grid[i]
        uniform = dt * np.arange(1, max(length, j - i) + 1)
        key = len(uniform) if np.allclose(local, uniform[: j - i], rtol=0.0, atol=1e-9 * dt) else tuple(local)
        times = uniform if isinstance(key, int) else local
        F = _integrator(functions, options.rtol, options.atol, options.max_step, times, cache)
        if mark:
            Path(mark).touch()
        try:
            with np.errstate(all="ignore"):
                out = columns_as_rows(F(x0=y, p=_parameter(functions, grid[i]))["xf"])[: j - i]
            failure = ""
        except RuntimeError as e:
            interrupts.check()  # CV_RHSFUNC_FAIL after Ctrl-C is the interrupt, not the loop's failure
            out, failure = np.zeros((0, len(y))), _cvodes_message(str(e))
        try:
            stats = F.stats()
        except RuntimeError:  # a call that failed before CVODES started has no statistics
            stats = {}
        for counter, name in _COUNTERS.items():
            counts[name] += int(stats.get(counter, 0))
        return out, failure

    def retrace(y, i, j, piece) -> tuple[list, str]:
        """States at points i+1..j from y at i in pieces of ``piece`` points; a failing piece point by point."""
        out: list[np.ndarray] = []
        k = i
        while k < j:
            m = min(k + piece, j)
            got: np.ndarray | list[np.ndarray]
            got, failure = integrate(out[-1] if out else y, k, m)
            if failure and m - k > 1:
                got, failure = retrace(out[-1] if out else y, k, m, 1)
            out.extend(got)
            k += len(got)
            if failure:
                return out, failure
        return out, ""

    half = (len(grid)) // 2  # output intervals per call: the run in two calls of one integrator
    while i < len(grid) - 1 and not diverged:
        j = min(i + half, len(grid) - 1)
        out, failure = integrate(states[-1], i, j, half)
        if failure:  # retrace in chunks, the failing chunk point by point, to keep what was computed before
            rows, failure = retrace(states[-1], i, j, per_chunk if j - i > per_chunk else 1)
            out = np.array(rows).reshape(-1, len(y0))
        plant_part = out[:, : loop.k]
        bad = (~np.all(np.isfinite(out), axis=1)
               | (np.max(np.abs(plant_part), axis=1, initial=0.0) > options.divergence_limit))
        if bad.any():
            out = out[: int(np.argmax(bad))]
            diverged = True
            message = f"state left |x| <= {options.divergence_limit:g} at t={grid[i + 1 + len(out)]:.6g} s"
        elif failure:
            diverged = True
            message = f"integrator failed at t={grid[i + len(out)]:.6g} s: {failure}"
        states.extend(out)
        i += len(out)
        if not diverged and clock() - start > options.max_wall_time:
            diverged = True
            message = (f"stopped after {options.max_wall_time:g} s of wall time at t={grid[i]:.6g} s: "
                       "the loop is likely unstable; raise simulation.max_wall_time to go on")
        if progress is not None:
            progress(grid[i] / options.duration)
    wall, cpu = clock() - start, time.process_time() - cpu_start
    grid, y = grid[: len(states)], np.array(states)
    with np.errstate(all="ignore"):
        u = torque_on_grid(functions, grid, y, cache.native_after)
        u_peaks = _refined_peaks(functions, grid, y, u, options, cache)
    stats = SolverStats(method="CVODES (BDF, exact Jacobian)", wall_time_s=wall, cpu_time_s=cpu,
                        message=message or "reached the end of the run", **counts)
    return grid, y, u, u_peaks, stats, diverged, message


#: Local maxima of |u| per joint whose four neighbouring output intervals are re-integrated finely, and how finely.
PEAK_INTERVALS, PEAK_REFINEMENT = 2, 50
#: A local maximum is a burst when |u| there exceeds both neighbours by this fraction of the joint's max |u|.
SHARP = 0.02


def _refined_peaks(functions, grid: np.ndarray, y: np.ndarray, u: np.ndarray, options,
                   cache: LoopCache) -> np.ndarray:
    """u [N.m] at ``PEAK_REFINEMENT`` points inside the output intervals next to each joint's largest |u|.

    A torque burst of the paper's loop lasts about a millisecond: the output grid alone
    under-reports its peak. Smooth torques (no sharp local maximum) are not refined. Each chosen interval is
    integrated again from its start onto a fine grid (same tolerances), and the law evaluated there.
    """
    if len(grid) < 2:
        return np.zeros((0, u.shape[1]))
    a = np.nan_to_num(np.abs(u), nan=-1.0)
    padded = np.vstack([np.full((1, a.shape[1]), -np.inf), a, np.full((1, a.shape[1]), -np.inf)])
    is_max = (a >= padded[:-2]) & (a >= padded[2:])  # local maxima of |u| on the grid, per joint,
    is_max &= np.minimum(a - padded[:-2], a - padded[2:]) > SHARP * np.max(a, axis=0)  # sharp ones (bursts)
    top = [i for j in range(a.shape[1])
           for i in sorted(np.flatnonzero(is_max[:, j]), key=lambda i: -a[i, j])[:PEAK_INTERVALS]]
    starts = sorted({int(i) + d for i in top for d in (-2, -1, 0, 1)} & set(range(len(grid) - 1)))
    out = []
    for i in starts:
        h = round(grid[i + 1] - grid[i], 12)
        fine_times = h * np.arange(1, PEAK_REFINEMENT + 1) / PEAK_REFINEMENT
        F = _integrator(functions, options.rtol, options.atol, options.max_step, fine_times, cache)
        try:
            fine = columns_as_rows(F(x0=y[i], p=_parameter(functions, grid[i]))["xf"])
        except RuntimeError:
            interrupts.check()
            continue
        out.append(on_grid(functions.torque, grid[i] + fine_times, fine, functions.values, functions.cache)[0])
    return np.vstack(out) if out else np.zeros((0, u.shape[1]))


def _cvodes_message(error: str) -> str:
    """The CVODES return flag in a CasADi error, e.g. ``CV_TOO_MUCH_WORK``, or the error's last line."""
    if 'CVode returned "' in error:
        flag = error.split('CVode returned "')[1].split('"')[0]
        if flag == "CV_TOO_MUCH_WORK":
            return f"{flag}, over {MAX_STEPS} steps within one output interval: the loop is likely unstable"
        return flag
    return error.strip().splitlines()[-1]
