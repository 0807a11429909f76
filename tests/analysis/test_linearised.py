"""The closed loop linearised along a run (fjdsc.analysis.linearised)."""

from __future__ import annotations

import numpy as np
import pytest

from fjdsc.analysis.linearised import burst_onsets, jacobian_function, linearise, mode_of, state_names, window_peaks
from fjdsc.config import load_experiment
from fjdsc.experiment.build import build, run
from fjdsc.simulation import ClosedLoop


@pytest.fixture(scope="module")
def disturbed():
    """The paper's disturbance run over 0.3 s: its setup and result."""
    setup = build(load_experiment("paper/disturbance", {"simulation": {"duration": 0.3}}))
    result, _ = run(setup)
    return setup, result


def _states(result) -> np.ndarray:
    return np.hstack([result.q, result.dq, result.q_m, result.dq_m, result.controller_state])


def test_jacobian_matches_finite_differences_of_the_numeric_loop(disturbed):
    """The graph's exact Jacobian equals central differences of the numpy/Pinocchio right-hand side."""
    setup, result = disturbed
    loop = ClosedLoop(setup.plant, setup.controller, setup.reference, setup.disturbance)
    jac = jacobian_function(setup.plant, setup.controller, setup.reference, setup.disturbance)
    y_all = _states(result)
    for i in (50, 150, 290):
        t, y = float(result.t[i]), y_all[i]
        A = np.array(jac(t, y))
        fd = np.empty_like(A)
        for k in range(len(y)):
            h = 1e-6 * max(1.0, abs(y[k]))
            e = np.zeros_like(y)
            e[k] = h
            fd[:, k] = (loop.rhs(t, y + e) - loop.rhs(t, y - e)) / (2 * h)
        scale = np.abs(A).max(axis=1, keepdims=True) + 1.0
        assert np.all(np.abs(A - fd) <= 1e-5 * scale), np.max(np.abs(A - fd) / scale)


def test_mode_and_participation_name_the_states_that_carry_it():
    """In a block-diagonal loop the in-band mode is found, its growth and frequency exact, its states named."""
    w, sigma = 2 * np.pi * 100.0, 7.0
    osc = np.array([[sigma, w], [-w, sigma]])  # eigenvalues sigma ± i w, 100 Hz
    A = np.zeros((5, 5))
    A[:2, :2] = np.diag([-3.0, -500.0])  # real modes outside the band
    A[2:4, 2:4] = osc
    A[4, 4] = -1.0
    A[0, 2] = 5.0  # coupling one way: the oscillator drives state 0, not the converse
    lam, growth, freq, part = mode_of(A, (30.0, 300.0))
    assert growth == pytest.approx(sigma)
    assert freq == pytest.approx(100.0)
    assert part.sum() == pytest.approx(1.0)
    assert set(np.argsort(-part)[:2]) == {2, 3}
    assert part[4] == pytest.approx(0.0, abs=1e-12)


def test_track_along_a_run_has_one_row_per_sample_and_named_states(disturbed):
    """linearise gives per sample the eigenvalues, the growth, the frequency and shares over the named states."""
    setup, result = disturbed
    idx = np.arange(10, len(result.t), 20)
    track = linearise(setup.plant, setup.controller, setup.reference, setup.disturbance, result.t[idx],
                      _states(result)[idx])
    m = _states(result).shape[1]
    assert track.eigenvalues.shape == (len(idx), m)
    assert track.names == state_names(setup.plant, setup.controller)
    assert track.names[:2] == ["q_1", "q_2"] and "theta_hat4_2" in track.names
    ok = np.isfinite(track.growth)
    assert ok.any()
    assert np.all((track.frequency[ok] >= 30.0) & (track.frequency[ok] <= 300.0))
    assert np.allclose(track.participation[ok].sum(axis=1), 1.0)
    for k in np.flatnonzero(ok):  # the growth is the largest real part among the in-band eigenvalues
        lam = track.eigenvalues[k]
        f = np.abs(lam.imag) / (2 * np.pi)
        assert track.growth[k] == pytest.approx(lam.real[(f >= 30.0) & (f <= 300.0)].max())


def test_burst_onsets_find_the_first_window_of_each_burst():
    """A burst of |u| ten times the usual level is found at its first 0.1 s window; the start-up is ignored."""
    t = np.arange(0, 10.0, 1e-3)
    u = np.column_stack([np.sin(2 * np.pi * t), 0.5 * np.cos(2 * np.pi * t)])
    u[t < 0.2] *= 100.0  # start-up transient, before the settle time
    for start in (3.0, 7.0):
        u[(t >= start) & (t < start + 0.25), 0] *= 10.0
    assert burst_onsets(t, u, 0.1, 3.0, 1.0) == [3.0, 7.0]
    starts, peaks = window_peaks(t, u, 0.1)
    assert len(starts) == 100 and peaks[0] == pytest.approx(np.abs(u[t < 0.1]).max())
