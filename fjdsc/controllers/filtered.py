"""What the DSC-shaped controllers share: x_c = (α1, α2, states integrated by Euler), advanced with the law held.

Both the adaptive DSC and the RBF-NN backstepping start x_c with the two
first-order filters of eqs. (12) and (21), time constants τ1, τ2, followed by
estimates (or network weights) that a sampled loop advances by one Euler step.
``FilteredState`` gives their sampled ``advance``.
"""

from __future__ import annotations

import numpy as np

from fjdsc.controllers.base import LawOutput


class FilteredState:
    """``advance`` of an x_c whose first 2n entries are the filters α1, α2 (``self._tau`` = (τ1, τ2) [s])."""

    n: int
    state_size: int
    _tau: np.ndarray
    _advance_h: float | None = None

    def advance_factors(self, h: float) -> np.ndarray:
        """f with ``advance(x) = x + f ẋ_c`` over a period h [s]: τ (1 − e^(−h/τ)) for the filters, h for the rest."""
        return np.concatenate([self._tau * (-np.expm1(-h / self._tau)), np.full(self.state_size - 2 * self.n, h)])

    def advance(self, x: np.ndarray, out: LawOutput, h: float) -> np.ndarray:
        """Filters exactly (ᾱ held: α ← α + τ α̇ (1 − e^(−h/τ))), the other states by one Euler step.

        A period within 1e-9 of the previous one reuses its factors: a fixed-rate loop's
        ``t_k − t_(k−1)`` differs from its period only by the round-off of t.
        """
        if self._advance_h is None or abs(h - self._advance_h) > 1e-9 * self._advance_h:
            self._advance_scale = self.advance_factors(h)
            self._advance_h = h
        return x + self._advance_scale * out.dx
