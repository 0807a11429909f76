"""The slowest-stable-rate search: geometric bisection, the torque-gain wrapper, the CLI line, bad brackets."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fjdsc.cli import main
from fjdsc.config import load_experiment
from fjdsc.controllers.base import Measurement, ReferenceSample
from fjdsc.engine.graph import loop_functions
from fjdsc.errors import ConfigError
from fjdsc.experiment import build
from fjdsc.real_loop.bisect import check_bracket, geometric_bisect
from fjdsc.real_loop.min_rate import _ScaledTorque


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
    xc = setup.controller.initial_state(0.0, Measurement(*setup.plant.split(x)), ReferenceSample(*setup.reference.sample(0.0)))
    y = np.concatenate([x, xc + 0.01 * rng.standard_normal(xc.size)])
    for t in (0.0, 0.37):
        u, dx = (np.array(v).ravel() for v in plain.law(t, y, plain.values))
        u_k, dx_k = (np.array(v).ravel() for v in scaled.law(t, y, scaled.values))
        assert np.allclose(u_k, k * u, rtol=1e-12) and np.allclose(dx_k, dx, rtol=1e-12)


def test_cli_prints_one_line_per_finding(capsys):
    """`fjdsc min-rate` on the paper's loop (0.2 s: its divergences come in the first 0.06 s) prints its findings."""
    code = main(["-q", "min-rate", "paper/baseline", "--duration", "0.2", "--low", "10000", "--high", "80000",
                 "--tol", "0.1"])
    out = capsys.readouterr().out.splitlines()
    assert code == 0
    assert out[0].startswith("baseline: slowest stable rate ") and "to 10%" in out[0]
    assert any(line.startswith("baseline: margin at ") for line in out)
    assert all(line.startswith("baseline: ") for line in out) and len(out) >= 3
    rate = float(out[0].split("slowest stable rate ")[1].split(" kHz")[0]) * 1000
    unstable = float(out[0].split("unstable at ")[1].split(" kHz")[0]) * 1000
    assert 10000 < unstable < rate < 80000 and rate / unstable <= 1.1 + 1e-3 * 2


@pytest.mark.parametrize("argv, key", [(["--low", "-10"], "--low"), (["--low", "5000", "--high", "4000"], "--low"),
                                       (["--tol", "2"], "--tol")])
def test_cli_refuses_a_bad_bracket_in_one_line(argv, key, capsys):
    """A bad --low/--high/--tol exits 2 with one line naming the option, before anything runs."""
    assert main(["min-rate", "paper/baseline", *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and key in err[0]


def test_cli_refuses_a_bracket_that_does_not_bracket(capsys):
    """A --low at which the loop is already stable is refused naming --low."""
    assert main(["min-rate", "paper/baseline", "--duration", "0.1", "--low", "60000", "--high", "90000"]) == 2
    assert "--low" in capsys.readouterr().err


def _trials(pattern: str) -> tuple:
    from fjdsc.real_loop.min_rate import Trial

    return tuple(Trial(1000.0 * (i + 1), 1.0, c == "x", 5.0, 1.0 if c == "o" else math.inf, np.zeros(1), c == "o")
                 for i, c in enumerate(pattern))


@pytest.mark.parametrize("pattern, safe, monotone", [("xxooo", 3000.0, True), ("xoxoo", 4000.0, False),
                                                     ("ooooo", 1000.0, True), ("oxxxo", 5000.0, False)])
def test_safe_rate_and_monotonicity(pattern, safe, monotone):
    """The safe rate is the lowest from which every tried rate is stable; a stable rate below an unstable one is not monotone."""
    from fjdsc.real_loop.bisect import Boundary
    from fjdsc.real_loop.min_rate import GainMargin, RateFinding, safe_rate

    tried = _trials(pattern)
    assert safe_rate(tried) == safe
    finding = RateFinding("x", Boundary(1000.0, 2000.0), 0.05, 2.0, tried, None,
                          GainMargin(safe, 1.0, 1.0, True, True), None, None)
    assert finding.monotone is monotone
    assert any(("NOT monotone" in line) is (not monotone) for line in finding.lines())


def test_a_diverged_run_is_never_stable():
    """With no error criterion (factor inf) a run that diverges is still unstable, and one that does not is stable."""
    from fjdsc.real_loop.min_rate import RateStudy

    study = RateStudy(build(load_experiment("paper/baseline", {"simulation": {"duration": 0.15}})), math.inf)
    slow, fast = study.trial(10000.0), study.trial(60000.0)
    assert slow.diverged and not slow.stable
    assert not fast.diverged and fast.stable
