"""The slowest-stable-rate search: geometric bisection, the torque-gain wrapper, the CLI line, bad brackets, the
config's loop effects, bounded work at slow rates."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fjdsc.analysis.bisect import check_bracket, geometric_bisect
from fjdsc.analysis.min_rate import _ScaledTorque
from fjdsc.cli.main import main
from fjdsc.config import load_experiment
from fjdsc.controllers.base import Measurement, ReferenceSample
from fjdsc.errors import ConfigError
from fjdsc.experiment.build import build
from fjdsc.simulation import simulate
from fjdsc.simulation.compiled.graph import loop_functions


@settings(max_examples=60, deadline=None)
@given(boundary=st.floats(1.5, 9e4), tol=st.floats(0.01, 0.3))
def test_bisection_brackets_a_known_boundary(boundary, tol):
    """For the predicate f >= b, the final bracket holds b, is within tol, and passing is on the safe side."""
    b = geometric_bisect(lambda f: f >= boundary, 1.0, 1e5, tol)
    assert b.failing < boundary <= b.passing
    assert b.relative_width <= tol
    assert len(b.evaluations) <= math.ceil(math.log2(math.log(1e5) / math.log1p(tol))) + 1


def test_bisection_works_downwards():
    """A bracket given the other way round (passing below failing) finds the boundary too (a gain factor)."""
    b = geometric_bisect(lambda k: k <= 3.3, 10.0, 1.0, 0.05)
    assert b.passing <= 3.3 < b.failing and b.relative_width <= 0.05


@pytest.mark.parametrize("low, high, tol, key", [(-5.0, 100.0, 0.05, "--low"), (0.0, 100.0, 0.05, "--low"),
                                                 (100.0, -1.0, 0.05, "--high"), (100.0, 100.0, 0.05, "--low"),
                                                 (200.0, 100.0, 0.05, "--low"), (10.0, 100.0, 0.0, "--tol"),
                                                 (10.0, 100.0, 1.5, "--tol"), (math.inf, 100.0, 0.05, "--low")])
def test_bad_bracket_is_refused_naming_the_option(low, high, tol, key):
    """Non-positive or non-finite rates, low >= high and a tolerance outside (0, 1) name the option."""
    with pytest.raises(ConfigError) as info:
        check_bracket(low, high, tol)
    assert info.value.key == key and key in str(info.value)


def test_scaled_torque_scales_the_law_only():
    """The torque-gain wrapper gives k times the law's torque and the same controller-state derivative."""
    setup = build(load_experiment("paper/baseline"))
    k = 1.7
    plain = loop_functions(setup.plant, setup.controller, setup.reference, None)
    scaled = loop_functions(setup.plant, _ScaledTorque(setup.controller, k), setup.reference, None)
    rng = np.random.default_rng(3)
    x = setup.x0 + 0.1 * rng.standard_normal(8)
    xc = setup.controller.initial_state(0.0, Measurement(*setup.plant.split(x)),
                                        ReferenceSample(*setup.reference.sample(0.0)))
    y = np.concatenate([x, xc + 0.01 * rng.standard_normal(xc.size)])
    for t in (0.0, 0.37):
        u, dx = (np.array(v).ravel() for v in plain.law(t, y, plain.values))
        u_k, dx_k = (np.array(v).ravel() for v in scaled.law(t, y, scaled.values))
        assert np.allclose(u_k, k * u, rtol=1e-12) and np.allclose(dx_k, dx, rtol=1e-12)


def test_cli_prints_one_line_per_finding(capsys):
    """`fjdsc min-rate` on the paper's loop (0.2 s: its divergences come in the first 0.06 s) states one slowest stable
    rate, once, then the bisection's bracket named as such."""
    code = main(["-q", "min-rate", "paper/baseline", "--duration", "0.2", "--low", "10000", "--high", "80000",
                 "--tol", "0.1"])
    out = capsys.readouterr().out.splitlines()
    assert code == 0
    assert out[0].startswith("baseline: slowest stable rate ")
    assert sum("slowest stable" in line for line in out) == 1, out
    assert out[1].startswith("baseline: bisection bracket to 10%: unstable at ")
    assert any(line.startswith("baseline: margin at ") for line in out)
    assert all(line.startswith("baseline: ") for line in out) and len(out) >= 3
    rate = float(out[0].split("slowest stable rate ")[1].split(" kHz")[0]) * 1000
    unstable = float(out[1].split("unstable at ")[1].split(" kHz")[0]) * 1000
    passing = float(out[1].split("stable at ")[-1].split(" kHz")[0]) * 1000
    assert 10000 < unstable < passing < 80000 and passing / unstable <= 1.1 + 1e-3 * 2
    assert unstable < rate <= passing * (1 + 1e-3)  # the answer: never below an unstable rate tried


@pytest.mark.parametrize("argv, key", [(["--low", "-10"], "--low"), (["--low", "5000", "--high", "4000"], "--low"),
                                       (["--tol", "2"], "--tol"), (["--tol", "1e-9"], "--tol"),
                                       (["--low", "1"], "--low"), (["--high", "1e7"], "--high"),
                                       (["--low", "1e-300"], "--low"), (["--high", "1e300"], "--high"),
                                       (["--duration", "100", "--low", "0.01"], "--low")])
def test_cli_refuses_a_bad_bracket_in_one_line(argv, key, capsys):
    """A bad --low/--high/--tol (out of its range: at least 10 samples in the run, at most 1 MHz, tol in
    [0.001, 0.5]) exits 2 with one line naming the option, before anything runs."""
    assert main(["min-rate", "paper/baseline", *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and key in err[0] and ("expected" in err[0] or "must be below" in err[0]), err


def test_the_search_has_a_bounded_number_of_steps():
    """A bisection that cannot reach its tolerance (a predicate flipping at the float resolution) stops."""
    from fjdsc.analysis.bisect import MAX_STEPS

    b = geometric_bisect(lambda f: f >= 1.0, 0.5, 2.0, 1e-300)
    assert len(b.evaluations) == MAX_STEPS


def test_the_torque_limit_of_the_config_acts_in_the_search():
    """min-rate's runs have the config's loop effects: with a 1e-3 N.m limit no sampled run applies more (the
    limit was dropped before, and the answer was the one without it)."""
    from fjdsc.analysis.min_rate import RateStudy

    limited = load_experiment("paper/baseline", {"actuator": {"torque_limit": 1e-3}, "simulation": {"duration": 0.05}})
    free = load_experiment("paper/baseline", {"simulation": {"duration": 0.05}})
    trial_limited, trial_free = (RateStudy(build(e), math.inf).trial(50000.0) for e in (limited, free))
    assert np.max(trial_limited.peak_torque) <= 1e-3 * (1 + 1e-12)
    assert np.max(trial_free.peak_torque) > 1.0
    assert RateStudy(build(limited), math.inf).effects_text.startswith("torque limit")


def test_slow_rates_generate_bounded_code_with_the_same_numbers():
    """A sampled loop with many plant substeps per sample generates C of bounded size (the substeps as a loop; inlined,
    1000 substeps were 2.6 MB), and its run equals the inlined one bit for bit (one process)."""
    import casadi as ca

    import fjdsc.simulation.compiled.sampled as sampled
    from fjdsc.simulation import LoopCache

    setup = build(load_experiment("paper/baseline"))
    functions = loop_functions(setup.plant, setup.controller, setup.reference, setup.disturbance)
    n, k = setup.plant.n, setup.plant.state_size
    period = sampled.sample_period_function(functions, setup.controller, n, k, 0.1, 1000, ca.MX)
    generator = ca.CodeGenerator("x.c", {"with_header": False})
    generator.add(sampled._samples(period))
    assert len(generator.dump()) < 300_000
    options = dataclasses.replace(setup.experiment.options, mode="sampled", sample_rate=500.0, duration=0.2)
    runs = []
    for unrolled in (16, 1000):  # 20 substeps per sample: folded, then inlined
        runs.append(simulate(setup.plant, setup.controller, setup.reference, setup.x0, options, setup.disturbance,
                             cache=LoopCache(unrolled_substeps=unrolled)))
    assert "20 substeps" in runs[0].stats.method
    assert np.array_equal(runs[0].q, runs[1].q) and np.array_equal(runs[0].controller_state, runs[1].controller_state)


def test_cli_refuses_a_bracket_that_does_not_bracket(capsys):
    """A --low at which the loop is already stable is refused naming --low."""
    assert main(["min-rate", "paper/baseline", "--duration", "0.1", "--low", "60000", "--high", "90000"]) == 2
    assert "--low" in capsys.readouterr().err


def _trials(pattern: str) -> tuple:
    from fjdsc.analysis.min_rate import Trial

    return tuple(Trial(1000.0 * (i + 1), 1.0, c == "x", 5.0, 1.0 if c == "o" else math.inf, np.zeros(1), c == "o")
                 for i, c in enumerate(pattern))


@pytest.mark.parametrize("pattern, safe, monotone", [("xxooo", 3000.0, True), ("xoxoo", 4000.0, False),
                                                     ("ooooo", 1000.0, True), ("oxxxo", 5000.0, False)])
def test_safe_rate_and_monotonicity(pattern, safe, monotone):
    """The safe rate is the lowest from which every tried rate is stable; a stable rate below an unstable one is not
    monotone."""
    from fjdsc.analysis.bisect import Boundary
    from fjdsc.analysis.min_rate import GainMargin, RateFinding, safe_rate

    tried = _trials(pattern)
    assert safe_rate(tried) == safe
    finding = RateFinding("x", Boundary(1000.0, 2000.0), 0.05, 2.0, tried, None,
                          GainMargin(safe, 1.0, 1.0, True, True), None, None)
    assert finding.monotone is monotone
    assert any(("NOT monotone" in line) is (not monotone) for line in finding.lines())


def test_a_diverged_run_is_never_stable():
    """With no error criterion (factor inf) a run that diverges is still unstable, and one that does not is stable."""
    from fjdsc.analysis.min_rate import RateStudy

    study = RateStudy(build(load_experiment("paper/baseline", {"simulation": {"duration": 0.15}})), math.inf)
    slow, fast = study.trial(10000.0), study.trial(60000.0)
    assert slow.diverged and not slow.stable
    assert not fast.diverged and fast.stable


def test_a_long_delay_line_keeps_each_call_bounded():
    """A sampled loop carrying the longest delay line a config may ask for runs in calls whose outputs stay
    within CHUNK_VALUES numbers (one call of 2000 samples of a 10^5-sample line was 3 GB and ran the machine
    out of memory)."""
    import casadi as ca

    import fjdsc.simulation.compiled.sampled as sampled
    from fjdsc.loop_effects.delay import MAX_DELAY_SAMPLES

    setup = build(load_experiment("sampled/paper_arm_1khz_effects", {"delay": {"samples": MAX_DELAY_SAMPLES}}))
    functions = loop_functions(setup.plant, setup.controller, setup.reference, setup.disturbance, setup.effects)
    n, k = setup.plant.n, setup.plant.state_size
    period = sampled.sample_period_function(functions, setup.controller, n, k, 1e-3, 10, ca.MX, setup.effects)
    assert period.size1_in(0) * sampled.CHUNK > sampled.CHUNK_VALUES  # the bound binds at this length
    assert 1 <= sampled.chunk_length(period)
    assert sampled.chunk_length(period) * period.size1_in(0) <= sampled.CHUNK_VALUES
