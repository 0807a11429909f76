"""Compiled loops shared across runs: the loop's numbers are inputs of its functions, its structure the key.

A run on a loop built for another run (other gains, K, J, reference) must give exactly what the
same run gives on a loop built for it alone; what the inputs do not cover must not share."""

from __future__ import annotations

import numpy as np
import pytest

from fjdsc.config import load_experiment
from fjdsc.experiment.build import build
from fjdsc.simulation import LoopCache, simulate
from fjdsc.simulation.compiled.graph import loop_functions

#: Numbers of the paper's run that the compiled loop takes as inputs.
OTHER_NUMBERS = {
    "joints": {"stiffness": [90.0, 120.0], "motor_inertia": 0.021},
    "reference": {"amplitude": [0.8, 1.1], "frequency": 0.7, "phase": 0.2, "offset": [0.1, -0.1]},
    "controller": {"gains": {"Lambda1": 50.0, "Lambda3": 140.0, "tau1": 0.002, "Gamma4": 1e-4},
                   "theta_hat0": {"fraction": 0.5}},
}


def setup_of(config: str, overrides: dict | None = None, duration: float = 0.3):
    return build(load_experiment(config, {**(overrides or {}), "simulation": {"duration": duration}}))


def functions_of(setup, cache: LoopCache):
    return loop_functions(setup.plant, setup.controller, setup.reference, setup.disturbance, cache=cache)


def run_in(setup, cache: LoopCache):
    """The run of ``setup`` on the loops of ``cache``."""
    return simulate(setup.plant, setup.controller, setup.reference, setup.x0, setup.experiment.options,
                    setup.disturbance, effects=setup.effects, cache=cache)


def fresh(setup, cache: LoopCache | None = None):
    """The run on a loop built for it alone (in a cache of its own)."""
    return run_in(setup, cache or LoopCache())


def test_runs_that_differ_in_numbers_share_one_loop():
    """Other K, J, reference and gains: the same compiled functions, other input values."""
    cache = LoopCache()
    a = functions_of(setup_of("paper/baseline"), cache)
    b = functions_of(setup_of("paper/baseline", OTHER_NUMBERS), cache)
    assert a.rhs is b.rhs and a.cache is b.cache
    assert a.values.shape == b.values.shape and not np.array_equal(a.values, b.values)


@pytest.mark.parametrize("config, mode", [("paper/baseline", "continuous"), ("paper/baseline", "sampled"),
                                          ("configs/sampled/paper_arm_1khz.yaml", "sampled")])
def test_a_run_on_a_shared_loop_equals_the_run_on_its_own_loop(config, mode):
    """The second run on the first run's loop gives the samples it gives on a loop built for it, exactly."""
    extra = {"simulation": {"mode": mode, "sample_rate": 50000.0}} if mode == "sampled" else {}
    numbers = {k: v for k, v in OTHER_NUMBERS.items()
               if "suggest" not in str(load_experiment(config).raw) or k != "controller"}
    first, cache = setup_of(config, extra), LoopCache()
    run_in(first, cache)
    second = setup_of(config, {**numbers, **extra})
    shared = run_in(second, cache)
    assert functions_of(second, cache).rhs is functions_of(first, cache).rhs
    alone = fresh(setup_of(config, {**numbers, **extra}))
    np.testing.assert_array_equal(shared.q, alone.q)
    np.testing.assert_array_equal(shared.u, alone.u)
    np.testing.assert_array_equal(shared.peak_abs_torque, alone.peak_abs_torque)


@pytest.mark.parametrize("config, change", [
    ("ur5_fj", {}),
    ("paper/baseline", {"controller": {"gains": {"Gamma1": {"schedule": "sin", "amplitude": 5e-5, "omega": 2.0}}}}),
    ("paper/baseline", {"disturbance": {"amplitude": 5.0, "frequency": 1.0}}),
])
def test_what_the_inputs_do_not_cover_builds_another_loop(config, change):
    """Another arm, a scheduled gain where there was a constant, a disturbance where there was none: other functions."""
    cache = LoopCache()
    base = functions_of(setup_of("paper/baseline"), cache)
    assert functions_of(setup_of(config, change), cache).rhs is not base.rhs


def test_a_gain_schedule_frequency_is_part_of_the_key():
    """Two sin schedules that differ only in omega (baked into the graph) do not share a loop."""
    def gains(omega):
        return {"controller": {"gains": {"Gamma1": {"schedule": "sin", "amplitude": 5e-5, "omega": omega}}}}

    cache = LoopCache()
    a, b = (functions_of(setup_of("paper/baseline", gains(omega)), cache) for omega in (1.0, 2.0))
    assert a.rhs is not b.rhs


@pytest.mark.parametrize("config, overrides, q_tol, u_tol", [
    # continuous: CVODES's steps follow the last bits of the graph; q within 10 rtol, and u, whose start-up
    # burst multiplies the state by gains of 1e4-1e5, within 1e-3 of its peak (5e-4 measured)
    ("paper/initial_80", {}, 1e-5, 1e-3),
    # sampled, gains suggested for 1 kHz: no product of constants for CasADi to fold, bit for bit
    ("configs/sampled/paper_arm_1khz.yaml", {}, 0.0, 0.0),
    # sampled, the paper's gains at 50 kHz, near their stability boundary: folded products of gains
    # (60 * (2 x) -> 120 x) differ in the last bit, and the loop amplifies it (5e-8 rad, 1.5e-5 of u measured)
    ("paper/baseline", {"simulation": {"mode": "sampled", "sample_rate": 50000.0}}, 1e-5, 1e-3),
])
def test_inputs_instead_of_constants_keep_the_results(config, overrides, q_tol, u_tol):
    """The loop with its numbers as inputs gives the run of the loop with them baked in, to the last bit or
    within a small fraction of the integrator's tolerance (rtol 1e-6) where CasADi folded constants."""
    shared = fresh(setup_of(config, overrides, duration=1.0))
    baking = LoopCache(share=False)
    baked = fresh(setup_of(config, overrides, duration=1.0), baking)
    assert functions_of(setup_of(config, overrides), baking).p.size1() == 0  # nothing an input: every number baked
    np.testing.assert_allclose(shared.q, baked.q, rtol=0, atol=q_tol * np.max(np.abs(baked.q)))
    np.testing.assert_allclose(shared.u, baked.u, rtol=0, atol=u_tol * np.max(np.abs(baked.u)))


#: The paper's arm at 1 kHz with every loop effect on (saturation, encoders, delay, friction, mismatch).
EFFECTS = "configs/sampled/paper_arm_1khz_effects.yaml"


def effects_functions_of(setup, cache: LoopCache):
    effects = setup.effects if setup.effects is not None and setup.effects.active else None
    return loop_functions(setup.plant, setup.controller, setup.reference, setup.disturbance, effects, cache)


@pytest.mark.parametrize("change", [
    {"actuator": {"torque_limit": 90.0}},
    {"delay": {"samples": 2}},
    {"sensors": {"encoder": {"link_counts": 65536}}},
    {"sensors": {"velocity": "filtered", "velocity_filter_hz": 200.0}},
    {"friction": {"motor_viscous": 0.03}},
    {"mismatch": {"payload": {"mass": 0.6}}},
    {"reference": {"start_ramp": 0.05}},
])
def test_baked_numbers_of_effects_ramp_and_nominal_model_are_part_of_the_key(change):
    """A limit, encoder step, filter, delay, friction, true plant or start ramp baked into the graph: another loop."""
    cache = LoopCache()
    base = effects_functions_of(setup_of(EFFECTS), cache)
    assert effects_functions_of(setup_of(EFFECTS), cache).rhs is base.rhs  # the same effects share
    assert effects_functions_of(setup_of(EFFECTS, change), cache).rhs is not base.rhs


@pytest.mark.parametrize("config, base, numbers", [
    (EFFECTS, {}, {"joints": OTHER_NUMBERS["joints"], "reference": OTHER_NUMBERS["reference"],
                   "sensors": {"seed": 7, "noise": {"q": 1e-5, "dq_m": 1e-3}}}),
    ("configs/sampled/paper_arm_1khz.yaml", {"reference": {"start_ramp": 0.05}},
     {"reference": {"start_ramp": 0.05, "amplitude": [0.8, 1.1], "offset": [0.1, -0.1]}}),
    ("configs/sampled/paper_arm_1khz.yaml",
     # θ̂3 rises from 0.5 K to 0.75 K in 0.3 s: the upper bounds 0.6 K and 0.7 K both bind, at other times
     {"controller": {"projection": {"theta3": {"lower_fraction": 0.4, "upper_fraction": 0.6}}}},
     {"controller": {"projection": {"theta3": {"lower_fraction": 0.4, "upper_fraction": 0.7}}}}),
])
def test_a_sampled_run_under_effects_ramp_or_projection_on_a_shared_loop_equals_its_own(config, base, numbers):
    """Effects (noise an input after p), a ramped reference or projection bounds: shared and alone agree exactly."""
    first, cache = setup_of(config, base), LoopCache()
    run_in(first, cache)
    second = setup_of(config, numbers)
    shared = run_in(second, cache)
    assert effects_functions_of(second, cache).rhs is effects_functions_of(first, cache).rhs
    alone = fresh(setup_of(config, numbers))
    np.testing.assert_array_equal(shared.q, alone.q)
    np.testing.assert_array_equal(shared.u, alone.u)
