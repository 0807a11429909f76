"""The numbers of a closed loop as inputs of its compiled functions, and the key of its structure.

Each part of a loop (plant, reference, disturbance, controller) declares in ``__parameters__``
the attributes whose numbers are inputs of a compiled loop: ``FlexibleJointPlant`` its K and J,
``SinusoidReference`` its amplitude, frequency, phase, offset and start, ``SinusoidDisturbance``
its amplitude, frequency and phase, each controller its gains (and projection bounds). While
``graph.loop_functions`` traces a loop, each declared number it reads through ``ops.const`` becomes
an SX symbol, one entry of an input ``p`` of the compiled functions, instead of a constant baked
into them; a part's other numbers are constants of the graph. Two runs whose loops differ only in
declared numbers share one compiled loop (its graph, CVODES integrators with their Jacobians,
native code), each run giving its own ``p``.

Which loops may share is decided by ``walk``: the loop's objects (fjdsc's, and any that declares
``__parameters__``) are walked attribute by attribute; numpy arrays are the leaves, and each
constant of the trace is matched to its leaf. The key of a loop is the walk's shape (types,
attribute names, array shapes, scalars, aliasing), the fingerprint of each Pinocchio model met
(inertias, placements, joint types, gravity) and the values of every leaf that is NOT an input.
So a number the law uses without ``ops.const``, or does not declare, is part of the key, never a
stale constant: at worst the loop is built again. A constant the trace reads that is none of the
leaves (computed on the fly) makes the loop unshareable; it is then built for its run alone. A
part that declares nothing (a loop effect) keeps every array it holds as a possible input.

Attributes a law never reads may be named in the class attribute ``graph_ignored`` of
their object (``AdaptiveDSC.graph_ignored = ("theta_hat0",)``: the initial estimates are
initial state), so that they do not split the key.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np

_SCALARS = (bool, int, float, complex, str, bytes, type(None), np.generic)


@dataclass
class Walk:
    """What ``walk`` found.

    Attributes:
        shape: the walk's items (type names, attribute names, array shapes, scalars, aliases).
        leaves: the numpy arrays met, in order.
        paths: where each leaf was met (``plant.stiffness``, ``controller.gains.Lambda1.value``).
        index: ``id(leaf)`` -> its place in ``leaves``.
        scalar_ids: ids of the scalars met (their values are in ``shape``).
    """

    shape: list = field(default_factory=list)
    leaves: list = field(default_factory=list)
    paths: list = field(default_factory=list)
    index: dict = field(default_factory=dict)
    scalar_ids: set = field(default_factory=set)

    def shape_key(self) -> str:
        """A hash of the shape (not of the leaves' values)."""
        return hashlib.sha1(repr(self.shape).encode()).hexdigest()

    def fixed_digest(self, inputs: frozenset[int]) -> str:
        """A hash of the values of the leaves whose places are not in ``inputs``."""
        h = hashlib.sha1()
        for i, leaf in enumerate(self.leaves):
            if i not in inputs:
                h.update(np.ascontiguousarray(leaf).tobytes())
                h.update(b"|")
        return h.hexdigest()


def model_digest(model) -> str:
    """A hash of a Pinocchio model's dynamics: joint types and tree, placements, inertias, gravity, armature."""
    h = hashlib.sha1()
    h.update(repr([(j.shortname(), int(p)) for j, p in zip(model.joints, model.parents)]).encode())
    for placement, inertia in zip(model.jointPlacements, model.inertias):
        h.update(np.ascontiguousarray(placement.homogeneous).tobytes())
        h.update(np.ascontiguousarray(inertia.toDynamicParameters()).tobytes())
    for extra in (model.gravity.linear, model.armature, model.damping, model.friction):
        h.update(np.ascontiguousarray(extra).tobytes())
    return h.hexdigest()


def _walked(obj: Any) -> bool:
    """Whether ``walk`` goes into ``obj``'s attributes: an fjdsc object, or any that declares ``__parameters__``."""
    declares = hasattr(type(obj), "__parameters__")
    return hasattr(obj, "__dict__") and (type(obj).__module__.startswith("fjdsc") or declares)


def walk(root: Any) -> Walk:
    """Walk ``root`` (and what it holds): fjdsc objects and declared parts by attribute, containers by item,
    arrays as leaves."""
    import pinocchio as pin

    out = Walk()
    seen: dict[int, int] = {}  # id -> its index in the walk

    def visit(obj: Any, path: str) -> None:
        if isinstance(obj, _SCALARS):
            out.scalar_ids.add(id(obj))
            out.shape.append(("s", type(obj).__name__, repr(obj)))
            return
        if id(obj) in seen:
            out.shape.append(("alias", seen[id(obj)]))
            return
        seen[id(obj)] = len(seen)
        if isinstance(obj, np.ndarray):
            if obj.dtype.kind in "biuf":
                out.index[id(obj)] = len(out.leaves)
                out.leaves.append(obj)
                out.paths.append(path)
                out.shape.append(("a", obj.dtype.str, obj.shape))
            else:
                out.shape.append(("array", obj.dtype.str, obj.shape, repr(obj.tolist())))
        elif isinstance(obj, pin.Model):
            out.shape.append(("model", model_digest(obj)))
        elif isinstance(obj, (list, tuple)):
            out.shape.append(("seq", type(obj).__name__, len(obj)))
            for i, item in enumerate(obj):
                visit(item, f"{path}[{i}]")
        elif isinstance(obj, dict):
            keys = sorted(obj, key=repr)
            out.shape.append(("dict", tuple(map(repr, keys))))
            for key in keys:
                visit(obj[key], f"{path}[{key!r}]")
        elif _walked(obj):
            ignored = getattr(type(obj), "graph_ignored", ())
            names = sorted(k for k in vars(obj) if k not in ignored)
            out.shape.append(("obj", type(obj).__module__, type(obj).__qualname__, tuple(names)))
            for name in names:
                visit(vars(obj)[name], f"{path}.{name}")
        else:  # pinocchio Data, CasADi or ctypes objects: caches, not numbers of the law
            out.shape.append(("foreign", type(obj).__module__, type(obj).__qualname__))

    visit(root, "")
    return out


def undeclared_leaves(parts: tuple[Any, ...]) -> frozenset[int]:
    """Ids of the arrays of parts that declare ``__parameters__`` but do not list them there.

    A part (plant, reference, disturbance, controller) names in ``__parameters__`` the attributes whose
    numbers are inputs of a compiled loop (every array under them); its other arrays are baked into the graph
    as constants, their values part of the loop's key. A part that declares nothing keeps every array it holds
    as a possible input.
    """
    declared: set[int] = set()
    owned: set[int] = set()
    for part in parts:
        names = getattr(type(part), "__parameters__", None)
        if names is None:
            continue
        owned.update(map(id, walk(part).leaves))
        for name in names:
            declared.update(map(id, walk(getattr(part, name)).leaves))
    return frozenset(owned - declared)


class Recorder:
    """``ops.const`` while a loop is traced: a leaf becomes a symbol (an input), anything else a constant.

    With ``bake``, every number is a constant of the graph (nothing shared), as before loops were shared;
    the arrays in ``fixed`` (``undeclared_leaves``) are constants always.

    Attributes:
        symbols: the inputs' SX symbols, in order.
        leaf_places: the place in ``Walk.leaves`` of each input.
        shareable: False once a constant was read that is not a leaf nor a scalar of the walk.
    """

    def __init__(self, walked: Walk, bake: bool = False, fixed: frozenset[int] = frozenset()) -> None:
        self._walk = walked
        self._bake = bake
        self._fixed = fixed
        self._by_leaf: dict[int, ca.SX] = {}
        self.symbols: list[ca.SX] = []
        self.leaf_places: list[int] = []
        self.shareable = True

    def const(self, value: Any):
        """A symbol standing for ``value`` when it is a leaf of the walk; else ``ca.DM(value)``."""
        if id(value) in self._fixed and not self._bake:  # a declared structure's number: a constant, in the key
            return ca.DM(np.asarray(value, dtype=float))
        place = None if self._bake else self._walk.index.get(id(value))
        if place is None:
            if self._bake or id(value) not in self._walk.scalar_ids:
                self.shareable = False
            return ca.DM(np.asarray(value, dtype=float))
        if place not in self._by_leaf:
            dm = ca.DM(np.asarray(value, dtype=float))
            symbol = ca.SX.sym(f"p{len(self.symbols)}", dm.size1(), dm.size2())
            self._by_leaf[place] = symbol
            self.symbols.append(symbol)
            self.leaf_places.append(place)
        return self._by_leaf[place]

    def retraced(self, p: ca.MX) -> Callable[[Any], Any]:
        """``ops.const`` for a second trace of the loop's parts on MX symbols with the loop's ``p`` as ``p``: a
        number that the first trace made an input is its entries of ``p`` (reshaped), any other a constant
        (``ca.DM``), as in the first trace."""
        offsets = np.cumsum([0] + [s.numel() for s in self.symbols])
        index = {place: i for i, place in enumerate(self.leaf_places)}

        def const(value: Any):
            place = None if self._bake or id(value) in self._fixed else self._walk.index.get(id(value))
            i = index.get(place) if place is not None else None
            if i is None:
                return ca.DM(np.asarray(value, dtype=float))
            shape = self.symbols[i]
            return ca.reshape(p[int(offsets[i]) : int(offsets[i + 1])], shape.size1(), shape.size2())

        return const

    def parameter(self) -> ca.SX:
        """Every input stacked into one column (column-major within each), the loop's ``p``."""
        return ca.vertcat(*(ca.vec(s) for s in self.symbols)) if self.symbols else ca.SX(0, 1)


def values(walked: Walk, leaf_places: list[int]) -> np.ndarray:
    """This loop's ``p``: the leaves at ``leaf_places`` stacked as ``Recorder.parameter`` stacks their symbols."""
    if not leaf_places:
        return np.zeros(0)
    return np.concatenate([np.asarray(walked.leaves[i], dtype=float).ravel(order="F") for i in leaf_places])
