"""``fjdsc.paper.comparison_checks``: each comparative criterion against comparison rows built to pass or fail it."""

from __future__ import annotations

import numpy as np
import pytest

from fjdsc.compare.run import CompareRow
from fjdsc.paper import comparison_checks as checks
from fjdsc.paper.claims import CLAIMS
from fjdsc.paper.comparison import DSC, NN, Comparison
from fjdsc.paper.evidence import Evidence, NotCheckable, Verdict


def _row(kind: str, error: float, cost: float = 1.0, ops: int = 100, status: str = "ok") -> CompareRow:
    """A row whose errors are ``error`` on both links [rad] and whose costs scale with ``cost``."""
    return CompareRow(controller=kind, status=status, max_abs_error=[error, 0.5 * error],
                      steady_max_abs_error=[0.1 * error, 0.05 * error], rms_error=[0.3 * error, 0.1 * error],
                      max_abs_torque=[1.0, 1.0], rms_torque=[1.0, 1.0], max_abs_deflection=[0.1, 0.1],
                      state_size=10, graph_ops=ops, graph_eval_us=cost, law_cpu_us=cost, step_cpu_us=cost,
                      run_cpu_s=0.1 * cost)


def _evidence(dsc: CompareRow, nn: CompareRow, duration: float = 5.0) -> Evidence:
    rows = (dsc, nn, _row("singular_perturbation", 0.3))
    return Evidence({}, comparison=Comparison("baseline", rows, np.ones(2), duration))


def test_nn_error_holds_only_above_twenty_percent_of_the_amplitude():
    assert checks.nn_error(_evidence(_row(DSC, 0.17), _row(NN, 0.25))).verdict is Verdict.HOLDS
    assert checks.nn_error(_evidence(_row(DSC, 0.17), _row(NN, 0.19))).verdict is Verdict.DOES_NOT_HOLD
    diverged = _row(NN, 0.05, status="diverged")
    assert checks.nn_error(_evidence(_row(DSC, 0.17), diverged)).verdict is Verdict.HOLDS


def test_nn_time_holds_at_twice_the_run_cpu_time():
    assert checks.nn_time(_evidence(_row(DSC, 0.1, cost=1.0), _row(NN, 0.3, cost=2.0))).verdict is Verdict.HOLDS
    assert checks.nn_time(_evidence(_row(DSC, 0.1, cost=1.0), _row(NN, 0.3, cost=1.9))).verdict \
        is Verdict.DOES_NOT_HOLD


def test_simpler_and_faster_need_all_three_costs_lower():
    ev = _evidence(_row(DSC, 0.1, cost=1.0, ops=100), _row(NN, 0.3, cost=1.5, ops=300))
    assert checks.simpler_faster(ev).verdict is Verdict.HOLDS and checks.faster(ev).verdict is Verdict.HOLDS
    more_ops = _evidence(_row(DSC, 0.1, cost=1.0, ops=400), _row(NN, 0.3, cost=1.5, ops=300))
    assert checks.simpler_faster(more_ops).verdict is Verdict.DOES_NOT_HOLD
    assert checks.faster(more_ops).verdict is Verdict.HOLDS  # "faster" is about time only
    slower = _evidence(_row(DSC, 0.1, cost=2.0), _row(NN, 0.3, cost=1.5, ops=300))
    assert checks.faster(slower).verdict is Verdict.DOES_NOT_HOLD


def test_less_error_needs_every_figure_lower_on_every_link():
    assert checks.less_error(_evidence(_row(DSC, 0.1), _row(NN, 0.3))).verdict is Verdict.HOLDS
    assert checks.less_error(_evidence(_row(DSC, 0.3), _row(NN, 0.1))).verdict is Verdict.DOES_NOT_HOLD
    dsc_diverged = _row(DSC, 0.1, status="diverged")
    assert checks.less_error(_evidence(dsc_diverged, _row(NN, 0.3))).verdict is Verdict.DOES_NOT_HOLD


@pytest.mark.parametrize("check", [checks.nn_error, checks.nn_time, checks.simpler_faster, checks.less_error,
                                   checks.faster])
def test_missing_or_short_comparisons_cannot_be_checked(check):
    with pytest.raises(NotCheckable, match="no comparison"):
        check(Evidence({}))
    with pytest.raises(NotCheckable, match="T ≥ 2 s"):
        check(_evidence(_row(DSC, 0.1), _row(NN, 0.3), duration=0.3))
    failed = CompareRow(controller=NN, status="failed", message="planted")
    with pytest.raises(NotCheckable, match="planted"):
        check(_evidence(_row(DSC, 0.1), failed))


def test_every_comparative_claim_is_in_the_report():
    keys = {cl.key for cl in CLAIMS}
    assert {"nn_error", "nn_time", "abstract_faster", "less_error", "faster"} <= keys
