"""The array operations a law is written against, so that its lines evaluate on numpy and on CasADi SX.

A law written once (the DSC's ``dsc_law``, the RBF network's ``rbf_law``, the
baselines' ``torque``) uses the operations numpy arrays and CasADi SX share
(``+ − * /`` elementwise, ``@``, ``.T``, slicing) plus the few in ``ArrayOps``:
``NUMPY`` evaluates it numerically (``Controller.step``, the scipy engine),
``casadi_ops()`` builds the symbolic graph that the compiled engines integrate
and that ``Controller.step`` runs as C.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

from fjdsc.controllers.base import CONSTANT_HOOK

Array = Any  # a numpy array or a CasADi SX column


class ArrayOps(NamedTuple):
    """What the law needs beyond arithmetic: joining vectors, sin, and a constant of the namespace."""

    concat: Callable[[list], Array]
    sin: Callable[[Array], Array]
    const: Callable[[Any], Array]  # a number or an array
    where: Callable[[Array, Array, Array], Array]  # elementwise: a where cond is true (nonzero), b elsewhere


NUMPY = ArrayOps(concat=np.concatenate, sin=np.sin, const=np.asarray, where=np.where)


def casadi_ops() -> ArrayOps:
    """The same operations on CasADi SX (imported on first use); constants as ``CONSTANT_HOOK`` says, when set."""
    import casadi as ca

    const = CONSTANT_HOOK.get() or (lambda v: ca.DM(np.asarray(v, dtype=float)))
    return ArrayOps(concat=lambda parts: ca.vertcat(*parts), sin=ca.sin, const=const, where=ca.if_else)
