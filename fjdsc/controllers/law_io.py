"""What a control law takes and gives: the measurement, the reference sample, the torque and state rate, the
symbolic law's intermediates, and the named blocks of a controller's state."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NamedTuple, Protocol

import numpy as np

if TYPE_CHECKING:
    from fjdsc.controllers.ops import Array  # a numpy array, or a CasADi SX in the symbolic law

#: A CasADi SX expression (the symbolic law's inputs and outputs).
Symbolic = Any


class Signals(Protocol):
    """What ``symbolic_signals`` returns (a NamedTuple of the law's intermediates): at least u and ẋ_c."""

    @property
    def u(self) -> Symbolic: ...

    @property
    def dx(self) -> Symbolic: ...

class Measurement(NamedTuple):
    """What the controller measures (Assumption 1: the whole state), each of length n.

    Attributes:
        q: link positions [rad].
        dq: link velocities [rad/s].
        q_m: motor positions, reflected to the joint [rad].
        dq_m: motor velocities [rad/s].
    """

    q: Array
    dq: Array
    q_m: Array
    dq_m: Array


class ReferenceSample(NamedTuple):
    """q_d, q̇_d, q̈_d at one instant [rad, rad/s, rad/s^2]."""

    q_d: Array
    dq_d: Array
    ddq_d: Array


@dataclass(frozen=True)
class StateBlock:
    """A named block of a controller's internal state x_c, in the order the blocks are stacked.

    Attributes:
        name: the block's name, also the prefix of its ``timeseries.csv`` columns (``theta_hat2`` ->
            ``theta_hat2_1..size``).
        size: its number of entries.
        unit: the unit of its entries (e.g. ``rad``), or a description where they differ.
        estimate: whether it holds parameter estimates (written to the run files and metrics).
    """

    name: str
    size: int
    unit: str
    estimate: bool = False


def block_slices(blocks) -> dict[str, slice]:
    """Where each of ``blocks`` (``StateBlock``s, stacked in order) lies in the stacked vector, by name."""
    out, start = {}, 0
    for b in blocks:
        out[b.name] = slice(start, start + b.size)
        start += b.size
    return out


class LawOutput(NamedTuple):
    """The law at one instant: motor torque u [N.m] and the derivative of the internal state."""

    u: np.ndarray
    dx: np.ndarray
