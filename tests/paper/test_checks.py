"""``fjdsc.paper.checks`` on synthetic runs: each verdict follows its criterion (``fjdsc.paper.criteria``)."""

from __future__ import annotations

import numpy as np
import pytest

from fjdsc.paper import criteria as c
from fjdsc.paper.builder import STYLE
from fjdsc.paper.bursts import BurstEvidence
from fjdsc.paper.claims import evaluate_claim
from fjdsc.paper.evidence import Evidence, Verdict
from fjdsc.report.render import css_class
from tests.paper.synthetic import burst_run, claim, pulse, record


@pytest.mark.parametrize(("peak", "expected"), [(0.14, Verdict.HOLDS), (0.16, Verdict.DOES_NOT_HOLD)])
def test_beginning_phase_verdict_follows_15_percent(baseline_setup, peak, expected):
    """The beginning-phase claim holds below 15 % of the amplitude and fails above it."""
    ev = Evidence({"baseline": record(baseline_setup, "baseline", pulse(peak, 0.01))})
    assert evaluate_claim(claim("beginning_15"), ev).verdict is expected


@pytest.mark.parametrize(
    ("steady", "small", "level"),
    [
        (0.01, Verdict.HOLDS, Verdict.BETTER),
        (0.05, Verdict.HOLDS, Verdict.HOLDS),
        (0.09, Verdict.DOES_NOT_HOLD, Verdict.DOES_NOT_HOLD),
    ],
)
def test_about_5_percent_verdicts_follow_their_bands(baseline_setup, steady, small, level):
    """'Small' means ≤ 7.5 % of A; 'about 5 %' as a level: 2.5-7.5 % of A holds, above fails, below is better."""
    ev = Evidence({"baseline": record(baseline_setup, "baseline", pulse(0.1, steady))})
    assert evaluate_claim(claim("fig2_small"), ev).verdict is small
    assert evaluate_claim(claim("fig2_level"), ev).verdict is level


def test_errors_smaller_than_the_papers_are_said_so_and_not_coloured_as_failures(baseline_setup):
    """Steady errors below the paper's level read 'smaller than the paper's', with no 'likely cause' of a failure,
    and get their own table colour, not the red of 'does not hold'."""
    ev = Evidence({"baseline": record(baseline_setup, "baseline", pulse(0.1, 0.01))})
    res = evaluate_claim(claim("fig2_level"), ev)
    assert res.outcome.measured.startswith("smaller than the paper's") and "link 1, 2" in res.outcome.measured
    assert "Likely cause" not in res.remarks

    cls = css_class(res.verdict.value)
    assert cls != css_class(Verdict.DOES_NOT_HOLD.value) and f"td.{cls}" in STYLE


def test_weak_within_01s_uses_the_last_excursion(baseline_setup):
    """The 0.1 s claim fails when |e| exceeds 7.5 % of A after 0.1 s, and holds when it does not."""
    late = record(baseline_setup, "disturbance", lambda t: np.where(t > 0.5, 0.08, 0.0)[:, None] * np.ones(2))
    early = record(baseline_setup, "disturbance", pulse(0.2, 0.02))
    assert evaluate_claim(claim("fig5_weak"), Evidence({"disturbance": late})).verdict is Verdict.DOES_NOT_HOLD
    assert evaluate_claim(claim("fig5_weak"), Evidence({"disturbance": early})).verdict is Verdict.HOLDS


def test_missing_run_or_short_run_cannot_be_checked(baseline_setup):
    """A claim whose run is absent, or too short for its window, is 'cannot be checked' with the reason."""
    base = record(baseline_setup, "baseline", pulse(0.1, 0.01))
    res = evaluate_claim(claim("fig4_small"), Evidence({"baseline": base}))
    assert res.verdict is Verdict.CANNOT_BE_CHECKED and "varying_gains" in res.outcome.measured
    short = record(baseline_setup, "baseline", pulse(0.1, 0.01), duration=1.5)
    res = evaluate_claim(claim("fig2_small"), Evidence({"baseline": short}))
    assert res.verdict is Verdict.CANNOT_BE_CHECKED and "too short" in res.outcome.measured


def test_decreasing_errors_need_strict_order(baseline_setup):
    """Figure 3's claim holds only when RMS error falls strictly from 0 % to 50 % to 80 % on every link."""
    runs = {name: record(baseline_setup, name, pulse(0.1, s)) for name, s in zip(c.INITIAL_RUNS, (0.03, 0.02, 0.01))}
    assert evaluate_claim(claim("fig3_decrease"), Evidence(runs)).verdict is Verdict.HOLDS
    runs["initial_80"] = record(baseline_setup, "initial_80", pulse(0.1, 0.04))
    assert evaluate_claim(claim("fig3_decrease"), Evidence(runs)).verdict is Verdict.DOES_NOT_HOLD


@pytest.mark.parametrize(("nfev", "within"), [((1000, 1100, 950), "yes"), ((1000, 2000, 1000), "no")])
def test_equal_computing_times_cannot_be_checked_on_fjdscs_own_integrator(baseline_setup, nfev, within):
    """'Equal almost' is 'cannot be checked' (the paper's solver is unknown) whatever fjdsc's counts; the counts,
    whether each is within ±20 % of the mean, and the reason are shown."""
    runs = {}
    for name, count in zip(c.INITIAL_RUNS, nfev):
        run = record(baseline_setup, name, pulse(0.1, 0.01))
        run.metrics.solver.nfev = count
        runs[name] = run
    res = evaluate_claim(claim("fig3_times"), Evidence(runs))
    assert res.verdict is Verdict.CANNOT_BE_CHECKED
    measured = res.outcome.measured
    assert f"{nfev[1]} RHS evaluations" in measured and f"RHS evaluations {within}" in measured
    assert "does not state its Simulink solver" in measured


@pytest.mark.parametrize(("before", "expected"), [(150.0, Verdict.HOLDS), (50.0, Verdict.DOES_NOT_HOLD)])
def test_bursts_cause_compares_the_growth_before_a_burst_with_the_calm_runs(before, expected):
    """The cause holds when the growth just before each burst exceeds every burst-free run's largest growth."""
    calm = lambda t: 60.0 * np.sin(2 * np.pi * t)  # noqa: E731 - positive half of every period, peak 60 1/s
    burst = lambda t: np.where((t > 7.2) & (t < 7.4), before, calm(t))  # noqa: E731
    ev = BurstEvidence(20.0, {"disturbance": burst_run("disturbance", [7.4], burst, diverged=True),
                              "bounded/disturbance": burst_run("bounded/disturbance", [], calm)})
    outcome = evaluate_claim(claim("bursts_cause"), Evidence({}, bursts=ev))
    assert outcome.verdict is expected
    assert "q_2 50 %" in outcome.outcome.measured
    bounded = evaluate_claim(claim("bounded_projection"), Evidence({}, bursts=ev))
    assert bounded.verdict is Verdict.HOLDS
    assert evaluate_claim(claim("bounded_20s"), Evidence({}, bursts=ev)).verdict is Verdict.DOES_NOT_HOLD


@pytest.mark.parametrize(("before", "rise", "expected"), [
    (66.0, 0.0, Verdict.CANNOT_BE_CHECKED),  # +10 %: a margin a longer run or another integrator may erase
    (150.0, 1.0, Verdict.CANNOT_BE_CHECKED),  # +150 % over a burst-free growth that still rises at the end
    (150.0, 0.0, Verdict.HOLDS),
    (59.0, 1.0, Verdict.DOES_NOT_HOLD),
])
def test_bursts_cause_needs_a_clear_margin_over_a_settled_ceiling(before, rise, expected):
    """The cause is not decided on a thin margin or against a burst-free growth still rising; the margin is stated."""
    calm = lambda t: 60.0 * np.where(t < 15.0, 1.0, 1.0 + rise * (t - 15.0) / 5.0) * np.sin(2 * np.pi * t)  # noqa: E731
    burst = lambda t: np.where((t > 7.2) & (t < 7.4), before, 0.5 * calm(t))  # noqa: E731
    ev = BurstEvidence(20.0, {"disturbance": burst_run("disturbance", [7.4], burst, diverged=True),
                              "bounded/disturbance": burst_run("bounded/disturbance", [], calm)})
    outcome = evaluate_claim(claim("bursts_cause"), Evidence({}, bursts=ev))
    assert outcome.verdict is expected
    calm_max = calm(np.arange(0, 20.0 + 1e-9, 0.01)).max()
    assert f"({before / calm_max - 1:+.0%} over the burst-free runs)" in outcome.outcome.measured
    assert ("still rising" in outcome.outcome.measured) is bool(rise)
