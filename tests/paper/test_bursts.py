"""``fjdsc.paper.bursts``: estimates resting on their projection bounds, named as the claims table shows them."""

from __future__ import annotations

import numpy as np

from fjdsc.config import load_experiment
from fjdsc.experiment.build import build
from fjdsc.paper.bursts import BurstEvidence, resting_on_bounds
from fjdsc.paper.claims import evaluate_claim
from fjdsc.paper.evidence import Evidence
from tests.paper.synthetic import burst_run, claim


def test_estimates_resting_on_their_projection_bounds_are_named_with_the_time_they_reach_them():
    """resting_on_bounds names the estimate, joint, bound (as a fraction of the true value) and the time from which
    it stays there; the bounded_projection row says it; an estimate that leaves its bound is not named."""
    setup = build(load_experiment("paper/bounded/baseline"))
    ctl, n = setup.controller, setup.rigid.n
    t = np.arange(0, 20.0 + 1e-9, 0.01)
    middle = np.where(np.isfinite(ctl.projection.upper), 0.5 * (ctl.projection.lower + ctl.projection.upper), 1.0)
    x = np.hstack([np.zeros((len(t), 2 * n)), np.tile(middle, (len(t), 1))])
    th2, th4 = ctl.block(x, "theta_hat2"), ctl.block(x, "theta_hat4")  # views into x
    th2[t >= 12.0, 0] = 1.5 / setup.plant.stiffness[0] * (1 + 1e-7)  # K̂⁻¹1 a hair past 1.5 K⁻¹ from 12 s
    th4[t >= 15.0, 1] = 2.0 * setup.plant.motor_inertia[1]  # Ĵ2 on 2 J from 15 s
    th4[(t >= 3.0) & (t < 5.0), 0] = 0.75 * setup.plant.motor_inertia[0]  # Ĵ1 touches 0.75 J, then leaves
    rest = resting_on_bounds(setup, t, x)
    assert [r.describe() for r in rest] == ["K̂⁻¹1 on its upper bound 1.5 K⁻¹ from t = 12.0 s",
                                            "Ĵ2 on its upper bound 2 J from t = 15.0 s"]
    run = burst_run("bounded/baseline", [], lambda t: 0.0 * t)
    run.resting = rest
    ev = BurstEvidence(20.0, {"bounded/baseline": run})
    measured = evaluate_claim(claim("bounded_projection"), Evidence({}, bursts=ev)).outcome.measured
    assert "resting on the projection: K̂⁻¹1 on its upper bound 1.5 K⁻¹ from t = 12.0 s; Ĵ2" in measured
