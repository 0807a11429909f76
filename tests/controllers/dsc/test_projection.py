"""The optional projection of the DSC estimates (controller.projection) against its definition."""

from __future__ import annotations

import warnings

import casadi as ca
import numpy as np
import pytest

from fjdsc.config import load_experiment
from fjdsc.controllers.dsc.law import Projection, projected
from fjdsc.controllers.ops import NUMPY, casadi_ops
from fjdsc.errors import ConfigError, FjdscWarning
from fjdsc.experiment.build import build, run

#: Intervals the paper's start reaches within a fraction of a second (K̂⁻¹ and Ĵ rise above nominal in 0.3 s).
NARROW = {"theta2": {"lower_fraction": 0.5, "upper_fraction": 1.0},
          "theta3": {"lower": 0.0, "upper": 50.0},
          "theta4": {"lower_fraction": 0.75, "upper_fraction": 1.25}}
#: Largest excursion past a bound allowed to a continuous engine, as a fraction of the bound's magnitude:
#: the projection zeroes θ̂̇ once θ̂ is at the bound, so θ̂ can pass it by at most one integrator step's travel.
CONTINUOUS_SLACK = 1e-4


def _setup(projection, **simulation):
    overrides = {"simulation": {"duration": 0.3, **simulation}}
    if projection is not None:
        overrides["controller"] = {"projection": projection}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FjdscWarning)
        return build(load_experiment("paper/baseline", overrides))


def _excursion(setup, result) -> np.ndarray:
    """How far each estimate went past its interval (0 inside), relative to the bound's magnitude."""
    bounds = setup.controller.projection
    theta = setup.controller.estimates(result.controller_state)
    scale = np.maximum(np.abs(np.where(np.isfinite(bounds.upper), bounds.upper, 0.0)), 1e-12)
    return np.maximum(theta - bounds.upper, bounds.lower - theta).max(axis=0) / scale


def test_projected_derivative_follows_the_definition():
    """θ̂̇ is zeroed exactly where θ̂ is at a bound and θ̂̇ points out, and kept everywhere else."""
    rng = np.random.default_rng(3)
    lower, upper = -np.ones(200), np.ones(200)
    theta = rng.choice([-1.0, 1.0, 0.3, -1.5, 1.5], size=200)
    dtheta = rng.normal(size=200)
    got = projected(NUMPY, theta, dtheta, Projection(lower, upper))
    out = ((theta >= upper) & (dtheta > 0)) | ((theta <= lower) & (dtheta < 0))
    assert np.all(got[out] == 0.0)
    assert np.array_equal(got[~out], dtheta[~out])


def test_projection_is_the_same_law_in_numpy_and_casadi():
    """The symbolic projection (compiled engines) gives the numeric one's values."""
    rng = np.random.default_rng(4)
    bounds = Projection(np.array([-1.0, 0.0, -np.inf]), np.array([1.0, np.inf, 0.5]))
    th, d = ca.SX.sym("th", 3), ca.SX.sym("d", 3)
    f = ca.Function("p", [th, d], [projected(casadi_ops(), th, d, bounds), bounds.clip(th, casadi_ops())])
    for _ in range(50):
        theta = rng.choice([-1.0, 0.0, 1.0, 0.5, 2.0, -2.0], size=3)
        dtheta = rng.normal(size=3)
        dp, clipped = (np.array(v).ravel() for v in f(theta, dtheta))
        assert np.array_equal(dp, projected(NUMPY, theta, dtheta, bounds))
        assert np.array_equal(clipped, bounds.clip(theta))


@pytest.mark.parametrize("engine", ["cvodes", "scipy"])
def test_continuous_estimates_stay_in_their_intervals(engine):
    """Continuous runs keep θ̂ in the intervals (to an integrator step) while the same run without them leaves."""
    setup = _setup(NARROW, engine=engine)
    result, _ = run(setup)
    assert not result.diverged
    assert np.all(_excursion(setup, result) <= CONTINUOUS_SLACK)
    free = _setup(None, engine=engine)
    free_result, _ = run(free)
    assert _excursion(setup, free_result).max() > 0.1  # the intervals are reached: the test can fail


def test_sampled_estimates_never_leave_their_intervals():
    """The sampled loop (compiled and Controller.step) clips θ̂ into the intervals: no excursion at all."""
    for engine in ("cvodes", "scipy"):  # cvodes: the compiled sampled engine; scipy: Controller.step in a loop
        setup = _setup(NARROW, engine=engine, mode="sampled", sample_rate=50000.0, plant_substep=2e-5,
                       duration=0.1)
        result, _ = run(setup)
        assert not result.diverged
        assert np.all(_excursion(setup, result) <= 0.0)


def test_engines_agree_with_the_projection_on():
    """cvodes and scipy give the same projected estimates; the 50 kHz sampled loop is near them."""
    runs = {}
    for name, sim in (("cvodes", {}), ("scipy", {"engine": "scipy"}),
                      ("sampled", {"mode": "sampled", "sample_rate": 50000.0, "plant_substep": 2e-5})):
        setup = _setup(NARROW, duration=0.1, **sim)
        result, _ = run(setup)
        runs[name] = setup.controller.estimates(result.controller_state)[-1]
    scale = np.abs(runs["cvodes"]) + 1e-9
    assert np.all(np.abs(runs["scipy"] - runs["cvodes"]) <= 1e-3 * scale + 1e-9)
    assert np.all(np.abs(runs["sampled"] - runs["cvodes"]) <= 0.05 * scale + 1e-9)


def test_wide_intervals_leave_the_run_unchanged():
    """Intervals never reached change nothing: the run equals the paper's law without projection."""
    wide = {k: {"lower": -1e6, "upper": 1e6} for k in ("theta1", "theta2", "theta3", "theta4")}
    a, _ = run(_setup(wide))
    b, _ = run(_setup(None))
    assert np.array_equal(a.controller_state, b.controller_state)
    assert np.array_equal(a.u, b.u)


def test_initial_estimates_outside_start_clipped_with_a_warning():
    """θ̂(0) = 0 below a lower bound starts at the bound, and the user is told."""
    with pytest.warns(FjdscWarning, match="outside the projection"):
        setup = build(load_experiment("paper/baseline", {"controller": {"projection": NARROW}}))
    th = setup.controller.theta_hat0
    assert np.allclose(th.theta4, 0.75 * setup.plant.motor_inertia)
    assert np.allclose(th.theta2, 0.5 / setup.plant.stiffness)


@pytest.mark.parametrize("projection, key", [
    ({"theta4": {"lower": 0.02, "upper": 0.01}}, "controller.projection.theta4"),
    ({"theta2": {"lower_fraction": 2.0, "upper_fraction": 0.5}}, "controller.projection.theta2"),
    ({"theta3": {"lower": [1.0, 200.0], "upper": 100.0}}, "controller.projection.theta3"),
    ({"theta1": {"lower": [0.0, 0.0]}}, "controller.projection.theta1.lower"),
    ({"theta4": {"lower_fraction": 0.5}}, "controller.projection.theta4"),
    ({"theta4": {"lower": 0.01, "lower_fraction": 0.5, "upper_fraction": 2}}, "controller.projection.theta4"),
])
def test_bad_bounds_are_refused_naming_the_key(projection, key):
    """lower > upper, a wrong size, or a half-given form is a ConfigError naming the key."""
    with pytest.raises(ConfigError) as info:
        build(load_experiment("paper/baseline", {"controller": {"projection": projection}}))
    assert key in str(info.value)
    assert "\n" not in str(info.value)


def test_dsc_known_runs_unchanged():
    """dsc_known (which inherits the adaptive DSC) still builds and runs, with no projection."""
    from fjdsc.controllers import controller_class
    from fjdsc.simulation import simulate

    setup = _setup(None, duration=0.05)
    known = controller_class("dsc_known")(setup.rigid, setup.base, setup.controller.gains, setup.nominal)
    assert known.projection is None
    result = simulate(setup.plant, known, setup.reference, setup.x0, setup.experiment.options)
    assert not result.diverged
    assert np.array_equal(known.block(result.controller_state, "theta_hat4")[-1], setup.plant.motor_inertia)
