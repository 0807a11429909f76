"""The closed loop as one CasADi SX graph: plant, DSC law, reference and disturbance.

State ``y = (q, q̇, q_m, q̇_m, x_c)`` at time t:

- the reference and the disturbance as expressions of t: their own ``sample(t, ops)`` and
  ``disturbance(t, ops)`` evaluated on SX (any reference that implements it);
- the law: the package's one ``dsc_law``, evaluated on SX
  (``AdaptiveDSC.symbolic_signals``) with the regressor of the symbolic model;
- the plant, eqs. (1)-(2): ``FlexibleJointPlant.derivative`` evaluated on SX at time t with the rigid
  dynamics of the symbolic model (generated from the Pinocchio model, true inertial parameters; a
  ``PayloadPlant`` blends its payload's parameters in by w(t)).

CasADi differentiates the graph exactly (the integrator's Jacobian) and
evaluates it in its SX virtual machine: no C compiler is needed.

A reference or disturbance that is a table lookup on symbols (``Reference.tabled``: polynomial pieces, a
sampled disturbance) is traced as symbols instead, and each function is an MX composition of that SX core
and the lookup (``_composed``): SX differentiation would put a derivative call of the lookup, copying the
whole table, into the Jacobian once per direction (269 µs against 8 µs per Jacobian on 600 pieces).

The loop's numbers (K, J, the reference's and disturbance's, the law's gains) are an
input ``p`` of every function, not constants of the graph (``fjdsc.simulation.compiled.parameters``):
the functions of one structure are built once per thread and shared by every run of that
structure, each run with its own ``LoopFunctions.values``, in the ``LoopCache`` passed in; what is
built from them (integrators, mapped functions, native code) is kept in ``LoopFunctions.cache``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from types import SimpleNamespace
from typing import Any

import casadi as ca
import numpy as np

from fjdsc.controllers.base import CONSTANT_HOOK, Measurement, ReferenceSample
from fjdsc.errors import SimulationError
from fjdsc.model.symbolic import SymbolicRigidModel
from fjdsc.native import NativeError, compiler, native
from fjdsc.simulation.compiled.cache import DEFAULT_CACHE, LoopCache
from fjdsc.simulation.compiled.parameters import (
    Recorder,
    undeclared_leaves,
    values,
    walk,
)


def _dm(value) -> ca.DM:
    return ca.DM(np.asarray(value, dtype=float))


def symbolic_ops(const: Callable[[Any], Any] = _dm) -> SimpleNamespace:
    """The array operations on CasADi SX that the plant, references and disturbances are written against
    (the law's ``ArrayOps`` and ``cos``); numbers through ``const``."""
    return SimpleNamespace(concat=lambda parts: ca.vertcat(*parts), sin=ca.sin, cos=ca.cos, const=const,
                           where=ca.if_else)


def symbolic_reference(reference, t, ops: SimpleNamespace) -> ReferenceSample:
    """(q_d, q̇_d, q̈_d) at symbolic time t: the reference's own ``sample(t, ops)``."""
    try:
        return ReferenceSample(*reference.sample(t, ops))
    except TypeError as e:  # a sample(t) of numbers only
        raise SimulationError(f"the compiled engines need {type(reference).__name__}.sample(t, ops) on CasADi "
                              f"symbols ({e}); implement it, or use simulation.engine: scipy") from e


def symbolic_disturbance(disturbance, t, n: int, ops: SimpleNamespace):
    """τ_ext at symbolic time t [N.m]: the disturbance's own ``disturbance(t, ops)`` (zero without one)."""
    if disturbance is None:
        return ca.DM.zeros(n, 1)
    try:
        return disturbance(t, ops)
    except TypeError as e:
        raise SimulationError(f"the compiled engines need the disturbance {type(disturbance).__name__} as a "
                              f"function of (t, ops) on CasADi symbols ({e}); use simulation.engine: scipy") from e


@dataclass
class LoopFunctions:
    """The compiled pieces of one closed loop.

    Attributes:
        rhs: (t, y, p) -> ẏ, the closed loop's right-hand side.
        torque: (t, y, p) -> u [N.m], the law's motor torque.
        law: (t, y, p) -> (u, ẋ_c) with the plant state of y as measurement (a sampled loop's sample).
        plant: (t, x, u, p) -> ẋ, the plant alone (u held).
        t, y, p: the SX symbols of time, state and the loop's numbers (MX when ``composed``).
        signals: the law's intermediates as SX expressions of (t, y, p) (of the SX core's when ``composed``).
        sym: the symbolic rigid model.
        values: this run's p (the numbers of its plant, reference, disturbance and law).
        clip: (x_c, p) -> x_c with the estimates clipped into the projection's intervals (the sampled
            advance), or None without a projection.
        composed: True when the functions are MX compositions of an SX core and table lookups (a tabled
            reference or disturbance, ``Reference.tabled``): t, y, p are then MX symbols, and ``signals`` SX
            expressions of the core's symbols (the reference and disturbance as symbols r, w).
        rhs_y: ``rhs`` of a composed loop whose core is differentiable in y alone (``rhs_in_y``), else None.
        cache: what the engines build from these functions (shared by the runs of this structure).
    """

    rhs: ca.Function
    torque: ca.Function
    law: ca.Function
    plant: ca.Function
    t: Any  # ca.SX, or ca.MX when composed
    y: Any
    p: Any
    signals: object
    sym: SymbolicRigidModel
    values: np.ndarray
    clip: ca.Function | None = None
    composed: bool = False
    rhs_y: ca.Function | None = None
    cache: dict = field(default_factory=dict, repr=False)

    def rhs_in_y(self, t, y, p):
        """ẏ as an expression of t, y and p (symbols or numbers) to differentiate with respect to y (CVODES's
        Jacobian, the linearisation): ``rhs`` called, or for a composed loop ``rhs_y`` inlined.

        Inlined, CasADi differentiates through the composition (the derivative of a call of the whole rhs would
        seed its tables too: 2.7 ms a Jacobian on Panda's circle, a 14 MB work vector); ``rhs_y``'s core is
        differentiable in y alone, so its Jacobian has no columns for t, p and the tables (0.48 against 0.9 ms).
        Its derivatives with respect to t and p are therefore not those of ẏ.
        """
        if self.rhs_y is not None:
            return self.rhs_y.call([t, y, p], True, False)[0]
        return self.rhs(t, y, p)


@dataclass
class _Shared:
    """One structure's functions and which leaves of its walk are its inputs."""

    functions: LoopFunctions
    leaf_places: list[int]
    inputs: frozenset[int]
    fixed: str


def loop_functions(plant, controller, reference, disturbance, effects=None,
                   cache: LoopCache = DEFAULT_CACHE) -> LoopFunctions:
    """The closed loop's functions with this run's numbers as ``values``: built on first use of a structure.

    The loop effects' numbers (limits, encoder steps, filter gain, delay), the plant's friction and the
    nominal model of the law are baked into the graph; they are walked, so they are part of the sharing key.

    With ``effects`` (``fjdsc.loop_effects.LoopEffects``), ``rhs`` and ``torque`` give the plant the saturated
    torque; ``law`` stays the law's own command (a sampled loop applies the effects itself).

    ``cache`` keeps the loops of each structure and says whether they are shared (``LoopCache``).

    Raises:
        SimulationError: a controller without a symbolic form, or a reference or
            disturbance the graph does not know.
    """
    walked = walk((plant, controller, reference, disturbance, effects))
    key = walked.shape_key()
    loops = cache.loops()
    for entry in loops.get(key, []):
        if entry.fixed == walked.fixed_digest(entry.inputs):
            loops.move_to_end(key)
            return replace(entry.functions, values=values(walked, entry.leaf_places))
    functions, recorder = _build(plant, controller, reference, disturbance, effects, walked, bake=not cache.share)
    if recorder.shareable:
        inputs = frozenset(recorder.leaf_places)
        loops.setdefault(key, []).append(_Shared(functions, recorder.leaf_places, inputs, walked.fixed_digest(inputs)))
        loops.move_to_end(key)
        while len(loops) > cache.max_structures:
            loops.popitem(last=False)
    return functions


def _build(plant, controller, reference, disturbance, effects, walked, bake: bool) -> tuple[LoopFunctions, Recorder]:
    """Trace the loop with its numbers as symbols (``parameters.Recorder``) and build its functions.

    A tabled reference or disturbance (``Reference.tabled``) is traced as SX symbols r = (q_d, q̇_d, q̈_d) and
    w = τ_ext; the functions are then ``_composed`` in MX of that SX core and the table lookups.
    """
    if not controller.has_symbolic_law:
        raise SimulationError(f"{type(controller).__name__} has no symbolic law; use simulation.engine: scipy")
    n, k = plant.n, plant.state_size
    recorder = Recorder(walked, bake=bake,
                        fixed=undeclared_leaves((plant, controller, reference, disturbance, effects)))
    const = recorder.const
    ops = symbolic_ops(const)
    sym = SymbolicRigidModel(plant.rigid.model)
    t = ca.SX.sym("t")
    y = ca.SX.sym("y", k + controller.state_size)
    x, xc = y[:k], y[k:]
    meas = Measurement(x[:n], x[n : 2 * n], x[2 * n : 3 * n], x[3 * n : 4 * n])
    nominal = controller.rigid  # the model the law was sized from (not the plant's, under mismatch)
    law_sym = sym if nominal is None or nominal.model is plant.rigid.model else SymbolicRigidModel(nominal.model)
    tabled = _Tabled(reference, disturbance, n)
    token = CONSTANT_HOOK.set(const)
    try:
        ref = symbolic_reference(reference, t, ops)  # as an input r when tabled (its table still read into p)
        sig = controller.symbolic_signals(t, xc, meas, tabled.reference_or(ref), law_sym)
        xc_in = ca.SX.sym("xc", controller.state_size)
        clip = _clip_function(controller, xc_in)
    finally:
        CONSTANT_HOOK.reset(token)
    tau_ext = tabled.disturbance_or(symbolic_disturbance(disturbance, t, n, ops))
    u = sig.u if effects is None else effects.applied_symbolic(sig.u)  # loop effect: saturation
    xdot = plant.derivative(x, u, tau_ext, ops, sym, t)
    p = recorder.parameter()
    u_held = ca.SX.sym("u", n)
    x_plant = ca.SX.sym("x", k)
    traced = {"closed_loop": ([t, y], [ca.vertcat(xdot, sig.dx)]), "torque": ([t, y], [u]),
              "law": ([t, y], [sig.u, sig.dx]),
              "plant": ([t, x_plant, u_held], [plant.derivative(x_plant, u_held, tau_ext, ops, sym, t)])}
    symbols: tuple[Any, Any, Any] = (t, y, p)
    if tabled.any:
        built, symbols = _composed(traced, p, tabled, reference, disturbance, recorder)
    else:
        built = {name: ca.Function(name, [*inputs, p], outputs) for name, (inputs, outputs) in traced.items()}
    functions = LoopFunctions(
        rhs=built["closed_loop"], torque=built["torque"], law=built["law"], plant=built["plant"],
        t=symbols[0], y=symbols[1], p=symbols[2], signals=sig, sym=sym, values=values(walked, recorder.leaf_places),
        clip=None if clip is None else ca.Function("clip", [xc_in, p], [clip]),
        composed=tabled.any, rhs_y=built.get("closed_loop_y"),
    )
    return functions, recorder


class _Tabled:
    """Which of the loop's time functions are table lookups, and their SX stand-ins r (3n) and w (n)."""

    def __init__(self, reference, disturbance, n: int) -> None:
        self.reference = bool(getattr(reference, "tabled", False))
        self.disturbance = disturbance is not None and bool(getattr(disturbance, "tabled", False))
        self.any = self.reference or self.disturbance
        self.r = ca.SX.sym("r", 3 * n) if self.reference else ca.SX(0, 1)
        self.w = ca.SX.sym("w", n) if self.disturbance else ca.SX(0, 1)
        self.n = n

    def reference_or(self, sample: ReferenceSample) -> ReferenceSample:
        """r as (q_d, q̇_d, q̈_d) when the reference is tabled, else the traced ``sample``."""
        n, r = self.n, self.r
        return ReferenceSample(r[:n], r[n : 2 * n], r[2 * n :]) if self.reference else sample

    def disturbance_or(self, tau_ext):
        """w when the disturbance is tabled, else the traced τ_ext."""
        return self.w if self.disturbance else tau_ext


def _composed(traced: dict, p: ca.SX, tabled: _Tabled, reference, disturbance,
              recorder: Recorder) -> tuple[dict[str, ca.Function], tuple[ca.MX, ca.MX, ca.MX]]:
    """Each traced function as an MX composition ``f(inputs, p) = core(inputs, p, r(t, p), w(t, p))``.

    ``core`` is the traced SX function with r and w as inputs; r and w are the reference's and disturbance's
    own ``sample(t, ops)`` / ``disturbance(t, ops)`` traced again on MX (``Recorder.retraced``: their tables
    the same entries of p). CasADi's MX differentiation then drops the lookup's derivative, whose seeds are
    all zero (SX would call it once per direction, copying the table each time). The core reads only the
    entries of p it uses, and gives its forward derivatives through its own sparse SX Jacobian (``jac_penalty``
    0): on the paper arm's 600 pieces 3,107 instructions against 13,438 for 17 directions through the graph.
    Returns the functions and the MX symbols (t, y, p) of their inputs.
    """
    t_mx, p_mx = ca.MX.sym("t"), ca.MX.sym("p", p.numel())
    mx_ops = symbolic_ops(recorder.retraced(p_mx))
    r = ca.vertcat(*reference.sample(t_mx, mx_ops)) if tabled.reference else ca.MX(0, 1)
    w = disturbance(t_mx, mx_ops) if tabled.disturbance else ca.MX(0, 1)
    # the core takes only the entries of p it reads, not the tables: MX seeds every input of a call in its
    # derivative, and a zero seed of a table is a dense copy per evaluation
    read = ca.vertcat(*(ca.vec(out) for _, outputs in traced.values() for out in outputs))
    used = [int(i) for i in np.flatnonzero(ca.which_depends(read, p, 1, False))]
    shared: dict[int, ca.MX] = {}  # one MX symbol per SX input (y of rhs, torque and law)
    built = {}
    in_y = {"closed_loop_y": "closed_loop"}  # the rhs once more, its core differentiable in y alone
    for name, (inputs, outputs) in [*traced.items(), *((y_name, traced[of]) for y_name, of in in_y.items())]:
        options: dict[str, Any] = {"jac_penalty": 0}
        if name in in_y:
            options["is_diff_in"] = [False, True, False, False, False]
        core = ca.Function(f"{name}_core", [*inputs, p[used], tabled.r, tabled.w], outputs, options)
        outer = [t_mx] + [shared.setdefault(id(s), ca.MX.sym(f"i{len(shared)}", s.sparsity())) for s in inputs[1:]]
        out = ca.vertcat(*(ca.vec(o) for o in outputs))  # a lookup the function does not read is not called in it
        tables = [value if ca.depends_on(out, symbol) else ca.MX.zeros(value.sparsity())
                  for value, symbol in ((r, tabled.r), (w, tabled.w))]
        built[name] = ca.Function(name, [*outer, p_mx], core.call([*outer, p_mx[used], *tables]))
    y_sx = traced["closed_loop"][0][1]
    return built, (t_mx, shared[id(y_sx)], p_mx)


def _clip_function(controller, xc: ca.SX):
    """The controller's clip of x_c (``symbolic_clipped``) as an SX expression, or None when it has none.

    Traced with the loop's ``ops.const``, so the projection's bounds are inputs like the law's.
    """
    if controller.projection is None:
        return None
    return controller.symbolic_clipped(xc)


#: Columns per mapped call of a function of (t, y, p) on an output grid: p goes in once per call (CasADi's
#: ``reduce_in``), not once per column (a trajectory's table copied 4,001 times was most of a Cartesian run); the
#: construction of such a map grows faster than its columns (4,001: 4 s; 128: 0.05 s), hence chunks.
GRID_CHUNK = 128


def on_grid(function: ca.Function, t: np.ndarray, y: np.ndarray, p: np.ndarray | None = None,
            cache: dict | None = None) -> list[np.ndarray]:
    """A function of (t, y[, p]) evaluated at every row of (t, y), p the same for all, in mapped calls of
    ``GRID_CHUNK`` rows (one call without p); each output shape (N, m). ``cache`` keeps the mapped functions."""
    if len(t) == 0:
        return [np.zeros((0, function.size1_out(i))) for i in range(function.n_out())]
    count = len(t) if p is None else min(GRID_CHUNK, len(t))
    key = ("map", function.name(), count, p is not None)
    mapped = cache.get(key) if cache is not None else None
    if mapped is None:
        mapped = function.map(count) if p is None else _mapped(function, count)
        if cache is not None:
            cache[key] = mapped
    parts = []
    for start in range(0, len(t), count):
        rows = np.minimum(np.arange(start, start + count), len(t) - 1)  # the last chunk padded with its last row
        out = mapped(t[None, rows], y[rows].T, *(() if p is None else (p,)))
        out = out if isinstance(out, (list, tuple)) else [out]
        parts.append([columns_as_rows(o)[: len(t) - start] for o in out])
    return [np.vstack(columns) for columns in zip(*parts)]


def columns_as_rows(matrix: ca.DM) -> np.ndarray:
    """A CasADi matrix transposed into numpy, shape (columns, rows): one row per output time or sample.

    A dense matrix is read as its nonzeros (column-major), ~1.5x faster than ``np.array(matrix).T``.
    """
    if matrix.is_dense():
        return np.array(matrix.nonzeros(), dtype=float).reshape(matrix.size2(), matrix.size1())
    return np.array(matrix).T


def torque_on_grid(functions: LoopFunctions, t: np.ndarray, y: np.ndarray, native_after: int) -> np.ndarray:
    """u [N.m] at every row of (t, y), shape (N, n): native code once a structure has run ``native_after`` times
    on this grid length (a study), CasADi's mapped virtual machine before (or without a C compiler)."""
    chunk = min(GRID_CHUNK, len(t))
    uses_key, native_key = ("torque uses", len(t)), ("torque native", chunk, compiler())
    functions.cache[uses_key] = uses = functions.cache.get(uses_key, 0) + 1
    fn = functions.cache.get(native_key)
    if fn is None and uses >= native_after and len(t) and native_key[2] is not None:
        try:
            fn = native(_mapped_with_p(functions.torque, chunk), ("-O1",))
        except NativeError:
            fn = False
        functions.cache[native_key] = fn
    if not fn:
        return on_grid(functions.torque, t, y, functions.values, functions.cache)[0]
    t_in, y_in, p_in = fn.inputs
    p_in[:] = functions.values
    u = np.empty((len(t), functions.torque.size1_out(0)))
    for start in range(0, len(t), chunk):
        rows = np.minimum(np.arange(start, start + chunk), len(t) - 1)
        t_in[:], y_in[:] = t[rows], np.ascontiguousarray(y[rows]).ravel()
        fn()
        u[start : start + chunk] = fn.outputs[0].reshape(chunk, -1)[: len(t) - start]
    return u


def _mapped(function: ca.Function, count: int) -> ca.Function:
    """``function`` of (t, y, p) mapped over ``count`` columns of (t, y), p one column for all (``reduce_in``)."""
    return function.map(f"{function.name()}_map{count}", "serial", count, [2], [])


def _mapped_with_p(function: ca.Function, count: int) -> ca.Function:
    """(1 x N times, states as columns, p) -> outputs as columns: ``function`` mapped, p the same for every column."""
    t, y = ca.MX.sym("t", 1, count), ca.MX.sym("y", function.size1_in(1), count)
    p = ca.MX.sym("p", function.size1_in(2))
    return ca.Function(f"fjdsc_{function.name()}_grid", [t, y, p], [_mapped(function, count)(t, y, p)])
