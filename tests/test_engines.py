"""The compiled engines (CVODES continuous, compiled sampled) against the scipy reference engine."""

from __future__ import annotations

import time

import numpy as np
import pytest

from fjdsc.config import load_experiment
from fjdsc.errors import FjdscError
from fjdsc.experiment import build
from fjdsc.simulation import SimulationOptions, simulate


def _run(config, **simulation):
    setup = build(load_experiment(config, {"simulation": simulation}))
    return simulate(setup.plant, setup.controller, setup.reference, setup.x0, setup.experiment.options, setup.disturbance)


def test_unknown_engine_rejected():
    """An engine other than cvodes or scipy is refused, naming it and the choices."""
    with pytest.raises(FjdscError, match="engine must be one of cvodes, scipy, got 'euler'"):
        SimulationOptions(engine="euler")


@pytest.mark.parametrize("config", ["paper/baseline", "paper/disturbance", "paper/varying_gains"])
def test_cvodes_agrees_with_scipy_bdf(config):
    """CVODES on the compiled loop and scipy's BDF on the numpy law give the same run, within their tolerances."""
    a = _run(config, duration=0.4, engine="cvodes", rtol=1e-9, atol=1e-11)
    b = _run(config, duration=0.4, engine="scipy", rtol=1e-9, atol=1e-11)
    np.testing.assert_allclose(a.t, b.t)
    np.testing.assert_allclose(a.q, b.q, atol=1e-7)
    assert np.all(np.abs(a.theta_hat - b.theta_hat) <= 1e-5 * np.max(np.abs(b.theta_hat), axis=0) + 1e-12)
    np.testing.assert_allclose(a.u, b.u, atol=1e-5 * np.max(np.abs(b.u)))


def test_cvodes_stats_count_the_work():
    """CVODES reports steps, right-hand sides, Jacobians and factorisations, each positive."""
    stats = _run("paper/baseline", duration=0.2).stats
    assert stats.method.startswith("CVODES") and min(stats.steps, stats.nfev, stats.njev, stats.nlu) > 0


def test_cvodes_peak_torque_sees_bursts_between_samples():
    """The peak torque includes the burst between output samples: close to that on a 20x finer grid."""
    coarse = _run("paper/baseline", duration=0.1)
    fine = _run("paper/baseline", duration=0.1, output_rate=20000.0)
    assert np.all(coarse.peak_abs_torque > np.max(np.abs(coarse.u), axis=0) * 1.02)
    np.testing.assert_allclose(coarse.peak_abs_torque, fine.peak_abs_torque, rtol=0.01)


@pytest.mark.parametrize("engine", ["cvodes", "scipy"])
def test_leaving_the_bounds_stops_and_keeps_the_run(engine):
    """A run whose state leaves |x| <= limit stops there, diverged, keeping every sample before (all within)."""
    result = _run("paper/baseline", duration=1.0, divergence_limit=5.0, engine=engine)
    assert result.diverged and "state left |x| <= 5" in result.message
    assert 0.0 < result.t[-1] < 1.0
    x = np.hstack([result.q, result.dq, result.q_m, result.dq_m])
    assert np.all(np.abs(x[:-1]) <= 5.0)  # the scipy engine keeps the step that left, as its last sample


@pytest.mark.parametrize("config", ["configs/sampled/paper_arm_1khz.yaml", "configs/sampled/ur5_1khz.yaml"])
def test_compiled_sampled_mode_equals_controller_step(config):
    """The compiled sampled loop gives what Controller.step in a Python loop gives, to round-off."""
    a = _run(config, duration=0.2, engine="cvodes")
    b = _run(config, duration=0.2, engine="scipy")
    assert a.stats.method.startswith("sampled-rk4, compiled")
    np.testing.assert_allclose(a.t, b.t)
    for got, want in ((a.q, b.q), (a.dq_m, b.dq_m), (a.controller_state, b.controller_state), (a.u, b.u)):
        np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-9 * np.max(np.abs(want)))
    np.testing.assert_allclose(a.peak_abs_torque, b.peak_abs_torque, rtol=1e-9)


def test_compiled_sampled_divergence_is_caught():
    """The paper's gains sampled at 2 kHz diverge: the compiled run stops, diverged, with finite samples kept."""
    result = _run("paper/baseline", duration=2.0, mode="sampled", sample_rate=2000.0, engine="cvodes")
    assert result.diverged and result.t[-1] < 2.0
    assert np.all(np.isfinite(result.q)) and np.all(np.abs(result.q) <= 1e4)


def test_compiled_sampled_mode_without_a_compiler(monkeypatch):
    """Without a C compiler the sampled mode says so once and runs in CasADi's virtual machine, with the same samples."""
    import fjdsc.engine.sampled as sampled
    from fjdsc.errors import FjdscWarning

    monkeypatch.setenv("FJDSC_NO_CC", "1")
    monkeypatch.setattr(sampled, "_NOTICE_GIVEN", False)
    with pytest.warns(FjdscWarning, match="virtual machine"):
        a = _run("configs/sampled/paper_arm_1khz.yaml", duration=0.1, engine="cvodes")
    monkeypatch.delenv("FJDSC_NO_CC")
    b = _run("configs/sampled/paper_arm_1khz.yaml", duration=0.1, engine="scipy")
    np.testing.assert_allclose(a.q, b.q, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(a.u, b.u, rtol=1e-9, atol=1e-9 * np.max(np.abs(b.u)))


def test_config_engine_key_is_checked():
    """simulation.engine in a config is read as a string and an unknown one is refused with the file named."""
    from fjdsc.errors import ConfigError

    assert load_experiment("paper/baseline", {"simulation": {"engine": "scipy"}}).options.engine == "scipy"
    with pytest.raises(ConfigError, match="--set: simulation.engine: unknown value 'euler', expected 'cvodes' or 'scipy'"):
        load_experiment("paper/baseline", {"simulation": {"engine": "euler"}})
    with pytest.raises(ConfigError, match="simulation.engine"):
        load_experiment("paper/baseline", {"simulation": {"engine": 7}})


def test_cvodes_failure_keeps_what_was_computed(monkeypatch):
    """An integrator failure at t* stops the run there, diverged, keeping every output sample before t*."""
    import fjdsc.engine.cvodes as cvodes

    t_fail, build = 0.7234, cvodes._integrator

    class FailsAcross:
        """A CVODES call that fails when its window contains t_fail (as CasADi raises a CVODES error)."""

        def __init__(self, F, times):
            self.F, self.span = F, float(times[-1])

        def __call__(self, x0, p):
            start = float(np.ravel(p)[0])  # the parameter is (chunk start, the loop's numbers)
            if start <= t_fail < start + self.span:
                raise RuntimeError('Error in Function::call for "F": CVode returned "CV_CONV_FAILURE". Consult ...')
            return self.F(x0=x0, p=p)

        def stats(self):
            return self.F.stats()

    monkeypatch.setattr(cvodes, "_integrator", lambda f, rtol, atol, max_step, times: FailsAcross(build(f, rtol, atol, max_step, times), times))
    result = _run("paper/baseline", duration=2.0)
    assert result.diverged and "integrator failed at t=0.723 s: CV_CONV_FAILURE" in result.message
    np.testing.assert_allclose(result.t, np.arange(724) / 1000.0)
    reference = _run("paper/baseline", duration=0.723)
    np.testing.assert_allclose(result.q, reference.q, atol=1e-6)


@pytest.mark.parametrize("engine", ["cvodes", "scipy"])
def test_sampled_run_stops_at_its_wall_time_budget(engine):
    """A sampled run far too long for its budget stops, keeps what it computed and says why."""
    setup = build(load_experiment("paper/baseline", {"simulation": {
        "mode": "sampled", "sample_rate": 1e6, "duration": 100.0, "max_wall_time": 0.5, "engine": engine,
        "output_rate": 1000.0}}))
    start = time.perf_counter()
    result = simulate(setup.plant, setup.controller, setup.reference, setup.x0, setup.experiment.options)
    assert time.perf_counter() - start < 30.0
    assert result.diverged and "wall time" in result.message and 0 < result.t[-1] < 100.0
