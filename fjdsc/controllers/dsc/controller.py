"""The adaptive dynamic surface controller of section 3, eqs. (9)-(38).

Internal state x_c = (α1, α2, θ̂1, θ̂2, θ̂3, θ̂4): the two first-order DSC
filters and the four parameter estimates. The law itself is ``dsc_law``
(``law.py``), written once: ``law`` and ``signals`` evaluate it with numpy and
Pinocchio's regressor; ``symbolic_signals`` evaluates the same lines on CasADi
SX with the regressor of the symbolic model, for the compiled engines
(``fjdsc.simulation.compiled``) and, as C, for ``step``
(``fjdsc.controllers.compiled``, the gains its input).
"""

from __future__ import annotations

import warnings
from dataclasses import fields
from functools import partial

import numpy as np

from fjdsc.controllers.base import (
    Controller,
    LawOutput,
    Measurement,
    ReferenceSample,
    StateBlock,
    block_slices,
)
from fjdsc.controllers.dsc.build import adaptive_dsc
from fjdsc.controllers.dsc.gains import DSCGains, ThetaHat
from fjdsc.controllers.dsc.law import (
    DSCSignals,
    GainValues,
    Projection,
    dsc_law,
    estimates_slice,
    schedule_value,
    state_blocks,
    state_parts,
)
from fjdsc.controllers.dsc.section import ControllerSection
from fjdsc.controllers.filtered import FilteredState
from fjdsc.controllers.ops import NUMPY, ArrayOps, casadi_ops
from fjdsc.controllers.plugin import ControllerType
from fjdsc.errors import ConfigError, FjdscWarning
from fjdsc.model.base_parameters import BaseParameters
from fjdsc.model.rigid import RigidModel
from fjdsc.reference import Reference

__all__ = ["AdaptiveDSC", "DSCSignals"]


def gain_values(gains: DSCGains, t, ops: ArrayOps = NUMPY) -> GainValues:
    """The gains at time t [s] (numeric or symbolic) in the namespace ``ops``."""
    return GainValues(*(
        ops.const(getattr(gains, f.name)) if f.name.startswith("tau")
        else schedule_value(getattr(gains, f.name), t, ops)
        for f in fields(gains)
    ))


class AdaptiveDSC(FilteredState, Controller):
    """Adaptive DSC of a flexible-joint arm with unknown D, C, G, K and J.

    Args:
        rigid: the arm's rigid model, used only for the structure of the regressor Y.
        base: its base-parameter set (θ1 is β over these columns).
        gains: Λ1..Λ4, τ1, τ2, Γ1..Γ4, η1..η4.
        theta_hat0: initial estimates θ̂1(0)..θ̂4(0).
        reference: the desired trajectory used when ``step`` is given none.
        projection: intervals (lower, upper) to project θ̂ onto (θ̂1..θ̂4 stacked, ±inf where unbounded), or None
            for the laws of eq. (38) as printed. A θ̂(0) outside them starts clipped into them
            (with an ``FjdscWarning``): the projection keeps θ̂ in an interval it starts in.
    """

    #: What the symbolic law never reads (the initial estimates; τ stacked for ``advance``, which the compiled
    #: sampled loop keys by its factors): runs differing only there share a compiled loop
    #: (``fjdsc.simulation.compiled.parameters``).
    graph_ignored = ("theta_hat0", "_tau")
    #: The numbers that are inputs of a compiled loop: the gains (and their values at t = 0 that the law reads
    #: when none is scheduled) and the projection's bounds; the model and the sizes are its structure.
    __parameters__ = ("gains", "_constant_gains", "projection")
    rigid: RigidModel  # always given (``Controller.rigid`` may be None)

    def __init__(
        self,
        rigid: RigidModel,
        base: BaseParameters,
        gains: DSCGains,
        theta_hat0: ThetaHat,
        reference: Reference | None = None,
        projection: Projection | None = None,
    ) -> None:
        self.rigid = rigid
        self.base = base
        self.n = n = rigid.n
        self.p = p = base.count
        self._check_gains(gains, n, p)
        self.gains = gains
        x0 = theta_hat0.stacked()
        if x0.shape != (p + 3 * n,):
            raise ConfigError(f"theta_hat0 must stack to {p + 3 * n} entries (p={p}, 3n={3 * n}), got {x0.shape[0]}")
        self.projection = projection = None if projection is None else Projection(*map(np.asarray, projection))
        self.theta_hat0 = theta_hat0 if projection is None else self._inside(projection, theta_hat0, n, p)
        self.state_size = sum(b.size for b in state_blocks(n, p))
        self._columns = np.asarray(base.columns)
        self._tau = np.concatenate([gains.tau1, gains.tau2])
        self._constant_gains = gain_values(gains, 0.0) if gains.is_constant else None
        self.step_parameters_vary = not gains.is_constant
        super().__init__(reference)

    @staticmethod
    def _inside(projection: Projection, theta_hat0: ThetaHat, n: int, p: int) -> ThetaHat:
        """θ̂(0) clipped into the projection's intervals, with a warning naming what was moved."""
        x0 = theta_hat0.stacked()
        if projection.lower.shape != x0.shape or projection.upper.shape != x0.shape:
            raise ConfigError(f"projection bounds must have {x0.size} entries (θ̂1..θ̂4 stacked), "
                              f"got {projection.lower.size} and {projection.upper.size}")
        outside = np.flatnonzero(~projection.contains(x0))
        if outside.size == 0:
            return theta_hat0
        estimates = [b for b in state_blocks(n, p) if b.estimate]
        where = {}
        for b, block in zip(estimates, block_slices(estimates).values()):
            entries = [str(int(i - block.start) + 1) for i in outside if block.start <= i < block.stop]
            if entries:
                where[b.name.replace("_hat", "")] = entries
        named = "; ".join(f"{k} entries {', '.join(v)}" for k, v in where.items())
        warnings.warn(f"theta_hat0 lies outside the projection intervals ({named}): it starts clipped into them",
                      FjdscWarning, stacklevel=4)
        th = projection.clip(x0)
        return ThetaHat(*(th[block] for block in block_slices(estimates).values()))

    def _check_gains(self, gains: DSCGains, n: int, p: int) -> None:
        """Sizes and signs of the gains (``DSCGains.check``)."""
        gains.check(n, p)

    # -- the law, numerically ------------------------------------------------------
    def _regressor(self, q: np.ndarray, dq: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """Y(q, q̇, v, a) over the base parameters, from Pinocchio (``RigidModel.regressor``)."""
        return self.rigid.regressor(q, dq, v, a).take(self._columns, axis=1)

    def gains_at(self, t: float) -> GainValues:
        """The gains at time t [s]."""
        return self._constant_gains if self._constant_gains is not None else gain_values(self.gains, t)

    def signals(self, t: float, x: np.ndarray, y: Measurement, ref: ReferenceSample) -> DSCSignals:
        """Eqs. (9)-(38) at time t [s], with every intermediate (new arrays)."""
        return dsc_law(NUMPY, self._regressor, self.gains_at(t), np.asarray(x, dtype=float), y, ref, self.n, self.p,
                       self.projection)

    def law(self, t: float, x: np.ndarray, y: Measurement, ref: ReferenceSample) -> LawOutput:
        s = self.signals(t, x, y, ref)
        return LawOutput(s.u, s.dx)

    # -- the law for step: its gains as the compiled step's input ------------------------
    def step_parameters(self, t: float) -> np.ndarray:
        """The gains at time t [s] stacked in ``GainValues`` order (``dsc.compiled.gain_layout``)."""
        from fjdsc.controllers.dsc.compiled import stacked_gains

        return stacked_gains(self.gains_at(t))

    def symbolic_step_signals(self, t, x, y, ref, parameters, symbolic_model) -> DSCSignals:
        """``symbolic_signals`` with the gains read from the SX column ``parameters`` (``step_parameters``)."""
        from fjdsc.controllers.dsc.compiled import split_gains

        return self.symbolic_signals(t, x, y, ref, symbolic_model, split_gains(parameters, self.n, self.p))

    # -- the law, symbolically -------------------------------------------------------
    def symbolic_gains(self, t) -> GainValues:
        """The gains at symbolic time t, as CasADi expressions."""
        return gain_values(self.gains, t, casadi_ops())

    def symbolic_signals(self, t, x, y, ref, symbolic_model, gains: GainValues | None = None) -> DSCSignals:
        """The same law on CasADi SX: t, x, y, ref symbolic, Y from ``symbolic_model`` (a ``SymbolicRigidModel``).

        ``gains``: the gains as SX, default ``symbolic_gains(t)``.
        """
        columns = self._columns

        def regressor(q, dq, v, a):  # Y as a linear map: Y @ β and Y.T @ r without forming Y
            return symbolic_model.base_regressor_map(q, dq, v, a, columns)

        g = self.symbolic_gains(t) if gains is None else gains
        return dsc_law(casadi_ops(), regressor, g, x, y, ref, self.n, self.p, self.projection)

    # -- sampled use ------------------------------------------------------------------
    def initial_state(self, t: float, y: Measurement, ref: ReferenceSample) -> np.ndarray:
        """x_c(t0) with α1(0) = ᾱ1(0) (eq. 12) and α2(0) = ᾱ2(0) (eq. 21)."""
        x = np.zeros(self.state_size)
        xc = state_parts(x, self.n, self.p)  # views of x
        x[estimates_slice(self.n, self.p)] = self.theta_hat0.stacked()
        xc.alpha1[:] = self.signals(t, x, y, ref).alpha1_bar  # ᾱ1 does not depend on α1, α2
        xc.alpha2[:] = self.signals(t, x, y, ref).alpha2_bar  # with α̇1 = 0 now
        return x

    def advance(self, x: np.ndarray, out: LawOutput, h: float) -> np.ndarray:
        """``FilteredState.advance`` (filters exactly, estimates by one Euler step), then the projection's clip."""
        return self.clipped(super().advance(x, out, h))

    def clipped(self, x, ops: ArrayOps = NUMPY):
        """x_c with the estimates clipped into the projection's intervals (x_c itself without projection).

        The sampled advance's Euler step may cross a bound within one period; the clip keeps θ̂ in.
        """
        if self.projection is None:
            return x
        theta = estimates_slice(self.n, self.p)
        return ops.concat([x[: theta.start], self.projection.clip(x[theta], ops)])

    def symbolic_clipped(self, x):
        """``clipped`` on CasADi SX/MX (the compiled sampled engine's advance)."""
        return self.clipped(x, casadi_ops())

    # -- views of the state ------------------------------------------------------
    def state_blocks(self) -> tuple[StateBlock, ...]:
        """x_c = (α1, α2, θ̂1, θ̂2, θ̂3, θ̂4): the filters of eqs. (12), (21) and the estimates of eq. (38)."""
        return state_blocks(self.n, self.p)

    def estimates(self, x: np.ndarray) -> np.ndarray:
        """θ̂1..θ̂4 stacked, from internal states x (shape (..., s)): x_c after α1, α2."""
        return x[..., estimates_slice(self.n, self.p)]

    def initial_estimates(self) -> np.ndarray:
        """θ̂1(0)..θ̂4(0) stacked."""
        return self.theta_hat0.stacked()

    # -- diagnostics: the Lyapunov function of eqs. (34)-(37) ---------------------------
    diagnostic_names = ("V1", "V2", "V3")

    def diagnostics(self, plant, reference, t: np.ndarray, y: np.ndarray, x: np.ndarray) -> np.ndarray:
        """V1, V2, V3 of eqs. (35)-(37) at every sample, shape (N, 3) (``dsc_lyapunov``).

        The true θ is (β of this controller's arm, diag(K⁻¹), diag(K), diag(J) of ``plant``).
        """
        from fjdsc.controllers.dsc.lyapunov import lyapunov_terms

        theta_true = np.concatenate([self.base.nominal, *plant.nominal_theta()])
        ref = np.hstack(reference.on_grid(t)).reshape(len(t), 3 * self.n)
        return lyapunov_terms(self, plant, theta_true, np.asarray(t, dtype=float), y, x, ref)

    def theta_hat(self, x: np.ndarray | None = None) -> ThetaHat:
        """θ̂1..θ̂4 in state x (default: the state of the last ``step``)."""
        xc = state_parts(self._x if x is None else x, self.n, self.p)
        return ThetaHat(xc.theta_hat1.copy(), xc.theta_hat2.copy(), xc.theta_hat3.copy(), xc.theta_hat4.copy())


#: ``controller.type: adaptive_dsc`` (the default): the paper's law.
TYPE = ControllerType("adaptive_dsc", ControllerSection, partial(adaptive_dsc, AdaptiveDSC), "paper", AdaptiveDSC)
