"""Disturbance types ``step`` and ``pulse``: each against its definition, symbolic = numeric, and on both engines."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from fjdsc.config import load_experiment
from fjdsc.errors import ConfigError
from fjdsc.experiment.build import build
from fjdsc.reference.base import smoothstep5
from fjdsc.reference.disturbance_pulse import PulseDisturbance
from fjdsc.reference.disturbance_step import StepDisturbance
from fjdsc.simulation import simulate
from fjdsc.simulation.compiled.graph import loop_functions, symbolic_ops

A = np.array([3.0, -2.0])
STEP = StepDisturbance(A, np.array([0.1, 0.25]))
RISE = StepDisturbance(A, np.array([0.1, 0.25]), rise=0.05)
PULSE = PulseDisturbance(A, np.array([0.2, 0.3]), np.array([0.04, 0.1]))


def symbolic(disturbance):
    """τ_ext(t) as the compiled engines see it, and its first two exact time derivatives (CasADi)."""
    t = ca.SX.sym("t")
    tau = disturbance(t, symbolic_ops())
    d1 = ca.jacobian(tau, t)
    return ca.Function("tau", [t], [tau, d1, ca.jacobian(d1, t)])


def test_true_step_switches_at_its_time():
    """rise 0: zero before each joint's time, the amplitude from it on."""
    for t, expected in ((0.0, [0, 0]), (0.0999, [0, 0]), (0.1, [3, 0]), (0.2499, [3, 0]), (0.25, [3, -2]), (9, A)):
        assert np.array_equal(STEP(t), np.asarray(expected, dtype=float))


def test_smooth_step_is_the_quintic_rise():
    """rise T: A·w((t − t0)/T) with w the quintic smoothstep, 0 before t0 and A from t0 + T on."""
    for t in np.linspace(-0.1, 0.5, 61):
        x = np.clip((t - RISE.time) / 0.05, 0.0, 1.0)
        assert np.allclose(RISE(t), A * smoothstep5(x)[0], rtol=0, atol=1e-15)
    assert np.array_equal(RISE(0.1), [0.0, 0.0]) and np.array_equal(RISE(0.31), A)


def test_pulse_peak_support_and_impulse():
    """The pulse peaks at its time with the amplitude, is zero outside time ± width/2, and integrates to A·W/2."""
    assert np.allclose([PULSE(0.2)[0], PULSE(0.3)[1]], A, rtol=0, atol=1e-15)
    for t in (0.0, 0.18, 0.22 + 1e-9, 0.25 - 1e-9, 0.35 + 1e-9, 1.0):
        outside = np.abs(t - PULSE.time) >= PULSE.width / 2
        assert np.all(PULSE(t)[outside] == 0.0)
    t = np.linspace(0.0, 0.5, 200_001)
    tau = np.array([PULSE(ti) for ti in t])
    integral = np.sum(0.5 * (tau[1:] + tau[:-1]) * np.diff(t)[:, None], axis=0)
    assert np.allclose(integral, PULSE.impulse(), rtol=1e-8)
    assert np.allclose(PULSE.impulse(), [3.0 * 0.04 / 2, -2.0 * 0.1 / 2])


@pytest.mark.parametrize("disturbance", [STEP, RISE, PULSE], ids=["step", "rise", "pulse"])
def test_symbolic_is_numeric(disturbance):
    """The compiled engines' τ_ext(t) is the numeric one at every time (switching times included)."""
    f = symbolic(disturbance)
    for t in np.concatenate([np.linspace(-0.1, 0.6, 141), [0.1, 0.25, 0.15, 0.18, 0.22, 0.35]]):
        assert np.allclose(np.array(f(t)[0]).ravel(), disturbance(t), rtol=0, atol=1e-14)


@pytest.mark.parametrize("disturbance, switches", [(RISE, (0.1, 0.15, 0.25, 0.3)),
                                                   (PULSE, (0.18, 0.2, 0.22, 0.25, 0.3, 0.35))],
                         ids=["rise", "pulse"])
def test_smooth_kinds_are_c2(disturbance, switches):
    """The smooth step and the pulse are C²: the exact first and second time derivatives are continuous at every
    switching point (both sides agree to O(ε)), and zero at each end of a rise (the pulse's peak included)."""
    f = symbolic(disturbance)
    grid = np.linspace(0.0, 0.5, 5001)
    peak = [max(np.abs(np.array(f(t)[k])).max() for t in grid) for k in (0, 1, 2)]
    eps = 1e-10
    for t in switches:
        left, right = f(t - eps), f(t + eps)
        for k in (1, 2):
            tolerance = 1e-6 * peak[k]
            assert np.allclose(np.array(left[k]).ravel(), np.array(right[k]).ravel(), rtol=0, atol=tolerance)
            assert np.allclose(np.array(f(t)[k]).ravel(), 0.0, atol=tolerance)
    assert peak[2] > 1e3  # the derivatives are not trivially zero


def _paper(disturbance: dict, engine: str = "cvodes", duration: float = 0.3):
    exp = load_experiment("paper/baseline", {"disturbance": disturbance,
                                             "simulation": {"duration": duration, "engine": engine, "rtol": 1e-9,
                                                            "atol": 1e-11}})
    return build(exp)


def _run(setup):
    return simulate(setup.plant, setup.controller, setup.reference, setup.x0, setup.experiment.options,
                    setup.disturbance)


def test_config_builds_each_type():
    """``disturbance.type: step`` and ``pulse`` build their objects, one value per joint from a scalar."""
    step = _paper({"type": "step", "amplitude": [10.0, 5.0], "time": 0.1, "rise": 0.01}).disturbance
    assert isinstance(step, StepDisturbance) and np.array_equal(step.time, [0.1, 0.1]) and step.rise == 0.01
    pulse = _paper({"type": "pulse", "amplitude": 20.0, "time": [0.1, 0.2], "width": 0.02}).disturbance
    assert isinstance(pulse, PulseDisturbance) and np.array_equal(pulse.amplitude, [20.0, 20.0])


@pytest.mark.parametrize("section, key", [
    ({"type": "pulse", "amplitude": 1.0, "time": 0.1, "width": 0.0}, "disturbance.width"),
    ({"type": "step", "amplitude": 1.0, "time": 0.1, "rise": -0.1}, "disturbance.rise"),
    ({"type": "step", "amplitude": 1.0}, "disturbance.time"),
    ({"type": "step", "amplitude": 1.0, "time": 0.1, "width": 0.1}, "disturbance.width"),
    ({"type": "step", "amplitude": [1.0, 2.0, 3.0], "time": 0.1}, "disturbance.amplitude"),
])
def test_bad_sections_name_their_key(section, key):
    """A zero width, a negative rise, a missing time, a key of another type, a wrong size: errors naming the key."""
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        _paper(section)


def test_runs_differing_in_amplitude_and_time_share_one_loop():
    """Amplitude, time and width are inputs of the compiled loop: two pulses at other times share its functions."""
    a = _paper({"type": "pulse", "amplitude": 20.0, "time": 0.1, "width": 0.02})
    b = _paper({"type": "pulse", "amplitude": 5.0, "time": [0.2, 0.15], "width": 0.05})
    fa, fb = (loop_functions(s.plant, s.controller, s.reference, s.disturbance) for s in (a, b))
    assert fa.rhs is fb.rhs and not np.array_equal(fa.values, fb.values)


@pytest.mark.parametrize("section", [
    {"type": "step", "amplitude": [40.0, -25.0], "time": [0.1, 0.15]},
    {"type": "step", "amplitude": [40.0, -25.0], "time": 0.1, "rise": 0.01},
    {"type": "pulse", "amplitude": [200.0, 100.0], "time": [0.1, 0.15], "width": 0.02},
], ids=["true step", "smooth step", "pulse"])
def test_cvodes_and_scipy_agree(section):
    """The paper's loop under each disturbance: CVODES (compiled) and scipy's BDF give the same run; the
    disturbance moves the arm (the run differs from the undisturbed one)."""
    runs = {engine: _run(_paper(section, engine)) for engine in ("cvodes", "scipy")}
    a, b = runs["cvodes"], runs["scipy"]
    assert not a.diverged and not b.diverged
    np.testing.assert_allclose(a.q, b.q, atol=1e-7)
    np.testing.assert_allclose(a.tau_ext, b.tau_ext, atol=1e-12)
    calm = _run(_paper(None))
    assert np.max(np.abs(a.q - calm.q)) > 1e3 * 1e-7
