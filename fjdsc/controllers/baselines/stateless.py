"""Controllers without internal state (the baselines' common base), each law written once.

A subclass writes ``torque(ops, dynamics, y, ref)`` against the array operations
numpy arrays and CasADi SX share (``fjdsc.controllers.ops``) and a ``Dynamics``
namespace (RNEA and gravity of the true rigid model), so the same lines give
``law`` (numpy, Pinocchio: the scipy engine, ``Controller.step``) and
``symbolic_signals`` (CasADi, the symbolic model: the compiled engines).
x_c is empty: ``initial_state`` and ``advance`` have nothing to do.
"""

from __future__ import annotations

from abc import abstractmethod
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

from fjdsc.controllers.base import Controller, LawOutput, Measurement, ReferenceSample
from fjdsc.controllers.ops import NUMPY, ArrayOps, casadi_ops
from fjdsc.errors import ConfigError, GainError
from fjdsc.model.rigid import RigidModel
from fjdsc.reference import Reference
from fjdsc.validation.arguments import per_joint

#: Link bandwidth ω [rad/s] and damping ζ of the baselines' error dynamics when the config gives none: the 20 rad/s
#: every example gives the DSC's ``gains: suggest`` (README, configs/ur5_fj.yaml), so that the laws are compared at
#: one bandwidth (at 10 rad/s singular_perturbation's errors were 1.5-3 times larger on the paper arm and UR5).
DEFAULT_BANDWIDTH = 20.0
DEFAULT_DAMPING = 1.0


class Dynamics(NamedTuple):
    """The rigid model's dynamics in one namespace.

    ``rnea(q, q̇, a)`` = D(q) a + C(q, q̇) q̇ + G(q), ``gravity(q)`` = G(q).
    """

    rnea: Callable[[Any, Any, Any], Any]
    gravity: Callable[[Any], Any]


class StatelessSignals(NamedTuple):
    """The law's output: u [N.m] and the (empty) derivative of x_c."""

    u: Any
    dx: Any


def gain_vector(value, n: int, name: str, unit: str) -> np.ndarray:
    """A gain given as one positive number or one per joint, as a length-n vector.

    Raises:
        GainError: naming the gain (key ``controller.gains.<name>``), what was expected and what came.
    """
    try:
        return per_joint(value, n, f"gain {name}", unit, positive=True)
    except ConfigError as e:
        raise GainError(str(e), gain=name, expected=e.expected, got=e.got) from None


def link_gains(n: int, bandwidth: float | None = None, damping: float | None = None,
               Kp=None, Kd=None) -> tuple[np.ndarray, np.ndarray]:
    """Kp [1/s^2], Kd [1/s] of ë + Kd ė + Kp e = 0: given, or Kp = ω², Kd = 2 ζ ω (critically damped at ζ = 1)."""
    w = DEFAULT_BANDWIDTH if bandwidth is None else bandwidth
    z = DEFAULT_DAMPING if damping is None else damping
    return (gain_vector(w * w if Kp is None else Kp, n, "Kp", "1/s^2"),
            gain_vector(2 * z * w if Kd is None else Kd, n, "Kd", "1/s"))


class StatelessController(Controller):
    """Base of the controllers whose law has no internal state: u = torque(y, ref)."""

    state_size = 0
    #: the names of the gain attributes (``gains_used``)
    GAIN_NAMES: tuple[str, ...] = ("Kp", "Kd")

    def __init__(self, rigid: RigidModel, reference: Reference | None = None) -> None:
        self.rigid = rigid
        self.n = rigid.n
        self._numeric = Dynamics(rigid.inverse_dynamics, rigid.gravity)
        super().__init__(reference)

    def gains_used(self) -> dict[str, list[float]]:
        """The gains as applied, per joint (for the run's resolved config)."""
        return {name: np.asarray(getattr(self, name), dtype=float).tolist() for name in self.GAIN_NAMES}

    @abstractmethod
    def torque(self, ops: ArrayOps, dynamics: Dynamics, y: Measurement, ref: ReferenceSample):
        """u [N.m] for measurement y and reference ref, in the namespace ``ops`` (numpy or CasADi)."""

    def law(self, t: float, x: np.ndarray, y: Measurement, ref: ReferenceSample) -> LawOutput:
        return LawOutput(np.asarray(self.torque(NUMPY, self._numeric, y, ref), dtype=float), np.zeros(0))

    def symbolic_signals(self, t, x, y, ref, symbolic_model) -> StatelessSignals:
        """The same law on CasADi SX, with the symbolic model's RNEA (true parameters)."""
        import casadi as ca

        zero = ca.DM.zeros(self.n, 1)
        dynamics = Dynamics(symbolic_model.rnea, lambda q: symbolic_model.rnea(q, zero, zero))
        return StatelessSignals(self.torque(casadi_ops(), dynamics, y, ref), ca.SX(0, 1))

    def initial_state(self, t: float, y: Measurement, ref: ReferenceSample) -> np.ndarray:
        return np.zeros(0)

    def advance_factors(self, h: float) -> np.ndarray:
        """f of ``advance(x) = x + f ẋ_c`` (the compiled sampled engine): empty."""
        return np.zeros(0)

    def advance(self, x: np.ndarray, out: LawOutput, h: float) -> np.ndarray:
        return x
