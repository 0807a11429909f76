"""``Controller.step`` in a user's loop: the DSC's steps as its plain twin's, bad inputs leave the state alone.

The law and a step sequence against the twin on three arms: ``test_oracles.py``.
"""

from __future__ import annotations

import numpy as np
import pytest

from fjdsc.controllers.base import Measurement, ReferenceSample
from fjdsc.controllers.dsc.controller import AdaptiveDSC
from fjdsc.controllers.dsc.gains import ThetaHat
from fjdsc.errors import MeasurementError
from fjdsc.reference import SinusoidReference
from tests.oracles.paper_dsc import PlainDSC, random_gains


def _pair(arm, base, rng, scheduled=False):
    n = arm.n
    gains = random_gains(n, base.count, rng, scheduled)
    th0 = ThetaHat(0.8 * base.nominal, np.full(n, 0.01), np.full(n, 100.0), np.full(n, 0.02))
    ref = SinusoidReference(np.full(n, 0.4), np.full(n, 0.7), np.zeros(n), np.linspace(-0.5, 0.5, n))
    return AdaptiveDSC(arm, base, gains, th0, ref), PlainDSC(arm, base, gains, th0, ref)


def _samples(n, rng, count=40, rate=1000.0):
    return [(k / rate, *(rng.uniform(-1, 1, n) for _ in range(4))) for k in range(count)]


def test_signals_are_consistent(paper_arm, base_sets, rng):
    """The intermediates of ``signals`` satisfy eqs. (9)-(22) among themselves."""
    fast, _ = _pair(paper_arm, base_sets["paper"], rng)
    y = Measurement(*(rng.uniform(-1, 1, 2) for _ in range(4)))
    ref = ReferenceSample(*(rng.uniform(-1, 1, 2) for _ in range(3)))
    x = np.concatenate([rng.uniform(-1, 1, 4), fast.theta_hat0.stacked()])
    s = fast.signals(0.2, x, y, ref)
    g = fast.gains.at(0.2)
    np.testing.assert_allclose(s.r1, y.dq - s.v1)
    np.testing.assert_allclose(s.z1, y.q_m - s.alpha1)
    np.testing.assert_allclose(s.z2, y.dq_m - s.alpha2)
    np.testing.assert_allclose(s.dalpha1, (s.alpha1_bar - s.alpha1) / g["tau1"], rtol=1e-9)
    np.testing.assert_allclose(s.dalpha2, (s.alpha2_bar - s.alpha2) / g["tau2"], rtol=1e-9)
    np.testing.assert_allclose(s.u_r, s.Y @ fast.theta_hat0.theta1 - g["Lambda2"] * s.r1, rtol=1e-12)


def test_signals_do_not_alias_scratch(paper_arm, base_sets, rng):
    """Signals and law outputs are the caller's: a later evaluation does not change them."""
    fast, _ = _pair(paper_arm, base_sets["paper"], rng)
    args = [(t, np.concatenate([rng.uniform(-1, 1, 4), fast.theta_hat0.stacked()]),
             Measurement(*(rng.uniform(-1, 1, 2) for _ in range(4))),
             ReferenceSample(*(rng.uniform(-1, 1, 2) for _ in range(3)))) for t in (0.1, 0.2)]
    first, first_out = fast.signals(*args[0]), fast.law(*args[0])
    kept = [np.copy(v) for v in first] + [first_out.u.copy(), first_out.dx.copy()]
    fast.signals(*args[1]), fast.law(*args[1])
    for a, b in zip(list(first) + [first_out.u, first_out.dx], kept):
        np.testing.assert_array_equal(a, b)


def _twin(c):
    return AdaptiveDSC(c.rigid, c.base, c.gains, c.theta_hat0, c.reference)


def test_default_reference_and_lists_accepted(paper_arm, base_sets, rng):
    """Without a reference ``step`` samples its own; Python lists work like arrays."""
    a, _ = _pair(paper_arm, base_sets["paper"], rng)
    b = _twin(a)
    for t, q, dq, q_m, dq_m in _samples(2, rng, count=5):
        ua = a.step(t, q, dq, q_m, dq_m)
        ub = b.step(t, q.tolist(), dq.tolist(), q_m.tolist(), dq_m.tolist(), reference=b.reference.sample(t))
        np.testing.assert_allclose(ua, ub, rtol=1e-12)


def _bad_calls(n):
    good = np.zeros(n)
    nan = np.zeros(n)
    nan[-1] = np.nan
    return {
        "nan q": dict(q=nan), "inf dq_m": dict(dq_m=np.full(n, np.inf)),
        "nan reference": dict(reference=(nan, good, good)),
        "short q_m": dict(q_m=np.zeros(n - 1)), "2-D dq": dict(dq=np.zeros((n, 1))), "text q": dict(q=["a"] * n),
        "reference of 2": dict(reference=(good, good)), "same time": dict(t=0.001), "earlier time": dict(t=0.0),
        "nan time": dict(t=np.nan),
    }


@pytest.mark.parametrize("case", sorted(_bad_calls(2)))
def test_step_rejects_bad_input_and_keeps_state(paper_arm, base_sets, rng, case):
    """NaN, wrong shapes and non-increasing time raise MeasurementError and leave time, state and the next u as if
    never called."""
    fast, _ = _pair(paper_arm, base_sets["paper"], rng)
    twin = _twin(fast)
    y = [np.array([0.1, -0.2]), np.array([0.3, 0.1]), np.array([0.12, -0.18]), np.array([0.2, 0.0])]
    for c in (fast, twin):
        c.step(0.001, *y)
    before_t, before_x = fast.time, fast.state
    call = dict(t=0.002, q=y[0], dq=y[1], q_m=y[2], dq_m=y[3], reference=None)
    call.update(_bad_calls(2)[case])
    with pytest.raises(MeasurementError):
        fast.step(call["t"], call["q"], call["dq"], call["q_m"], call["dq_m"], reference=call["reference"])
    assert fast.time == before_t
    np.testing.assert_array_equal(fast.state, before_x)
    np.testing.assert_array_equal(fast.step(0.002, *y), twin.step(0.002, *y))


def test_step_without_any_reference_is_rejected(paper_arm, base_sets, rng):
    """A controller built without a reference needs one in every ``step``."""
    fast, _ = _pair(paper_arm, base_sets["paper"], rng)
    bare = AdaptiveDSC(fast.rigid, fast.base, fast.gains, fast.theta_hat0)  # no reference
    with pytest.raises(MeasurementError, match="no reference"):
        bare.step(0.0, *(np.zeros(2) for _ in range(4)))
    assert bare.time is None


def test_advance_follows_the_elapsed_time(paper_arm, base_sets, rng):
    """A variable-rate loop advances by the actual t − t_previous, as the plain stepping does."""
    fast, plain = _pair(paper_arm, base_sets["paper"], rng)
    for t in (0.0, 0.0004, 0.0013, 0.0015, 0.004):
        y = [rng.uniform(-1, 1, 2) for _ in range(4)]
        np.testing.assert_allclose(fast.step(t, *y), plain.step(t, *y), rtol=1e-9, atol=1e-9)


def test_step_runs_the_compiled_law(paper_arm, base_sets, rng):
    """With a C compiler here, ``step`` evaluates the C form of the law (and it matched the plain twin above)."""
    fast, _ = _pair(paper_arm, base_sets["paper"], rng)
    assert fast.compile_step()


@pytest.mark.parametrize("scheduled", [False, True])
def test_without_a_compiler_step_falls_back_to_numpy(paper_arm, base_sets, rng, monkeypatch, scheduled):
    """Without a C compiler ``step`` warns once and evaluates the same law with numpy: the plain twin's torques."""
    from fjdsc.errors import FjdscWarning

    monkeypatch.setenv("FJDSC_NO_CC", "1")
    fast, plain = _pair(paper_arm, base_sets["paper"], rng, scheduled)
    with pytest.warns(FjdscWarning, match="numpy evaluation of the law: no C compiler"):
        assert not fast.compile_step()
    for t, q, dq, q_m, dq_m in _samples(2, rng, count=10):
        np.testing.assert_allclose(fast.step(t, q, dq, q_m, dq_m), plain.step(t, q, dq, q_m, dq_m),
                                   rtol=1e-9, atol=1e-9)
