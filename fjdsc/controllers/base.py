"""The controller interface: a continuous-time law, and ``step`` for a user's sampled loop.

A controller has an internal state x_c (filters, estimates) and a law

    u, ẋ_c = law(t, x_c, measurement, reference)

The closed-loop co-simulation integrates x_c together with the plant; ``step``
holds the law between samples and advances x_c itself (``advance``). Both
modes evaluate the same law: ``step`` checks its inputs, stacks them in one
vector and hands them to ``_law_stacked``, which runs the C form of the
controller's symbolic law (``controllers.compiled.CompiledStep``) on it, or,
without one, unpacks it and calls ``law``.

A controller keeps state and scratch buffers: one controller per loop, not
shared between threads.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from contextvars import ContextVar
from typing import TYPE_CHECKING, Any

import numpy as np

from fjdsc.controllers.law_io import (  # the interface's data types, re-exported here
    LawOutput,
    Measurement,
    ReferenceSample,
    Signals,
    StateBlock,
    Symbolic,
    block_slices,
)
from fjdsc.errors import MeasurementError, SimulationError, quoted
from fjdsc.reference import Reference
from fjdsc.validation.runtime import Refused, real_array, real_number

#: While set, what the CasADi namespace of the laws does with a constant (``fjdsc.controllers.ops.casadi_ops().const``):
#: the compiled engines make each constant an input of the loop's graph (``fjdsc.simulation.compiled.parameters``).
CONSTANT_HOOK: ContextVar = ContextVar("fjdsc_constant_hook", default=None)

if TYPE_CHECKING:
    from fjdsc.controllers.dsc.law import Projection
    from fjdsc.model.rigid import RigidModel
    from fjdsc.model.symbolic import SymbolicRigidModel
    from fjdsc.plant import FlexibleJointPlant


__all__ = ["CONSTANT_HOOK", "Controller", "LawOutput", "Measurement", "ReferenceSample", "Signals", "StateBlock",
           "Symbolic", "block_slices"]

_INF = math.inf


class Controller(ABC):
    """Base of fjdsc's controllers: subclasses give ``initial_state``, ``law`` and ``advance``."""

    #: number of joints
    n: int
    #: length of the internal state x_c
    state_size: int
    #: where ``step`` stacks its checked inputs (length 7 n), or None for a fresh array each call
    _stack_buffer: np.ndarray | None = None
    #: the compiled law of ``step`` (``controllers.compiled.CompiledStep``): None before it is built, False without one
    _compiled: Any = None
    #: whether ``step_parameters`` changes with time (then the compiled step reads it at every step)
    step_parameters_vary: bool = False

    def __init__(self, reference: Reference | None = None) -> None:
        self.reference = reference
        self.reset()

    # -- what a controller defines ------------------------------------------
    @abstractmethod
    def initial_state(self, t: float, y: Measurement, ref: ReferenceSample) -> np.ndarray:
        """x_c(t0) for the first measurement (the filters start on their inputs)."""

    @abstractmethod
    def law(self, t: float, x: np.ndarray, y: Measurement, ref: ReferenceSample) -> LawOutput:
        """u and ẋ_c at time t [s] for internal state x, measurement y and reference ref."""

    @abstractmethod
    def advance(self, x: np.ndarray, out: LawOutput, h: float) -> np.ndarray:
        """x_c after a sample period h [s] with the law's inputs held (sampled use)."""

    def state_blocks(self) -> tuple[StateBlock, ...]:
        """The named blocks of x_c, stacked in this order (default: one block ``x_c``, none when stateless)."""
        return (StateBlock("x_c", self.state_size, "mixed"),) if self.state_size else ()

    def block(self, x: np.ndarray, name: str) -> np.ndarray:
        """The block ``name`` of internal states x (shape (..., s)), a view.

        Raises:
            KeyError: no block of that name (the message lists the controller's blocks).
        """
        slices = block_slices(self.state_blocks())
        if name not in slices:
            raise KeyError(f"{type(self).__name__} has no state block {name!r}; "
                           f"its blocks: {', '.join(slices) or 'none'}")
        return x[..., slices[name]]

    def estimate_blocks(self) -> tuple[StateBlock, ...]:
        """The blocks of x_c that hold parameter estimates, in stacking order."""
        return tuple(b for b in self.state_blocks() if b.estimate)

    def estimates(self, x: np.ndarray) -> np.ndarray:
        """The parameter estimates held in internal states x (shape (..., s)), the estimate blocks stacked."""
        parts = [self.block(x, b.name) for b in self.estimate_blocks()]
        return np.concatenate(parts, axis=-1) if parts else x[..., :0]

    def initial_estimates(self) -> np.ndarray:
        """The estimates the controller starts from (empty when it estimates nothing)."""
        return np.zeros(sum(b.size for b in self.estimate_blocks()))

    # -- diagnostics: what a controller computes about its own run -----------------
    #: names of the diagnostic series of ``diagnostics`` (e.g. the DSC's V1, V2, V3), in order
    diagnostic_names: tuple[str, ...] = ()

    def diagnostics(self, plant: FlexibleJointPlant, reference: Reference, t: np.ndarray, y: np.ndarray,
                    x: np.ndarray) -> np.ndarray | None:
        """The controller's own diagnostic series along a run, shape (N, len(diagnostic_names)), or None.

        Args:
            plant: the true plant the run was simulated on.
            reference: the run's desired trajectory.
            t: sample times [s], shape (N,).
            y: plant states (q, q̇, q_m, q̇_m) at those times, shape (N, 4n).
            x: internal states x_c at those times, shape (N, s).
        """
        return None

    # -- what the engines, ``experiment`` and ``compare`` call; the defaults say "none" ----------------
    #: attributes whose numbers are inputs of a compiled loop (``fjdsc.simulation.compiled.parameters``); none by
    #: default, so that every number of a controller defined elsewhere is a constant of its loop and part of the
    #: loop's key (never a stale constant of another run's loop)
    __parameters__: tuple[str, ...] = ()
    #: the rigid model the law was sized from (its symbolic twin evaluates ``symbolic_signals``), or None when the
    #: law uses no model (the compiled engines then use the plant's)
    rigid: RigidModel | None = None
    #: the intervals θ̂ is projected onto (``dsc.law.Projection``), or None: no clip of x_c
    projection: Projection | None = None
    #: attributes the symbolic law never reads: runs differing only there share a compiled loop
    #: (``fjdsc.simulation.compiled.parameters``)
    graph_ignored: tuple[str, ...] = ()

    @property
    def has_symbolic_law(self) -> bool:
        """Whether the controller writes its law on CasADi SX (overrides ``symbolic_signals``): then the compiled
        engines run it and ``step`` runs it as C; otherwise it runs on the scipy engine and ``step`` in numpy."""
        return type(self).symbolic_signals is not Controller.symbolic_signals

    def symbolic_signals(self, t: Symbolic, x: Symbolic, y: Measurement, ref: ReferenceSample,
                         symbolic_model: SymbolicRigidModel) -> Signals:
        """The law on CasADi SX, for the compiled engines: t [s], x_c, y and ref symbolic, the model's terms from
        ``symbolic_model``; the result has the torque ``u`` [N.m] and ``dx`` = ẋ_c (length ``state_size``).

        Raises:
            SimulationError: the controller has no symbolic law (the default): it runs on the scipy engine only.
        """
        raise SimulationError(f"{type(self).__name__} has no symbolic law; use simulation.engine: scipy")

    def symbolic_clipped(self, x: Symbolic) -> Symbolic:
        """x_c after the sampled advance, clipped as ``advance`` clips it (default: x_c itself), on CasADi SX."""
        return x

    def advance_factors(self, h: float) -> np.ndarray:
        """f with ``advance(x, out, h) = x + f ẋ_c`` over a sample period h [s] (the compiled sampled engine).

        Raises:
            SimulationError: the controller's ``advance`` is not of that form (the default).
        """
        raise SimulationError(f"{type(self).__name__} declares no advance factors; use simulation.engine: scipy")

    def gains_used(self) -> dict[str, Any]:
        """The gains as applied (written to the run's config), by name; default: none."""
        return {}

    # -- sampled use: the user's own loop -------------------------------------
    def reset(self) -> None:
        """Forget the internal state; the next ``step`` starts the controller afresh."""
        self._t: float | None = None
        self._x: np.ndarray | None = None
        self._last: LawOutput | None = None

    @property
    def time(self) -> float | None:
        """Time [s] of the last accepted ``step``, None before the first."""
        return self._t

    @property
    def state(self) -> np.ndarray | None:
        """A copy of the internal state x_c at the last accepted ``step``."""
        return None if self._x is None else self._x.copy()

    def step(
        self,
        t: float,
        q: np.ndarray,
        dq: np.ndarray,
        q_m: np.ndarray,
        dq_m: np.ndarray,
        reference: ReferenceSample | tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
    ) -> np.ndarray:
        """Motor torque for one sample of a fixed- or variable-rate loop.

        The first call starts the internal state on the measurement (``initial_state``);
        each later call first advances it over the elapsed time ``t − time`` with the
        previous sample's law held (``advance``), then evaluates the law at the new
        sample. Call it once per sample with the newest measurement, and hold the
        returned torque until the next call. ``reset()`` starts afresh.

        Args:
            t: time of the sample [s]; must increase strictly from call to call.
            q: measured link positions, length n [rad].
            dq: measured link velocities, length n [rad/s].
            q_m: measured motor positions reflected to the joints (motor angle / gear ratio),
                length n [rad].
            dq_m: measured motor velocities reflected to the joints, length n [rad/s].
            reference: (q_d, q̇_d, q̈_d) at t, each of length n [rad, rad/s, rad/s^2];
                default: the controller's own reference sampled at t.

        Returns:
            u, the motor torque per joint reflected to the joints [N.m] (motor torque × gear
            ratio), to hold until the next sample. A new array, yours to keep.

        Raises:
            MeasurementError: an input that is not n real numbers (text, bools, complex, objects,
                another shape), a NaN or infinite value, a time that does not increase, no
                reference, or a law that gives a non-finite torque. The
                internal state (``time``, ``state``) is then left unchanged, so the loop may
                skip the sample and call again with the next one.
        """
        last = self._t
        if type(t) is not float or last is None or not last < t < _INF or t - last == _INF:  # else: a later finite t
            t = self._checked_time(t)
        s = self._checked_stack(t, q, dq, q_m, dq_m, reference)
        if self._t is None or self._x is None or self._last is None:  # the first call (all three are set together)
            n = self.n
            y = Measurement(*(s[i * n : (i + 1) * n].copy() for i in range(4)))
            ref = ReferenceSample(*(s[i * n : (i + 1) * n].copy() for i in range(4, 7)))
            x = self.initial_state(t, y, ref)
        else:
            x = self.advance(self._x, self._last, t - self._t)
        out = self._law_stacked(t, x, s)
        if not (_all_finite(out.u) and _all_finite(out.dx)):  # (a non-finite x_c makes ẋ_c non-finite)
            raise MeasurementError(f"the control law gave a non-finite torque at t={t} s; state left unchanged",
                                   name="t")
        self._t, self._x, self._last = t, x, out
        return out.u.copy()

    # -- the compiled step -----------------------------------------------------
    def step_parameters(self, t: float) -> np.ndarray:
        """The numbers of the law that its compiled step takes as an input at time t [s], stacked (default: none).

        ``symbolic_step_signals`` reads them from its ``parameters``; the others are constants of the C.
        """
        return np.zeros(0)

    def symbolic_step_signals(self, t, x, y, ref, parameters, symbolic_model):
        """The law on CasADi SX for the compiled step, ``step_parameters`` given as the SX column ``parameters``.

        Default: ``symbolic_signals`` (a controller with no step parameters).
        """
        return self.symbolic_signals(t, x, y, ref, symbolic_model)

    def compile_step(self) -> bool:
        """Build the C form of the law that ``step`` uses (otherwise built at the first ``step``).

        Returns:
            True when ``step`` runs the compiled law; False when it evaluates ``law`` with numpy (no symbolic
            law, or no C compiler).
        """
        if self._compiled is None:
            from fjdsc.controllers.compiled import CompiledStep

            self._compiled = CompiledStep.build(self) or False
            if self._compiled:
                self._stack_buffer = self._compiled.stack
        return bool(self._compiled)

    def _law_stacked(self, t: float, x: np.ndarray, s: np.ndarray) -> LawOutput:
        """``law`` for the checked inputs stacked as s = (q, q̇, q_m, q̇_m, q_d, q̇_d, q̈_d): compiled when it can be."""
        if self._compiled is None:
            self.compile_step()
        if self._compiled:
            return self._compiled(t, x, s)
        n = self.n
        y = Measurement(*(s[i * n : (i + 1) * n] for i in range(4)))
        ref = ReferenceSample(*(s[i * n : (i + 1) * n] for i in range(4, 7)))
        return self.law(t, x, y, ref)

    def _checked_time(self, t) -> float:
        """t as a float [s]: a finite real number (not a bool, text or array), after the last accepted one."""
        if type(t) is not float:
            try:
                t = real_number(t)
            except Refused as e:
                raise MeasurementError(f"time t must be a finite real number [s], got {e.reason}", name="t") from None
        if not math.isfinite(t):
            raise MeasurementError(f"time t must be a finite real number [s], got {t}", name="t")
        if self._t is not None:
            h = t - self._t
            if not h > 0.0:
                raise MeasurementError(f"time must increase: got t={t} s after t={self._t} s", name="t")
            if math.isinf(h):
                raise MeasurementError(f"time t={t} s is too far from the last t={self._t} s (the step overflows)",
                                       name="t")
        return t

    def _checked_stack(self, t: float, q, dq, q_m, dq_m, reference) -> np.ndarray:
        """The inputs of ``step`` checked and stacked as (q, q̇, q_m, q̇_m, q_d, q̇_d, q̈_d).

        The fast path takes float64 numpy arrays of length n (exact ``np.ndarray``, ``casting="no"``);
        anything else, or a non-finite stack, is checked again one input at a time, strictly
        (``fjdsc.validation.runtime``), to accept it as float64 or to name the faulty one.
        """
        if reference is None:
            if self.reference is None:
                raise MeasurementError(
                    "no reference: pass reference=(q_d, dq_d, ddq_d) or build the controller with one",
                    name="reference")
            reference = self.reference.sample(t)
        elif not (isinstance(reference, (tuple, list)) or (isinstance(reference, np.ndarray) and reference.ndim == 2)) \
                or len(reference) != 3:
            got = f"{len(reference)} items" if isinstance(reference, (tuple, list, np.ndarray)) else quoted(reference)
            raise MeasurementError(f"reference must be a tuple (q_d, dq_d, ddq_d) of 3 arrays of shape ({self.n},), "
                                   f"got {got}", name="reference")
        q_d, dq_d, ddq_d = reference
        values = (q, dq, q_m, dq_m, q_d, dq_d, ddq_d)
        n, A = self.n, np.ndarray
        if not (type(q) is A and type(dq) is A and type(q_m) is A and type(dq_m) is A
                and type(q_d) is A and type(dq_d) is A and type(ddq_d) is A):
            return self._checked_slowly(values)
        try:  # lengths here; casting="no" refuses every dtype but float64 (ints and float32 go the slow way)
            if (len(q) != n or len(dq) != n or len(q_m) != n or len(dq_m) != n
                    or len(q_d) != n or len(dq_d) != n or len(ddq_d) != n):
                return self._checked_slowly(values)
            if self._stack_buffer is None:
                s = np.concatenate(values, dtype=float, casting="no")
            else:
                s = np.concatenate(values, out=self._stack_buffer, casting="no")
        except (TypeError, ValueError):
            return self._checked_slowly(values)
        if not np.isfinite(s).all():  # not a·a: a measurement of 1e300 must not raise an overflow warning
            return self._checked_slowly(values)
        return s

    def _checked_slowly(self, values) -> np.ndarray:
        names = ("q", "dq", "q_m", "dq_m", "reference q_d", "reference dq_d", "reference ddq_d")
        return np.concatenate([self._checked_vector(name, value) for name, value in zip(names, values)])

    def _checked_vector(self, name: str, value) -> np.ndarray:
        try:
            return real_array(value, (self.n,))
        except Refused as e:
            raise MeasurementError(f"{name} must be {self.n} finite real numbers, one per joint (shape ({self.n},), "
                                   f"float or integer dtype), got {e.reason}", name=name) from None


def _all_finite(a: np.ndarray) -> bool:
    """True when every entry of a float vector is finite (a·a is NaN or inf otherwise): for the law's outputs,
    where an entry beyond 1e154 (an overflow warning in a·a) is a diverging law anyway."""
    v = float(a @ a)
    return v - v == 0.0 or bool(np.isfinite(a).all())  # inf − inf and NaN − NaN are NaN; an overflow is rechecked
