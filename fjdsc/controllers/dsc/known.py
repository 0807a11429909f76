"""The paper's DSC with the true parameters and adaptation off: what adaptation buys, and what it costs.

The law is ``dsc_law`` (eqs. 9-29) unchanged, with θ̂ = θ (the true β, K⁻¹, K, J)
and Γ1..Γ4 = 0, η1..η4 = 0 in eq. (38), so θ̂̇ = 0: the estimates are held at
the truth. The filters α1, α2 remain the controller's state.

Gains: ``controller.gains`` as for ``adaptive_dsc`` (its Γ and η are replaced by
0); left out, the suggested gains of ``fjdsc.controllers.dsc.tuning.suggest.suggest_gains`` (the same
procedure as ``fjdsc gains``), so the comparison with ``adaptive_dsc`` on
suggested gains differs only in adaptation.
"""

from __future__ import annotations

from dataclasses import fields, replace
from functools import partial
from typing import Any

import numpy as np

from fjdsc.controllers.base import StateBlock
from fjdsc.controllers.dsc.build import dsc_known
from fjdsc.controllers.dsc.controller import AdaptiveDSC
from fjdsc.controllers.dsc.gains import DSCGains, ThetaHat
from fjdsc.controllers.dsc.schedule import Constant
from fjdsc.controllers.dsc.section import DSCKnownSection
from fjdsc.controllers.plugin import ControllerType


def held_gains(gains: DSCGains) -> DSCGains:
    """The gains with every Γ and η replaced by 0 (θ̂̇ = 0 in eq. 38)."""
    zero: dict[str, Any] = {f.name: Constant(np.zeros_like(np.asarray(getattr(gains, f.name)(0.0), dtype=float)))
            for f in fields(gains) if f.name.startswith(("Gamma", "eta"))}
    return replace(gains, **zero)


class DSCKnown(AdaptiveDSC):
    """The DSC of ``AdaptiveDSC`` with θ̂ held at the true θ.

    Args:
        rigid: the arm's rigid model.
        base: its base parameters.
        gains: Λ1..Λ4, τ1, τ2 (checked as for the adaptive DSC; Γ and η are replaced by 0).
        theta_true: the true θ1..θ4.
        reference: the desired trajectory used when ``step`` is given none.
    """

    def __init__(self, rigid, base, gains: DSCGains, theta_true: ThetaHat, reference=None) -> None:
        gains.check(rigid.n, base.count)
        super().__init__(rigid, base, held_gains(gains), theta_true, reference)

    def _check_gains(self, gains: DSCGains, n: int, p: int) -> None:
        """Γ = η = 0 by design: the given gains were checked before they were held."""

    def state_blocks(self) -> tuple[StateBlock, ...]:
        """As the adaptive DSC, the held θ not counted as estimates."""
        return tuple(replace(b, estimate=False) for b in super().state_blocks())

    def estimates(self, x: np.ndarray) -> np.ndarray:
        """None: θ̂ is held at the truth."""
        return x[..., :0]

    def initial_estimates(self) -> np.ndarray:
        return np.zeros(0)


#: ``controller.type: dsc_known``: given the true model, shown for scale.
TYPE = ControllerType("dsc_known", DSCKnownSection, partial(dsc_known, DSCKnown), "model_based", DSCKnown)
