"""The adaptive DSC law against the paper's equations written out independently."""

from __future__ import annotations

import numpy as np
import pytest

from fjdsc.controllers.base import Measurement, ReferenceSample
from fjdsc.controllers.dsc.controller import AdaptiveDSC
from fjdsc.controllers.dsc.gains import DSCGains, ThetaHat
from fjdsc.controllers.dsc.schedule import Constant, Sinusoidal
from fjdsc.errors import FjdscError
from tests.oracles.paper_dsc import PlainDSC, random_gains


@pytest.mark.parametrize("name", ["paper", "ur5", "panda"])
def test_law_at_true_theta1_matches_the_matrix_form(arms, base_sets, rng, name):
    """At θ̂1 = β, u and ẋ_c equal eqs. (9)-(38) with D, C, G matrices, no regressor (the oracle's form)."""
    arm, base = arms[name], base_sets[name]
    n = arm.n
    gains = random_gains(n, base.count, rng)
    th0 = ThetaHat(base.nominal, rng.uniform(0.005, 0.02, n), rng.uniform(50, 150, n), rng.uniform(0.01, 0.03, n))
    ctrl, oracle = AdaptiveDSC(arm, base, gains, th0), PlainDSC(arm, base, gains, th0)
    for _ in range(5):
        y = Measurement(*(rng.uniform(-1, 1, n) for _ in range(4)))
        ref = ReferenceSample(*(rng.uniform(-1, 1, n) for _ in range(3)))
        x = np.concatenate([rng.uniform(-1, 1, 2 * n), th0.stacked()])
        out, want = ctrl.law(0.3, x, y, ref), oracle.law(0.3, x, y, ref)
        np.testing.assert_allclose(out.u, want.u, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(out.dx, want.dx, rtol=1e-9, atol=1e-12)


def test_theta1_adaptation_is_minus_gamma_Y_transpose_r1(paper_arm, base_sets, rng):
    """θ̂1' = −Γ1 Yᵀ r1 − η1 Γ1 θ̂1 (eq. 38), with Y the base regressor at (q, q̇, v1, a1)."""
    base = base_sets["paper"]
    gains = random_gains(2, base.count, rng)
    th0 = ThetaHat(rng.uniform(0, 1, 6), np.full(2, 0.01), np.full(2, 100.0), np.full(2, 0.02))
    ctrl = AdaptiveDSC(paper_arm, base, gains, th0)
    y = Measurement(*(rng.uniform(-1, 1, 2) for _ in range(4)))
    ref = ReferenceSample(*(rng.uniform(-1, 1, 2) for _ in range(3)))
    x = np.concatenate([rng.uniform(-1, 1, 4), th0.stacked()])
    s = ctrl.signals(0.0, x, y, ref)
    g = gains.at(0.0)
    Y = base.base_regressor(paper_arm.regressor(y.q, y.dq, s.v1, s.a1))
    expected = -g["Gamma1"] * (Y.T @ s.r1) - g["eta1"] * g["Gamma1"] * th0.theta1
    np.testing.assert_allclose(s.dx[4:10], expected, rtol=1e-12)
    np.testing.assert_allclose(s.r1, y.dq - s.v1)


def test_initial_state_starts_filters_on_their_inputs(paper_arm, base_sets, rng):
    """α1(0) = ᾱ1(0) and α2(0) = ᾱ2(0) (eqs. 12, 21), so both filters start at rest."""
    base = base_sets["paper"]
    ctrl = AdaptiveDSC(paper_arm, base, random_gains(2, 6, rng),
                       ThetaHat(base.nominal, np.full(2, 0.01), np.full(2, 100.0), np.full(2, 0.02)))
    y = Measurement(*(rng.uniform(-1, 1, 2) for _ in range(4)))
    ref = ReferenceSample(*(rng.uniform(-1, 1, 2) for _ in range(3)))
    s = ctrl.signals(0.0, ctrl.initial_state(0.0, y, ref), y, ref)
    np.testing.assert_allclose(s.alpha1, s.alpha1_bar, atol=1e-12)
    np.testing.assert_allclose(s.alpha2, s.alpha2_bar, atol=1e-12)
    np.testing.assert_allclose(s.dalpha1, 0.0, atol=1e-9)


def test_sampled_filter_advance_is_exact_for_held_input(paper_arm, base_sets, rng):
    """Over one sample the filter state follows α(t+h) = ᾱ + (α − ᾱ) e^(−h/τ) for the held ᾱ."""
    base = base_sets["paper"]
    gains = random_gains(2, 6, rng)
    ctrl = AdaptiveDSC(paper_arm, base, gains,
                       ThetaHat(base.nominal, np.full(2, 0.01), np.full(2, 100.0), np.full(2, 0.02)))
    y = Measurement(*(rng.uniform(-1, 1, 2) for _ in range(4)))
    ref = ReferenceSample(*(rng.uniform(-1, 1, 2) for _ in range(3)))
    x = np.concatenate([rng.uniform(-1, 1, 4), ctrl.theta_hat0.stacked()])
    s = ctrl.signals(0.0, x, y, ref)
    h = 7e-4
    x_next = ctrl.advance(x, ctrl.law(0.0, x, y, ref), h)
    expected = s.alpha1_bar + (s.alpha1 - s.alpha1_bar) * np.exp(-h / gains.tau1)
    np.testing.assert_allclose(x_next[:2], expected, rtol=1e-12)


def test_scheduled_gains_follow_time(paper_arm, base_sets):
    """A sin(t) schedule gives Γ(t) = a sin(t): the adaptation rate scales with it."""
    base = base_sets["paper"]
    rng = np.random.default_rng(0)
    g = random_gains(2, 6, rng)
    sched = Sinusoidal(np.full(6, 5e-5), omega=1.0)
    gains = DSCGains(**{**{k: getattr(g, k) for k in g.__dataclass_fields__}, "Gamma1": sched,
                        "eta1": Constant(np.zeros(1) + 1e-12)})
    ctrl = AdaptiveDSC(paper_arm, base, gains,
                       ThetaHat(base.nominal, np.full(2, 0.01), np.full(2, 100.0), np.full(2, 0.02)))
    y = Measurement(*(rng.uniform(-1, 1, 2) for _ in range(4)))
    ref = ReferenceSample(*(rng.uniform(-1, 1, 2) for _ in range(3)))
    x = np.concatenate([np.zeros(4), ctrl.theta_hat0.stacked()])
    d1, d2 = ctrl.law(0.5, x, y, ref).dx[4:10], ctrl.law(2.0, x, y, ref).dx[4:10]
    np.testing.assert_allclose(d1 / np.sin(0.5), d2 / np.sin(2.0), rtol=1e-6)


def test_non_positive_gain_rejected(paper_arm, base_sets, rng):
    """A zero or negative constant gain is rejected, naming the gain."""
    base = base_sets["paper"]
    g = random_gains(2, 6, rng)
    bad = DSCGains(**{**{k: getattr(g, k) for k in g.__dataclass_fields__},
                      "Lambda3": Constant(np.array([150.0, 0.0]))})
    with pytest.raises(FjdscError, match="Lambda3 must have a positive value"):
        AdaptiveDSC(paper_arm, base, bad, ThetaHat(base.nominal, np.ones(2), np.ones(2), np.ones(2)))


def test_wrong_gain_size_rejected(paper_arm, base_sets, rng):
    """Γ1 must have one entry per base parameter."""
    base = base_sets["paper"]
    g = random_gains(2, 6, rng)
    bad = DSCGains(**{**{k: getattr(g, k) for k in g.__dataclass_fields__}, "Gamma1": Constant(np.full(5, 1e-5))})
    with pytest.raises(FjdscError, match="Gamma1 must have 6 entries, got 5"):
        AdaptiveDSC(paper_arm, base, bad, ThetaHat(base.nominal, np.ones(2), np.ones(2), np.ones(2)))
