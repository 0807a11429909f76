"""The adaptive DSC law against the paper's equations written out independently."""

from __future__ import annotations

import numpy as np
import pytest

from fjdsc.controllers.base import Measurement, ReferenceSample
from fjdsc.controllers.dsc.controller import AdaptiveDSC
from fjdsc.controllers.dsc.gains import DSCGains, ThetaHat
from fjdsc.errors import FjdscError
from fjdsc.controllers.dsc.schedule import Constant, Sinusoidal


def _gains(n, p, rng):
    c = lambda size, lo, hi: Constant(rng.uniform(lo, hi, size))  # noqa: E731
    return DSCGains(
        Lambda1=c(n, 5, 60), Lambda2=c(n, 5, 60), Lambda3=c(n, 20, 150), Lambda4=c(n, 1, 5),
        tau1=rng.uniform(1e-3, 5e-3, n), tau2=rng.uniform(1e-3, 5e-3, n),
        Gamma1=c(p, 1e-5, 1e-4), Gamma2=c(n, 1e-5, 1e-4), Gamma3=c(n, 1e-5, 1e-4), Gamma4=c(n, 1e-5, 1e-4),
        eta1=c(1, 1e-4, 1e-3), eta2=c(1, 1e-4, 1e-3), eta3=c(1, 1e-4, 1e-3), eta4=c(1, 1e-4, 1e-3),
    )


def _paper_law(arm, beta, g, x, y, ref, n, p):
    """Eqs. (9)-(38) with matrices, θ̂1 = β so that Y θ̂1 = D a1 + C v1 + G."""
    L = {k: np.diag(np.atleast_1d(g[k])) for k in ("Lambda1", "Lambda2", "Lambda3", "Lambda4", "tau1", "tau2")}
    alpha1, alpha2 = x[:n], x[n:2 * n]
    th2, th3, th4 = x[2 * n + p:2 * n + p + n], x[2 * n + p + n:2 * n + p + 2 * n], x[2 * n + p + 2 * n:]
    q_tilde = y.q - ref.q_d
    v1 = ref.dq_d - L["Lambda1"] @ q_tilde
    a1 = ref.ddq_d - L["Lambda1"] @ (y.dq - ref.dq_d)
    r1 = y.dq - v1
    u_r = arm.inertia(y.q) @ a1 + arm.coriolis(y.q, y.dq) @ v1 + arm.gravity(y.q) - L["Lambda2"] @ r1  # (10)
    alpha1_bar = y.q + np.diag(u_r) @ th2  # (9), (16)
    dalpha1 = np.linalg.solve(L["tau1"], alpha1_bar - alpha1)  # (12)
    z1 = y.q_m - alpha1  # (13)
    alpha2_bar = dalpha1 - L["Lambda3"] @ z1  # (20)
    dalpha2 = np.linalg.solve(L["tau2"], alpha2_bar - alpha2)  # (21)
    z2 = y.dq_m - alpha2  # (22)
    u = np.diag(y.q_m - y.q) @ th3 + np.diag(dalpha2) @ th4 - L["Lambda4"] @ z2  # (28)
    G2, G3, G4 = (np.diag(g[k]) for k in ("Gamma2", "Gamma3", "Gamma4"))
    dth2 = -G2 @ np.diag(u_r) @ r1 - g["eta2"] * G2 @ th2  # (38)
    dth3 = -G3 @ np.diag(y.q_m - y.q) @ z2 - g["eta3"] * G3 @ th3
    dth4 = -G4 @ np.diag(dalpha2) @ z2 - g["eta4"] * G4 @ th4
    return u, dalpha1, dalpha2, dth2, dth3, dth4


@pytest.mark.parametrize("name", ["paper", "ur5", "panda"])
def test_law_matches_paper_equations(arms, base_sets, rng, name):
    """u and ẋ_c equal eqs. (9)-(38) computed with D, C, G matrices instead of the regressor."""
    arm, base = arms[name], base_sets[name]
    n, p = arm.n, base.count
    gains = _gains(n, p, rng)
    th0 = ThetaHat(base.nominal, rng.uniform(0.005, 0.02, n), rng.uniform(50, 150, n), rng.uniform(0.01, 0.03, n))
    ctrl = AdaptiveDSC(arm, base, gains, th0)
    for _ in range(5):
        y = Measurement(*(rng.uniform(-1, 1, n) for _ in range(4)))
        ref = ReferenceSample(*(rng.uniform(-1, 1, n) for _ in range(3)))
        x = np.concatenate([rng.uniform(-1, 1, 2 * n), th0.stacked()])
        out = ctrl.law(0.3, x, y, ref)
        u, da1, da2, dth2, dth3, dth4 = _paper_law(arm, base.nominal, gains.at(0.3), x, y, ref, n, p)
        np.testing.assert_allclose(out.u, u, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(out.dx[:n], da1, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(out.dx[n:2 * n], da2, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(out.dx[2 * n + p:], np.concatenate([dth2, dth3, dth4]), rtol=1e-9, atol=1e-12)


def test_theta1_adaptation_is_minus_gamma_Y_transpose_r1(paper_arm, base_sets, rng):
    """θ̂1' = −Γ1 Yᵀ r1 − η1 Γ1 θ̂1 (eq. 38), with Y the base regressor at (q, q̇, v1, a1)."""
    base = base_sets["paper"]
    gains = _gains(2, base.count, rng)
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
    ctrl = AdaptiveDSC(paper_arm, base, _gains(2, 6, rng), ThetaHat(base.nominal, np.full(2, 0.01), np.full(2, 100.0), np.full(2, 0.02)))
    y = Measurement(*(rng.uniform(-1, 1, 2) for _ in range(4)))
    ref = ReferenceSample(*(rng.uniform(-1, 1, 2) for _ in range(3)))
    s = ctrl.signals(0.0, ctrl.initial_state(0.0, y, ref), y, ref)
    np.testing.assert_allclose(s.alpha1, s.alpha1_bar, atol=1e-12)
    np.testing.assert_allclose(s.alpha2, s.alpha2_bar, atol=1e-12)
    np.testing.assert_allclose(s.dalpha1, 0.0, atol=1e-9)


def test_sampled_filter_advance_is_exact_for_held_input(paper_arm, base_sets, rng):
    """Over one sample the filter state follows α(t+h) = ᾱ + (α − ᾱ) e^(−h/τ) for the held ᾱ."""
    base = base_sets["paper"]
    gains = _gains(2, 6, rng)
    ctrl = AdaptiveDSC(paper_arm, base, gains, ThetaHat(base.nominal, np.full(2, 0.01), np.full(2, 100.0), np.full(2, 0.02)))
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
    g = _gains(2, 6, rng)
    sched = Sinusoidal(np.full(6, 5e-5), omega=1.0)
    gains = DSCGains(**{**{k: getattr(g, k) for k in g.__dataclass_fields__}, "Gamma1": sched, "eta1": Constant(np.zeros(1) + 1e-12)})
    ctrl = AdaptiveDSC(paper_arm, base, gains, ThetaHat(base.nominal, np.full(2, 0.01), np.full(2, 100.0), np.full(2, 0.02)))
    y = Measurement(*(rng.uniform(-1, 1, 2) for _ in range(4)))
    ref = ReferenceSample(*(rng.uniform(-1, 1, 2) for _ in range(3)))
    x = np.concatenate([np.zeros(4), ctrl.theta_hat0.stacked()])
    d1, d2 = ctrl.law(0.5, x, y, ref).dx[4:10], ctrl.law(2.0, x, y, ref).dx[4:10]
    np.testing.assert_allclose(d1 / np.sin(0.5), d2 / np.sin(2.0), rtol=1e-6)


def test_non_positive_gain_rejected(paper_arm, base_sets, rng):
    """A zero or negative constant gain is rejected, naming the gain."""
    base = base_sets["paper"]
    g = _gains(2, 6, rng)
    bad = DSCGains(**{**{k: getattr(g, k) for k in g.__dataclass_fields__}, "Lambda3": Constant(np.array([150.0, 0.0]))})
    with pytest.raises(FjdscError, match="Lambda3 must have a positive value"):
        AdaptiveDSC(paper_arm, base, bad, ThetaHat(base.nominal, np.ones(2), np.ones(2), np.ones(2)))


def test_wrong_gain_size_rejected(paper_arm, base_sets, rng):
    """Γ1 must have one entry per base parameter."""
    base = base_sets["paper"]
    g = _gains(2, 6, rng)
    bad = DSCGains(**{**{k: getattr(g, k) for k in g.__dataclass_fields__}, "Gamma1": Constant(np.full(5, 1e-5))})
    with pytest.raises(FjdscError, match="Gamma1 must have 6 entries, got 5"):
        AdaptiveDSC(paper_arm, base, bad, ThetaHat(base.nominal, np.ones(2), np.ones(2), np.ones(2)))
