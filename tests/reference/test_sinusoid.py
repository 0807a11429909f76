"""reference.start_ramp: a smooth start at rest, C² into the sinusoid at T, the same numerically and symbolically."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from fjdsc.config import load_experiment
from fjdsc.errors import ConfigError
from fjdsc.experiment.build import build
from fjdsc.reference import SinusoidReference
from fjdsc.simulation.compiled.graph import symbolic_ops

T = 0.4


@pytest.fixture
def ramped():
    """Two joints, a sinusoid that starts moving fast (phase 0.3), ramped from a posture off the sinusoid."""
    return SinusoidReference(np.array([1.0, 0.5]), np.array([1.0, 0.7]), np.array([0.3, 0.0]), np.array([0.1, -0.2]),
                             start_ramp=T, start=np.array([-0.3, 0.4]))


def test_starts_at_rest_on_the_posture(ramped):
    """q_d(0) is the start posture, q̇_d(0) = q̈_d(0) = 0."""
    q, dq, ddq = ramped.sample(0.0)
    assert np.allclose(q, ramped.start, atol=1e-15)
    assert np.allclose(dq, 0.0, atol=1e-15) and np.allclose(ddq, 0.0, atol=1e-15)


def test_equals_the_sinusoid_from_T_on(ramped):
    """From T on, q_d, q̇_d, q̈_d are the sinusoid's exactly."""
    for t in (T, T + 1e-6, 1.0, 3.7):
        for a, b in zip(ramped.sample(t), ramped.sinusoid(t)):
            assert np.array_equal(a, b)


def test_continuous_at_T(ramped):
    """Approaching T from below, the three signals tend to the sinusoid's (C² junction)."""
    for eps in (1e-5, 1e-7):
        for a, b in zip(ramped.sample(T - eps), ramped.sinusoid(T)):
            assert np.max(np.abs(a - b)) < 1e4 * eps


def test_derivatives_are_the_finite_differences(ramped):
    """q̇_d and q̈_d equal central differences of q_d and q̇_d inside the ramp."""
    h = 1e-6
    for t in np.linspace(0.02, T - 0.02, 9):
        q_plus, dq_plus, _ = ramped.sample(t + h)
        q_minus, dq_minus, _ = ramped.sample(t - h)
        _, dq, ddq = ramped.sample(t)
        assert np.allclose((q_plus - q_minus) / (2 * h), dq, rtol=1e-6, atol=1e-6)
        assert np.allclose((dq_plus - dq_minus) / (2 * h), ddq, rtol=1e-6, atol=1e-5)


def test_symbolic_reference_agrees(ramped):
    """The compiled engines' q_d(t) is the numeric one, inside and after the ramp."""
    t = ca.SX.sym("t")
    f = ca.Function("ref", [t], list(ramped.sample(t, symbolic_ops())))
    for tk in (0.0, 0.013, 0.2, T - 1e-9, T, 0.9, 2.5):
        for a, b in zip(f(tk), ramped.sample(tk)):
            assert np.allclose(np.array(a).ravel(), b, rtol=1e-13, atol=1e-13)


def test_off_by_default():
    """Without start_ramp the reference is the plain sinusoid."""
    ref = SinusoidReference(np.ones(2), np.ones(2), np.zeros(2), np.zeros(2))
    assert ref.start_ramp == 0.0
    for a, b in zip(ref.sample(0.0), ref.sinusoid(0.0)):
        assert np.array_equal(a, b)
    assert build(load_experiment("paper/baseline")).reference.start_ramp == 0.0


def test_config_ramps_from_the_initial_posture():
    """reference.start_ramp starts q_d at initial_state.q and at rest, and the run starts at rest with it."""
    setup = build(load_experiment("paper/baseline", {"reference": {"start_ramp": 0.3},
                                                     "initial_state": {"q": [0.2, -0.1]}}))
    q, dq, _ = setup.reference.sample(0.0)
    assert np.allclose(q, [0.2, -0.1]) and np.allclose(dq, 0.0)


@pytest.mark.parametrize("value", [-0.1, "soon"])
def test_bad_start_ramp_names_the_key(value):
    """A negative or non-numeric start ramp is refused naming reference.start_ramp."""
    with pytest.raises(ConfigError, match=r"reference\.start_ramp"):
        load_experiment("paper/baseline", {"reference": {"start_ramp": value}})


def test_bad_start_ramp_in_code():
    """SinusoidReference refuses a non-finite ramp, naming reference.start_ramp."""
    with pytest.raises(ConfigError, match=r"reference\.start_ramp"):
        SinusoidReference(np.ones(1), np.ones(1), np.zeros(1), np.zeros(1), start_ramp=float("nan"))
