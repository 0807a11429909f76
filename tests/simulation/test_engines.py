"""The compiled engines (CVODES continuous, compiled sampled) against the scipy reference engine."""

from __future__ import annotations

import numpy as np
import pytest

from fjdsc.config import load_experiment
from fjdsc.errors import FjdscError
from fjdsc.experiment.build import build
from fjdsc.reference import Reference
from fjdsc.simulation import DEFAULT_CACHE, LoopCache, SimulationOptions, simulate


def _run(config, cache: LoopCache = DEFAULT_CACHE, **simulation):
    setup = build(load_experiment(config, {"simulation": simulation}))
    return simulate(setup.plant, setup.controller, setup.reference, setup.x0, setup.experiment.options,
                    setup.disturbance, cache=cache)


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
    """Without a C compiler the sampled mode says so and runs in CasADi's virtual machine, with the same samples."""
    from fjdsc.errors import FjdscWarning

    monkeypatch.setenv("FJDSC_NO_CC", "1")
    with pytest.warns(FjdscWarning, match="virtual machine"):
        a = _run("configs/sampled/paper_arm_1khz.yaml", LoopCache(), duration=0.1, engine="cvodes")
    monkeypatch.delenv("FJDSC_NO_CC")
    b = _run("configs/sampled/paper_arm_1khz.yaml", duration=0.1, engine="scipy")
    np.testing.assert_allclose(a.q, b.q, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(a.u, b.u, rtol=1e-9, atol=1e-9 * np.max(np.abs(b.u)))


def test_config_engine_key_is_checked():
    """simulation.engine in a config is read as a string and an unknown one is refused with the file named."""
    from fjdsc.errors import ConfigError

    assert load_experiment("paper/baseline", {"simulation": {"engine": "scipy"}}).options.engine == "scipy"
    with pytest.raises(ConfigError,
                       match="--set: simulation.engine: unknown value 'euler', expected 'cvodes' or 'scipy'"):
        load_experiment("paper/baseline", {"simulation": {"engine": "euler"}})
    with pytest.raises(ConfigError, match="simulation.engine"):
        load_experiment("paper/baseline", {"simulation": {"engine": 7}})


def test_cvodes_failure_keeps_what_was_computed():
    """An integrator failure at t* stops the run there, diverged, keeping every output sample before t*."""
    t_fail = 0.7234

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

    class FailingCache(LoopCache):
        """A cache whose CVODES integrators fail across t_fail."""

        def kept(self, store, key, build):
            built = super().kept(store, key, build)
            return FailsAcross(built, np.frombuffer(key[-1])) if key[0] == "cvodes" else built

    result = _run("paper/baseline", FailingCache(), duration=2.0)
    assert result.diverged and "integrator failed at t=0.723 s: CV_CONV_FAILURE" in result.message
    np.testing.assert_allclose(result.t, np.arange(724) / 1000.0)
    reference = _run("paper/baseline", duration=0.723)
    np.testing.assert_allclose(result.q, reference.q, atol=1e-6)


class TickingClock:
    """A fake wall clock [s]: each reading finds ``tick`` seconds more gone (``tick=0``: time stands still)."""

    def __init__(self, tick: float = 1.0) -> None:
        self.tick, self.now = tick, 0.0

    def __call__(self) -> float:
        self.now += self.tick
        return self.now


BUDGET_RUNS = {  # (engine, mode): the config and its --set simulation values; each run long enough to be cut
    ("cvodes", "continuous"): ("paper/baseline", {"duration": 0.3}),
    ("scipy", "continuous"): ("paper/baseline", {"duration": 0.3}),
    ("cvodes", "sampled"): ("configs/sampled/paper_arm_1khz.yaml", {"duration": 0.3}),
    ("scipy", "sampled"): ("configs/sampled/paper_arm_1khz.yaml", {"duration": 0.3}),
}


def _budget_run(engine: str, mode: str, clock: TickingClock | None, max_wall_time: float = 600.0):
    config, simulation = BUDGET_RUNS[engine, mode]
    setup = build(load_experiment(config, {"simulation": {**simulation, "engine": engine, "mode": mode,
                                                          "max_wall_time": max_wall_time}}))
    extra = {} if clock is None else {"clock": clock}
    return simulate(setup.plant, setup.controller, setup.reference, setup.x0, setup.experiment.options, **extra)


@pytest.mark.parametrize(("engine", "mode"), list(BUDGET_RUNS))
def test_run_stops_at_its_wall_time_budget_on_the_given_clock(engine, mode):
    """A run whose clock is past its budget at the first check stops there, says why, and keeps the samples before."""
    free = _budget_run(engine, mode, None)
    assert not free.diverged
    cut = _budget_run(engine, mode, TickingClock(1.0), max_wall_time=0.5)  # each reading: 1 s more than the budget
    assert cut.diverged and "stopped after 0.5 s of wall time" in cut.message, cut.message
    assert cut.t[-1] < free.t[-1] and len(cut.t) >= 1
    same = np.isin(cut.t, free.t)  # the output samples the two runs share (the cut run may add its last instant)
    assert same[:-1].all()
    np.testing.assert_array_equal(cut.q[same], free.q[: int(same.sum())])  # one process: the same numbers, bit for bit
    assert cut.stats.wall_time_s >= 1.0  # read from the same clock


@pytest.mark.parametrize(("engine", "mode"), list(BUDGET_RUNS))
def test_run_ignores_the_real_clock_when_given_one(engine, mode):
    """On a clock that stands still a budget of 1e-9 s never runs out: the budget reads the given clock only."""
    still = _budget_run(engine, mode, TickingClock(0.0), max_wall_time=1e-9)
    assert not still.diverged and still.t[-1] == pytest.approx(BUDGET_RUNS[engine, mode][1]["duration"])
    assert still.stats.wall_time_s == 0.0



class RationalReference(Reference):
    """q_d = A t² / (1 + t²) per joint [rad]: no sinusoid, written once for numbers and for ``ops``."""

    def __init__(self, amplitude: np.ndarray) -> None:
        self.amplitude = np.asarray(amplitude, dtype=float)
        self.n = len(self.amplitude)

    def sample(self, t, ops=None):
        a = self.amplitude if ops is None else ops.const(self.amplitude)
        d = 1.0 + t * t
        return a * t * t / d, a * 2.0 * t / (d * d), a * (2.0 - 6.0 * t * t) / (d * d * d)


@pytest.mark.parametrize("mode", ["continuous", "sampled"])
def test_any_reference_with_sample_on_ops_runs_on_both_engines(mode):
    """A Reference subclass that is no sinusoid runs on the compiled engine and on scipy, and the two agree."""
    runs = []
    for engine in ("cvodes", "scipy"):
        setup = build(load_experiment("configs/sampled/paper_arm_1khz.yaml" if mode == "sampled" else "paper/baseline",
                                      {"simulation": {"duration": 0.3, "engine": engine, "rtol": 1e-9, "atol": 1e-11}}))
        reference = RationalReference([0.8, -0.5])
        runs.append(simulate(setup.plant, setup.controller, reference, setup.x0, setup.experiment.options,
                             cache=LoopCache()))
    compiled, python = runs
    assert not compiled.diverged and not python.diverged
    np.testing.assert_allclose(compiled.q_d, python.q_d, rtol=0, atol=1e-15)
    np.testing.assert_allclose(compiled.q, python.q, atol=1e-7)
    np.testing.assert_allclose(compiled.u, python.u, atol=1e-5 * np.max(np.abs(python.u)))


def test_a_reference_of_numbers_only_is_refused_by_the_compiled_engine():
    """A Reference whose sample takes no ``ops`` is refused by the cvodes engine, naming what to implement."""
    class NumbersOnly(Reference):
        n = 2

        def sample(self, t):  # type: ignore[override]
            return np.zeros(2), np.zeros(2), np.zeros(2)

    setup = build(load_experiment("paper/baseline", {"simulation": {"duration": 0.1}}))
    with pytest.raises(FjdscError, match=r"NumbersOnly.sample\(t, ops\)"):
        simulate(setup.plant, setup.controller, NumbersOnly(), setup.x0, setup.experiment.options, cache=LoopCache())
