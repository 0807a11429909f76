"""Polynomial pieces: their own definition (derivatives, continuity, ends), on CasADi symbols and on the engines."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from fjdsc.config import load_experiment
from fjdsc.errors import ConfigError
from fjdsc.experiment.build import build
from fjdsc.reference import PiecewisePolynomialReference, quintic_hermite
from fjdsc.simulation.compiled.graph import symbolic_ops
from tests.reference.checks import CONFIGS, assert_derivatives, assert_engines_agree

RNG = np.random.default_rng(7)
T = np.array([0.0, 0.4, 1.1, 1.5, 2.5])
Q, DQ, DDQ = (RNG.normal(size=(5, 3)) for _ in range(3))


def test_quintic_hermite_meets_every_given_sample_from_both_sides():
    """Each piece starts and ends on the given (q, q̇, q̈): the trajectory is C² at every joint of pieces."""
    r = quintic_hermite(T, Q, DQ, DDQ)
    for i, t in enumerate(T):
        for side in (-1e-12, 1e-12):
            if T[0] <= t + side <= T[-1]:
                for got, want in zip(r.sample(t + side), (Q[i], DQ[i], DDQ[i])):
                    np.testing.assert_allclose(got, want, atol=1e-8)


def test_derivatives_are_those_of_q_d():
    """q̇_d and q̈_d are the derivatives of q_d (central differences at random times)."""
    assert_derivatives(quintic_hermite(T, Q, DQ, DDQ), RNG.uniform(T[0] + 1e-3, T[-1] - 1e-3, 25))


def test_scipy_spline_converts_exactly():
    """A scipy cubic spline and its pieces give the same q_d, q̇_d, q̈_d."""
    spline = CubicSpline(T, Q, bc_type="clamped")
    r = PiecewisePolynomialReference.from_ppoly(spline)
    for t in RNG.uniform(T[0], T[-1], 20):
        for order, got in enumerate(r.sample(t)):
            np.testing.assert_allclose(got, spline(t, order), atol=1e-12)


def test_outside_its_breaks_it_holds_its_ends_at_rest():
    """Before t_0 and after t_S, q_d is the end posture and q̇_d = q̈_d = 0."""
    r = quintic_hermite(T, Q, DQ, DDQ)
    for t, i in ((-1.0, 0), (T[-1] + 2.0, -1)):
        q, dq, ddq = r.sample(t)
        np.testing.assert_allclose(q, Q[i], atol=1e-12)
        assert not dq.any() and not ddq.any()


def test_on_symbols_it_equals_the_numbers():
    """sample(t, ops) on CasADi symbols (one lookup call) gives what sample(t) gives, inside and outside."""
    r = quintic_hermite(T, Q, DQ, DDQ)
    t = ca.SX.sym("t")
    f = ca.Function("f", [t], list(r.sample(t, symbolic_ops())))
    for ti in [*RNG.uniform(T[0], T[-1], 20), *T, -0.5, 9.0]:
        for got, want in zip(f(ti), r.sample(ti)):
            np.testing.assert_allclose(np.array(got).ravel(), want, atol=1e-12)


@pytest.mark.parametrize("breaks, coefficients", [
    ([0.0], np.zeros((6, 2))), ([1.0, 0.0], np.zeros((6, 2))), ([0.0, np.nan], np.zeros((6, 2))),
    ([0.0, 1.0, 2.0], np.zeros((5, 2))), ([0.0, 1.0], np.full((6, 2), np.inf))])
def test_bad_pieces_are_refused(breaks, coefficients):
    """Fewer than two breaks, decreasing or non-finite breaks, a table that is not pieces x d rows: refused."""
    with pytest.raises(ConfigError):
        PiecewisePolynomialReference(np.array(breaks), coefficients)


@pytest.mark.parametrize("config", CONFIGS)
def test_every_engine_tracks_the_same_pieces(config):
    """The compiled engines (CVODES, compiled sampled) and the scipy engines run one piecewise reference alike."""
    via = np.random.default_rng(3).uniform(-0.1, 0.1, (3, 2))  # its own draw: the same whatever ran before

    def pieces(x0):
        q = np.vstack([x0[:2], via])
        return quintic_hermite(np.array([0.0, 0.1, 0.2, 0.4]), q, np.zeros_like(q), np.zeros_like(q))

    assert_engines_agree(config, pieces)


def test_trajectories_of_one_shape_share_one_compiled_loop():
    """Two trajectories with the same number of pieces share one loop, each run with its own numbers (equal to
    a loop built for it alone); another number of pieces is another structure."""
    from fjdsc.simulation.compiled.cache import LoopCache
    from fjdsc.simulation.compiled.graph import loop_functions

    setup = build(load_experiment("paper/baseline"))
    cache = LoopCache()
    t = np.array([0.0, 0.5, 1.0, 1.5])

    def reference(q):
        return quintic_hermite(t[: len(q)], q, np.zeros_like(q), np.zeros_like(q))

    def functions(ref, into=cache):
        return loop_functions(setup.plant, setup.controller, ref, None, None, into)

    ra, rb = reference(RNG.normal(size=(4, 2))), reference(RNG.normal(size=(4, 2)))
    a, b = functions(ra), functions(rb)
    assert a.rhs is b.rhs and len(cache.loops()) == 1 and not np.array_equal(a.values, b.values)
    alone = functions(rb, LoopCache(share=False))
    y = np.concatenate([setup.x0, np.full(alone.y.numel() - setup.x0.size, 0.1)])
    for time in (0.2, 0.7, 1.3):
        np.testing.assert_allclose(np.array(b.rhs(time, y, b.values)), np.array(alone.rhs(time, y, alone.values)),
                                   rtol=1e-12, atol=1e-12)
    c = functions(reference(RNG.normal(size=(3, 2))))
    assert c.rhs is not a.rhs and len(cache.loops()) == 2
