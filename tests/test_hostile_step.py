"""Hostile inputs to ``Controller.step``: each raises MeasurementError naming the input, state unchanged."""

from __future__ import annotations

import numpy as np
import pytest

import fjdsc
from fjdsc.errors import MeasurementError

NAMES = ("q", "dq", "q_m", "dq_m")
BAD_VECTORS = {
    "nan": lambda n: np.r_[np.nan, np.zeros(n - 1)],
    "inf": lambda n: np.r_[np.zeros(n - 1), np.inf],
    "-inf": lambda n: np.full(n, -np.inf),
    "short": lambda n: np.zeros(n - 1),
    "long": lambda n: np.zeros(n + 1),
    "2-d": lambda n: np.zeros((n, 1)),
    "scalar": lambda n: 0.0,
    "none": lambda n: None,
    "text": lambda n: "0 0",
    "strings": lambda n: ["a"] * n,
    "object": lambda n: object(),
    "nested": lambda n: [[0.0]] * n,
    "huge": lambda n: np.full(n, float("1e309")),  # past the largest float: inf
}


@pytest.fixture(scope="module")
def controller_and_sample():
    """The paper arm's DSC after one good step, and that step's inputs."""
    arm = fjdsc.load_robot(fjdsc.RobotSpec(name="two_link_fj", gravity=(0.0, -9.8, 0.0)))
    base = fjdsc.compute_base_parameters(arm)
    gains = fjdsc.build_gains(dict(Lambda1=60.0, Lambda2=60.0, Lambda3=150.0, Lambda4=5.0, tau1=1e-3, tau2=1e-3,
                                   Gamma1=5e-5, Gamma2=5e-5, Gamma3=5e-5, Gamma4=5e-5,
                                   eta1=5e-4, eta2=5e-4, eta3=5e-4, eta4=5e-4), n=arm.n, p=base.count)
    theta0 = fjdsc.ThetaHat(np.zeros(base.count), np.zeros(2), np.zeros(2), np.zeros(2))
    reference = fjdsc.SinusoidReference(np.ones(2), np.ones(2), np.zeros(2), np.zeros(2))
    controller = fjdsc.AdaptiveDSC(arm, base, gains, theta0, reference)
    good = dict(q=np.zeros(2), dq=np.zeros(2), q_m=np.zeros(2), dq_m=np.zeros(2))
    controller.step(0.0, **good)
    return controller, good


def _unchanged(controller, call):
    t, x = controller.time, controller.state
    with pytest.raises(MeasurementError) as info:
        call()
    assert controller.time == t and np.array_equal(controller.state, x)
    message = str(info.value)
    assert "\n" not in message and len(message) < 400
    return message


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("kind", list(BAD_VECTORS))
def test_bad_measurement_is_named_and_state_kept(controller_and_sample, name, kind):
    """A NaN, inf, wrong-length, wrong-type measurement names the input; time and state stay as they were."""
    controller, good = controller_and_sample
    inputs = {**good, name: BAD_VECTORS[kind](controller.n)}
    message = _unchanged(controller, lambda: controller.step(controller.time + 1e-3, **inputs))
    assert message.startswith(name + " ") or f" {name} " in message or message.startswith(f"{name}:"), message


@pytest.mark.parametrize("which", ["q_d", "dq_d", "ddq_d"])
@pytest.mark.parametrize("kind", ["nan", "short", "text", "none"])
def test_bad_reference_is_named(controller_and_sample, which, kind):
    """A bad reference sample names which of q_d, q̇_d, q̈_d is wrong."""
    controller, good = controller_and_sample
    n = controller.n
    ref = {"q_d": np.zeros(n), "dq_d": np.zeros(n), "ddq_d": np.zeros(n)}
    ref[which] = BAD_VECTORS[kind](n)
    message = _unchanged(controller, lambda: controller.step(controller.time + 1e-3, **good,
                                                              reference=(ref["q_d"], ref["dq_d"], ref["ddq_d"])))
    assert which in message


@pytest.mark.parametrize("reference", [(), (np.zeros(2),), (np.zeros(2),) * 4, "abc"], ids=repr)
def test_reference_of_the_wrong_form(controller_and_sample, reference):
    """A reference that is not (q_d, q̇_d, q̈_d) is refused."""
    controller, good = controller_and_sample
    _unchanged(controller, lambda: controller.step(controller.time + 1e-3, **good, reference=reference))


@pytest.mark.parametrize("t", [float("nan"), float("inf"), "soon", None, [1.0], -1.0, 0.0], ids=repr)
def test_bad_or_repeated_times(controller_and_sample, t):
    """A time that is not a finite number, or does not increase, is refused."""
    controller, good = controller_and_sample
    message = _unchanged(controller, lambda: controller.step(t, **good))
    assert "time" in message


def test_good_step_after_refusals_goes_on(controller_and_sample):
    """After refused samples the loop continues from the last accepted one."""
    controller, good = controller_and_sample
    t = controller.time
    u = controller.step(t + 1e-4, **good)
    assert np.all(np.isfinite(u)) and controller.time == pytest.approx(t + 1e-4)
