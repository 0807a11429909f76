"""Every controller against its plain twin (``tests/oracles``): one generic case, each pair only named.

A pair is (CONTROLLER, ORACLE): a builder of the package's controller on an arm and a builder of its oracle
from that controller. The case compares ``law`` at random states and a sequence of ``step`` calls (the
package's compiled step, the oracle's plain one), on the paper arm, UR5 and Panda.
"""

from __future__ import annotations

import numpy as np
import pytest

from fjdsc.controllers import AdaptiveDSC, ThetaHat, controller_class
from fjdsc.controllers.base import Measurement, ReferenceSample
from fjdsc.plant import FlexibleJointPlant
from fjdsc.reference import SinusoidReference
from tests.oracles.baselines import PlainBaseline
from tests.oracles.paper_dsc import PlainDSC, random_gains

ARMS = ("paper", "ur5", "panda")


def _world(arm, rng):
    """A plant with random K, J and a sinusoidal reference on ``arm``."""
    n = arm.n
    plant = FlexibleJointPlant(arm, rng.uniform(50, 500, n), rng.uniform(0.01, 0.1, n))
    reference = SinusoidReference(np.full(n, 0.4), np.full(n, 0.7), np.zeros(n), np.linspace(-0.5, 0.5, n))
    return plant, reference


def _dsc(scheduled: bool):
    def controller(arm, base, plant, reference, rng):
        n = arm.n
        th0 = ThetaHat(0.8 * base.nominal, np.full(n, 0.01), np.full(n, 100.0), np.full(n, 0.02))
        return AdaptiveDSC(arm, base, random_gains(n, base.count, rng, scheduled), th0, reference)

    def oracle(ctrl, arm, base, plant, reference):
        return PlainDSC(arm, base, ctrl.gains, ctrl.theta_hat0, reference)

    return controller, oracle


def _baseline(kind: str):
    def controller(arm, base, plant, reference, rng):
        return controller_class(kind).for_arm(arm, plant, reference)

    def oracle(ctrl, arm, base, plant, reference):
        return PlainBaseline(kind, arm, plant, ctrl, reference)

    return controller, oracle


#: (CONTROLLER, ORACLE) by name
PAIRS = {
    "adaptive_dsc": _dsc(scheduled=False),
    "adaptive_dsc_scheduled": _dsc(scheduled=True),
    "computed_torque_rigid": _baseline("computed_torque_rigid"),
    "pd_gravity": _baseline("pd_gravity"),
    "singular_perturbation": _baseline("singular_perturbation"),
}


@pytest.fixture(params=ARMS)
def pair(request, arms, base_sets, rng):
    """A controller and its oracle on one arm, by the name of the test's ``name`` parameter."""
    arm, base = arms[request.param], base_sets[request.param]
    plant, reference = _world(arm, rng)

    def make(name):
        controller, oracle = PAIRS[name]
        ctrl = controller(arm, base, plant, reference, rng)
        return ctrl, oracle(ctrl, arm, base, plant, reference)

    return make


@pytest.mark.parametrize("name", PAIRS)
def test_law_equals_its_oracle(pair, rng, name):
    """u and ẋ_c of ``law`` equal the oracle's at random states and times."""
    ctrl, oracle = pair(name)
    n = ctrl.n
    for t in (0.0, 0.7, 2.9):
        y = Measurement(*(rng.uniform(-1, 1, n) for _ in range(4)))
        ref = ReferenceSample(*(rng.uniform(-1, 1, n) for _ in range(3)))
        x = ctrl.initial_state(t, y, ref)
        for block in ctrl.state_blocks():  # the filters away from their inputs, the estimates at their start
            if not block.estimate:
                ctrl.block(x, block.name)[:] += rng.uniform(-1, 1, block.size)
        got, want = ctrl.law(t, x, y, ref), oracle.law(t, x, y, ref)
        scale = 1.0 + np.max(np.abs(want.u))
        np.testing.assert_allclose(got.u, want.u, rtol=1e-9, atol=1e-9 * scale)
        np.testing.assert_allclose(got.dx, want.dx, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("name", PAIRS)
def test_steps_equal_the_oracle_steps(pair, rng, name):
    """A 1 kHz sequence of ``step`` calls (the compiled step) gives the oracle's torques and states."""
    ctrl, oracle = pair(name)
    n = ctrl.n
    for k in range(30):
        y = [rng.uniform(-1, 1, n) for _ in range(4)]
        want = oracle.step(k / 1000.0, *y)
        np.testing.assert_allclose(ctrl.step(k / 1000.0, *y), want, rtol=1e-9, atol=1e-9 * (1.0 + np.max(np.abs(want))))
    np.testing.assert_allclose(ctrl.state, oracle.state, rtol=1e-9, atol=1e-12)
    assert ctrl.compile_step()
