"""The DSC gains: one declaration gives names, sizes and which gains may vary in time."""

from __future__ import annotations

import numpy as np
import pytest

from fjdsc.controllers.dsc.compiled import gain_layout, stacked_gains
from fjdsc.controllers.dsc.controller import gain_values
from fjdsc.controllers.dsc.gains import GAIN_NAMES, SCHEDULABLE, DSCGains, gain_sizes
from fjdsc.controllers.dsc.law import GainValues
from fjdsc.controllers.dsc.schedule import Constant, Sinusoidal
from fjdsc.errors import GainError

N, P = 3, 7


def _gains(**given) -> DSCGains:
    sizes = gain_sizes(N, P)
    values = {k: np.full(s, 0.01) if k.startswith("tau") else Constant(np.full(s, 2.0)) for k, s in sizes.items()}
    return DSCGains(**{**values, **given})


def test_law_and_compiled_layout_follow_the_declaration():
    """GainValues and the compiled law's gain input take their names, order and sizes from DSCGains."""
    assert GainValues._fields == GAIN_NAMES == tuple(gain_sizes(N, P))
    stacked = stacked_gains(gain_values(_gains(), 0.0))
    assert sum(gain_layout(N, P)) == stacked.size == 9 * N + P + 4  # Λ1..4, τ1, τ2, Γ2..4 per joint; Γ1; η1..4
    assert gain_sizes(N, P)["Gamma1"] == P and gain_sizes(N, P)["eta3"] == 1


@pytest.mark.parametrize("name", ["Lambda1", "Lambda2", "Lambda3", "Lambda4"])
def test_a_schedule_on_a_lambda_is_a_gain_error(name):
    """DSCGains refuses a time schedule on a Λ (with Λ1(t), a1 would miss −dΛ1/dt q̃), naming the gain."""
    with pytest.raises(GainError, match=f"gain {name} must be constant: only the Gamma and eta") as info:
        _gains(**{name: Sinusoidal(np.full(N, 1.0), offset=np.full(N, 2.0))})
    assert info.value.gain == name and info.value.key == f"controller.gains.{name}"


def test_gamma_and_eta_may_vary_in_time():
    """Γ1..Γ4 and η1..η4 are the schedulable gains, and a schedule on each is accepted."""
    assert SCHEDULABLE == {f"Gamma{i}" for i in range(1, 5)} | {f"eta{i}" for i in range(1, 5)}
    sizes = gain_sizes(N, P)
    gains = _gains(**{k: Sinusoidal(np.full(sizes[k], 1.0), offset=2.0) for k in SCHEDULABLE})
    assert not gains.is_constant
    gains.check(N, P)
