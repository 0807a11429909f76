"""``fjdsc.paper.law_count``: the calls one law evaluation makes into the rigid model, counted on a twin."""

from __future__ import annotations

import numpy as np

from fjdsc.config import load_experiment
from fjdsc.experiment.build import build, run
from fjdsc.paper.law_count import CountingModel, LawCount, count_law_calls


def test_law_uses_the_model_only_through_one_regressor_call():
    """One evaluation of the control law makes one regressor evaluation and no call of D, C, G or dynamics."""
    setup = build(load_experiment("paper/baseline", {"simulation": {"duration": 0.02}}))
    result, _ = run(setup)
    rigid = setup.controller.rigid
    assert count_law_calls(setup, result) == LawCount(regressor=1, model=0)
    assert setup.controller.rigid is rigid  # the run's controller is not touched: a twin is counted


def test_a_controller_other_than_the_dsc_is_not_counted():
    """The count is the paper's DSC's: another controller gives None, which the claim shows as not checkable."""
    setup = build(load_experiment("paper/baseline", {"controller": {"type": "pd_gravity"},
                                                     "simulation": {"duration": 0.02}}))
    result, _ = run(setup)
    assert count_law_calls(setup, result) is None


def test_the_counting_model_counts_each_method_by_name(baseline_setup):
    """CountingModel passes each call through and counts it under the method's name; attributes are not counted."""
    model = CountingModel(baseline_setup.rigid)
    n = model.n
    q = np.zeros(n)
    assert np.array_equal(model.gravity(q), baseline_setup.rigid.gravity(q))
    model.gravity(q)
    assert model.calls == {"gravity": 2} and model.count(lambda name: name == "gravity") == 2
