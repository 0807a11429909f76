"""The closed loop on the paper's arm: tracking improves, modes agree, divergence is caught."""

from __future__ import annotations

import numpy as np
import pytest

from fjdsc.config import load_experiment
from fjdsc.experiment.build import build, run


@pytest.fixture(scope="module")
def baseline_run():
    """The paper's nominal experiment over its first 0.8 s."""
    return run(build(load_experiment("paper/baseline", {"simulation": {"duration": 0.8}})))


def test_tracking_error_decreases(baseline_run):
    """The error over [0.6, 0.8] s is a fraction of the error over the first 0.2 s, on both links."""
    result, _ = baseline_run
    e = np.abs(result.error)
    early, late = e[result.t <= 0.2].max(axis=0), e[result.t >= 0.6].max(axis=0)
    assert np.all(late < 0.5 * early)


def test_signals_stay_bounded(baseline_run):
    """All states and estimates stay finite and the run does not diverge."""
    result, metrics = baseline_run
    assert not metrics.diverged
    assert np.all(np.isfinite(result.controller_state)) and np.all(np.isfinite(result.q_m))


def test_lyapunov_terms_recorded(baseline_run):
    """V1, V2, V3 of eqs. (35)-(37) are finite and non-negative along the run."""
    result, _ = baseline_run
    assert result.lyapunov.shape == (len(result.t), 3)
    assert np.all(result.lyapunov >= 0)


def test_estimates_adapt(baseline_run):
    """Starting from zero, θ̂2 = K̂⁻¹ moves towards the true K⁻¹ = 0.01 rad/(N.m)."""
    result, _ = baseline_run
    theta2 = result.theta_hat[:, 6:8]
    assert np.all(theta2[0] == 0) and np.all(theta2[-1] > 0.001)


def test_sampled_at_high_rate_matches_continuous():
    """Controller.step at 100 kHz with exact filters reproduces the continuous co-simulation."""
    cont, _ = run(build(load_experiment("paper/baseline", {"simulation": {"duration": 0.1}})))
    samp, _ = run(build(load_experiment("paper/baseline", {"simulation": {
        "duration": 0.1, "mode": "sampled", "sample_rate": 1e5, "plant_substep": 1e-5}})))
    np.testing.assert_allclose(samp.q, cont.q, atol=2e-3)


def test_bdf_result_independent_of_tolerance():
    """Tightening the integrator tolerances by 100x changes the errors by < 1e-4 rad."""
    a, _ = run(build(load_experiment("paper/baseline", {"simulation": {"duration": 0.3}})))
    b, _ = run(build(load_experiment("paper/baseline", {"simulation": {"duration": 0.3, "rtol": 1e-8, "atol": 1e-10}})))
    np.testing.assert_allclose(a.error, b.error, atol=1e-4)


def test_initial_state_defaults_start_on_the_reference_at_equilibrium(tmp_path):
    """Without initial_state the arm starts at q_d(0), q̇_d(0) with q_m = q + K⁻¹G(q) (springs balance gravity)."""
    import yaml

    from fjdsc._resources import configs_dir
    from fjdsc.experiment.build import initial_state

    data = yaml.safe_load((configs_dir() / "paper" / "baseline.yaml").read_text())
    data["robot"] = {"name": "two_link_fj", "gravity": [0.0, -9.8, 0.0]}
    data["reference"].update({"phase": 0.3, "offset": 0.2})
    del data["initial_state"]
    path = tmp_path / "exp.yaml"
    path.write_text(yaml.safe_dump(data))
    setup = build(load_experiment(path))
    q, dq, q_m, dq_m = setup.plant.split(setup.x0)
    q_d, dq_d, _ = setup.reference.sample(0.0)
    np.testing.assert_allclose(q, q_d)
    np.testing.assert_allclose(dq, dq_d)
    np.testing.assert_allclose(dq_m, dq_d)
    np.testing.assert_allclose(setup.plant.spring_torque(q, q_m), setup.rigid.gravity(q), atol=1e-12)
    explicit = initial_state({"q_m": [0.5, 0.5]}, setup.plant, setup.reference, str(path))
    np.testing.assert_allclose(setup.plant.split(explicit)[2], 0.5)


def test_wall_time_budget_stops_a_run():
    """A run over its wall-time budget stops early, marked diverged, with the reason."""
    for engine in ("cvodes", "scipy"):
        options = {"duration": 5.0, "max_wall_time": 1e-6, "engine": engine}
        result, metrics = run(build(load_experiment("paper/baseline", {"simulation": options})))
        assert metrics.diverged and "wall time" in metrics.message and result.t[-1] < 5.0, engine
