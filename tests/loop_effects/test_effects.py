"""The loop effects (fjdsc.loop_effects) against their definitions, on both engines, and their config keys."""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np
import pinocchio as pin
import pytest
import yaml

from fjdsc.config import merge_overrides, parse_experiment
from fjdsc.controllers import Measurement, ReferenceSample
from fjdsc.errors import ConfigError, MeasurementError
from fjdsc.experiment.build import build, run
from fjdsc.loop_effects import DelayLine, Friction, LoopEffects, Sensors, saturate, torque_limits
from fjdsc.model.symbolic import SymbolicRigidModel
from fjdsc.plant import FlexibleJointPlant
from fjdsc.simulation.compiled.graph import symbolic_ops

PAPER = "configs/sampled/paper_arm_1khz.yaml"
NOISE = {"q": 1e-4, "dq": 1e-3, "q_m": 1e-4, "dq_m": 1e-3}
ENCODERS = {"link_counts": 2**17, "motor_counts": 2**17 * 100}
#: Each effect alone at a typical value, and all of them together.
EFFECTS = {
    "torque_limit": {"actuator": {"torque_limit": 30.0}},
    "noise": {"sensors": {"seed": 1, "noise": NOISE}},
    "encoders_filtered": {"sensors": {"encoder": ENCODERS, "velocity": "filtered", "velocity_filter_hz": 200.0}},
    "encoders_difference": {"sensors": {"encoder": ENCODERS, "velocity": "backward_difference"}},
    "delay": {"delay": {"samples": 2}},
    "friction": {"friction": {"motor_viscous": 0.05, "motor_coulomb": 0.3, "link_viscous": 0.02}},
    "mismatch": {"mismatch": {"payload": {"frame": "tip", "mass": 0.3}, "link_mass_scale": [1.1, 0.9],
                              "stiffness_scale": 0.8, "motor_inertia_scale": 1.2}},
}
ALL = {k: v for effect in EFFECTS.values() for k, v in effect.items()}
ALL["sensors"] = {"seed": 2, "noise": NOISE, "encoder": ENCODERS, "velocity": "filtered", "velocity_filter_hz": 200.0}


def _setup(config=PAPER, duration=0.2, **sections):
    """The experiment of ``config`` with ``sections`` laid over it (``controller`` replaces the file's)."""
    data = yaml.safe_load(Path(config).read_text())
    if "controller" in sections:
        data["controller"] = sections.pop("controller")
    merge_overrides(data, {**sections, "simulation": {"duration": duration, **sections.pop("simulation", {})}})
    return build(parse_experiment(data, source=Path(config)))


def _run(config=PAPER, duration=0.2, **sections):
    setup = _setup(config, duration, **sections)
    result, metrics = run(setup)
    assert not result.diverged, result.message
    return setup, result, metrics


@pytest.mark.parametrize("engine", ["cvodes", "scipy"])
@pytest.mark.parametrize("mode", ["sampled", "continuous"])
def test_torque_limit_never_exceeded(engine, mode):
    """With a torque limit, |u| never exceeds it, the limit binds (saturated fraction > 0) and the plant feels it."""
    sim = {"engine": engine, "mode": mode}
    _, free, _ = _run(simulation=sim)
    limit = 0.5 * np.max(np.abs(free.u), axis=0)
    _, held, metrics = _run(simulation=sim, actuator={"torque_limit": limit.tolist()})
    assert np.all(np.abs(held.u) <= limit * (1 + 1e-12))
    assert np.all(held.peak_abs_torque <= limit * (1 + 1e-12))
    assert all(f > 0 for f in metrics.loop.saturated_fraction)
    assert np.max(np.abs(held.q - free.q)) > 1e-6


def test_torque_limit_urdf_and_saturate():
    """``torque_limit: urdf`` takes the URDF's effort limits; ``saturate`` clips per joint and keeps NaN."""
    setup = _setup("configs/sampled/ur5_1khz.yaml", actuator={"torque_limit": "urdf"})
    np.testing.assert_array_equal(setup.effects.torque_limit, setup.rigid.effort_limits())
    with pytest.raises(ConfigError, match="no effort limit for joint"):
        torque_limits("urdf", 2, np.array([10.0, np.nan]))
    out = saturate(np.array([5.0, -5.0, np.nan]), np.array([1.0, 2.0, 3.0]))
    np.testing.assert_array_equal(out[:2], [1.0, -2.0])
    assert np.isnan(out[2])


def test_quantised_values_lie_on_the_grid(rng):
    """Encoder positions are multiples of 2π/counts, within half a count of the true value, in numpy and CasADi
    alike."""
    n, counts = 2, np.array([2**12, 3000])
    sensors = Sensors(n, 1e-3, link_counts=counts, motor_counts=2**14)
    for _ in range(20):
        x = rng.uniform(-4, 4, 4 * n)
        q, _, q_m, _ = sensors.measure(x, 0)
        sensors.reset()
        for value, true, step in ((q, x[:n], 2 * np.pi / counts), (q_m, x[2 * n : 3 * n], 2 * np.pi / 2**14)):
            ratio = value / step
            np.testing.assert_allclose(ratio, np.round(ratio), atol=1e-9)
            assert np.all(np.abs(value - true) <= step / 2 + 1e-12)
        symbolic, _ = sensors.start(ca.DM(x), ca.DM.zeros(4 * n), ca)
        np.testing.assert_array_equal(np.array(ca.vertcat(*symbolic)).ravel(),
                                      np.concatenate([q, x[n:2 * n], q_m, x[3 * n:]]))


def test_measurements_in_order():
    """A user's loop measures sample 0 first, then each next one; anything else is a MeasurementError naming k."""
    sensors = Sensors(1, 1e-3, velocity="backward_difference")
    with pytest.raises(MeasurementError, match="first measurement must be at sample 0"):
        sensors.measure(np.zeros(4), 3)
    sensors.measure(np.zeros(4), 0)
    with pytest.raises(MeasurementError, match="expected sample 1, got 2") as info:
        sensors.measure(np.zeros(4), 2)
    assert info.value.name == "k"


def test_velocity_estimates():
    """Backward difference is (p_k − p_(k−1))/h of the measured positions; the filter follows it at its corner."""
    h, n = 1e-3, 1
    diff = Sensors(n, h, link_counts=2**16, motor_counts=2**16, velocity="backward_difference")
    filt = Sensors(n, h, link_counts=2**16, motor_counts=2**16, velocity="filtered", velocity_filter_hz=50.0)
    a = 1 - np.exp(-2 * np.pi * 50.0 * h)
    p_prev, v_prev = None, None
    for k in range(200):
        t = k * h
        x = np.array([np.sin(3 * t), 3 * np.cos(3 * t), 2 * t, 2.0])
        q, dq, q_m, dq_m = diff.measure(x, k)
        _, dq_f, _, _ = filt.measure(x, k)
        if k == 0:
            assert dq[0] == x[1] and dq_m[0] == x[3]  # an estimator starts at the true velocity
            v_prev = dq_f
        else:
            np.testing.assert_allclose(dq, (q - p_prev[0]) / h, rtol=1e-12)
            np.testing.assert_allclose(dq_m, (q_m - p_prev[1]) / h, rtol=1e-12)
            np.testing.assert_allclose(dq_f, v_prev + a * (dq - v_prev), rtol=1e-12)
            v_prev = dq_f
        p_prev = (q, q_m)
    assert abs(dq_f[0] - 3 * np.cos(3 * 0.199)) < 0.1  # the filtered estimate tracks the true velocity


def test_delay_line_shifts_by_d():
    """A delay line of d samples returns the command of d samples before (the first one until then)."""
    for d in (1, 2, 5):
        line = DelayLine(d, 2)
        commands = np.arange(40, dtype=float).reshape(20, 2)
        applied = np.array([line.push(c) for c in commands])
        expected = commands[np.maximum(np.arange(20) - d, 0)]
        np.testing.assert_array_equal(applied, expected)


@pytest.mark.parametrize("engine", ["cvodes", "scipy"])
def test_delay_shifts_applied_torque_in_the_loop(engine):
    """In a run, the torque applied at sample k is the law's command of sample k − d (a stateless law, re-evaluated)."""
    d = 3
    setup, result, _ = _run(delay={"samples": d}, controller={"type": "computed_torque_rigid"},
                            simulation={"engine": engine})
    law = setup.controller.law
    commands = np.array([law(t, np.zeros(0), Measurement(q, dq, qm, dqm), ReferenceSample(*setup.reference.sample(t))).u
                         for t, q, dq, qm, dqm in zip(result.t, result.q, result.dq, result.q_m, result.dq_m)])
    np.testing.assert_allclose(result.u[d:], commands[:-d], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(result.u[:d], np.repeat(commands[:1], d, axis=0), rtol=1e-9, atol=1e-9)
    assert np.max(np.abs(result.u[d:] - commands[d:])) > 1e-3  # the shift is visible


def _energy_rate(plant: FlexibleJointPlant, x: np.ndarray, eps: float = 1e-6) -> float:
    """dE/dt along the plant's own motion with u = 0, by central differences."""
    f = plant.derivative(x, np.zeros(plant.n))
    return (plant.energy(x + eps * f) - plant.energy(x - eps * f)) / (2 * eps)


def test_friction_dissipates_energy(paper_arm, rng):
    """Without input the plant's energy rate is −(b_m q̇_m² + f_c q̇_m tanh(q̇_m/w) + b_l q̇²) with friction, 0 without;
    over a free motion the energy falls with friction and is conserved without."""
    K, J = np.array([100.0, 100.0]), np.array([0.0197, 0.0197])
    friction = Friction.per_joint(2, motor_viscous=[0.05, 0.1], motor_coulomb=0.3, coulomb_width=0.02,
                                  link_viscous=0.02)
    free, damped = FlexibleJointPlant(paper_arm, K, J), FlexibleJointPlant(paper_arm, K, J, friction)
    for _ in range(10):
        x = rng.uniform(-1, 1, 8)
        dq, dq_m = x[2:4], x[6:8]
        loss = (friction.motor_viscous * dq_m**2
                + friction.motor_coulomb * dq_m * np.tanh(dq_m / friction.coulomb_width)
                + friction.link_viscous * dq**2).sum()
        assert abs(_energy_rate(free, x)) < 1e-6 * (1 + abs(loss))
        assert _energy_rate(damped, x) == pytest.approx(-loss, rel=1e-5, abs=1e-9)
    from scipy.integrate import solve_ivp

    x0 = np.array([0.3, 0.6, 1.0, -1.0, 0.35, 0.55, 2.0, 0.0])
    for plant, check in ((free, "conserved"), (damped, "falls")):
        sol = solve_ivp(lambda t, x, plant=plant: plant.derivative(x, np.zeros(2)), (0, 0.5), x0,
                        rtol=1e-10, atol=1e-12, t_eval=np.linspace(0, 0.5, 51), method="DOP853")
        energy = np.array([plant.energy(x) for x in sol.y.T])
        if check == "conserved":
            assert np.max(np.abs(energy - energy[0])) < 1e-6 * abs(energy[0]) + 1e-6
        else:
            assert np.all(np.diff(energy) < 0) and energy[-1] < energy[0] - 1e-3


def test_symbolic_plant_with_friction_equals_numeric(paper_arm, rng):
    """The compiled plant's friction is the numpy plant's (eqs. 1-2 with friction), at random states and torques."""
    K, J = np.array([100.0, 80.0]), np.array([0.02, 0.03])
    friction = Friction.per_joint(2, motor_viscous=0.05, motor_coulomb=[0.3, 0.2], coulomb_width=0.02,
                                  link_viscous=0.02)
    plant = FlexibleJointPlant(paper_arm, K, J, friction)
    sym = SymbolicRigidModel(paper_arm.model)
    x, u = ca.SX.sym("x", 8), ca.SX.sym("u", 2)
    f = ca.Function("f", [x, u], [plant.derivative(x, u, ca.DM.zeros(2), symbolic_ops(), sym)])
    for _ in range(5):
        xv, uv = rng.uniform(-1, 1, 8), rng.uniform(-5, 5, 2)
        np.testing.assert_allclose(np.array(f(xv, uv)).ravel(), plant.derivative(xv, uv), rtol=1e-10, atol=1e-10)


@pytest.mark.parametrize("engine", ["cvodes", "scipy"])
def test_noise_reruns_are_bit_identical(engine):
    """Two runs with the same seed are equal bit for bit; another seed gives another run."""
    sensors = {"seed": 7, "noise": NOISE}
    runs = [_run(sensors=dict(sensors, seed=seed), simulation={"engine": engine})[1] for seed in (7, 7, 8)]
    np.testing.assert_array_equal(runs[0].q, runs[1].q)
    np.testing.assert_array_equal(runs[0].u, runs[1].u)
    assert np.max(np.abs(runs[0].u - runs[2].u)) > 1e-6


def test_noise_has_its_standard_deviation():
    """The drawn noise has zero mean and the configured standard deviation per signal; any sample can be drawn again."""
    sigma = {"q": 1e-3, "dq": 2e-2, "q_m": 0.0, "dq_m": 5e-3}
    sensors = Sensors(3, 1e-3, noise=sigma, seed=4)
    rows = sensors.noise_rows(0, 20000)
    expected = np.repeat([sigma["q"], sigma["dq"], sigma["q_m"], sigma["dq_m"]], 3)
    np.testing.assert_allclose(rows.std(axis=0), expected, rtol=0.03)
    np.testing.assert_array_equal(sensors.noise(12345), rows[12345])
    np.testing.assert_array_equal(Sensors(3, 1e-3, noise=sigma, seed=4).noise_rows(5000, 3000), rows[5000:8000])


@pytest.mark.parametrize("effect", list(EFFECTS) + ["all"])
def test_sampled_engines_agree_under_each_effect(effect):
    """The compiled sampled loop and Controller.step in Python give the same run under each effect."""
    sections = ALL if effect == "all" else EFFECTS[effect]
    _, a, ma = _run(simulation={"engine": "cvodes"}, **sections)
    _, b, mb = _run(simulation={"engine": "scipy"}, **sections)
    np.testing.assert_allclose(a.q, b.q, rtol=0, atol=1e-9)
    np.testing.assert_allclose(a.u, b.u, rtol=1e-9, atol=1e-9 * np.max(np.abs(b.u)))
    np.testing.assert_allclose(a.theta_hat, b.theta_hat, rtol=1e-8, atol=1e-12)
    _, ideal, _ = _run(simulation={"engine": "cvodes"})
    assert np.max(np.abs(a.u - ideal.u)) > 1e-6  # the effect changes the run


def test_continuous_engines_agree_under_plant_effects():
    """In continuous mode CVODES and scipy's BDF agree with a torque limit, friction and mismatch together."""
    sections = {k: ALL[k] for k in ("actuator", "friction", "mismatch")}
    sim = {"mode": "continuous", "rtol": 1e-9, "atol": 1e-11}
    _, a, _ = _run(simulation={**sim, "engine": "cvodes"}, **sections)
    _, b, _ = _run(simulation={**sim, "engine": "scipy"}, **sections)
    _, ideal, _ = _run(simulation={**sim, "engine": "cvodes"})
    np.testing.assert_allclose(a.q, b.q, rtol=0, atol=1e-6)
    assert np.max(np.abs(a.q - ideal.q)) > 1e-4


@pytest.mark.parametrize("controller", ["dsc_known", "computed_torque_rigid", "pd_gravity", "singular_perturbation"])
def test_every_controller_accepts_the_effects(controller):
    """Every controller type runs under all effects together, the two sampled engines agreeing."""
    section = ({"type": controller} if controller != "dsc_known"
               else {"type": controller, "gains": {"suggest": {"ratio": 2.0}}})
    setup = _setup(controller=section, **ALL)
    a, _ = run(setup)
    b, _ = run(_setup(controller=section, simulation={"engine": "scipy"}, **ALL))
    assert not a.diverged and np.all(np.abs(a.u) <= setup.effects.torque_limit * (1 + 1e-12))
    np.testing.assert_allclose(a.q, b.q, rtol=0, atol=1e-9)
    np.testing.assert_allclose(a.u, b.u, rtol=1e-9, atol=1e-9 * np.max(np.abs(b.u)))


def test_payload_raises_gravity_torque_by_m_g_r():
    """A payload of mass m at the tip adds m g r_x to each joint's gravity torque (joints about z, gravity −y)."""
    m = 0.7
    nominal = _setup()
    setup = _setup(mismatch={"payload": {"frame": "tip", "mass": m}})
    rigid, true = nominal.rigid, setup.plant.rigid
    model, data = rigid.model, rigid.model.createData()
    tip = model.getFrameId("tip")
    for q in (np.array([0.0, 0.0]), np.array([0.4, -1.1]), np.array([2.0, 0.7])):
        pin.framesForwardKinematics(model, data, q)
        r = data.oMf[tip].translation
        expected = [m * 9.8 * (r[0] - data.oMi[j].translation[0]) for j in (1, 2)]
        np.testing.assert_allclose(true.gravity(q) - rigid.gravity(q), expected, rtol=1e-12, atol=1e-12)


def test_mismatch_changes_the_true_plant_not_the_controller():
    """Scaled K, J and link masses change the simulated plant; the controller's nominal θ and θ̂(0) stay those of the
    config."""
    ideal = _setup()
    setup = _setup(mismatch={"link_mass_scale": [1.5, 0.5], "stiffness_scale": 0.8, "motor_inertia_scale": [1.2, 1.0]})
    np.testing.assert_allclose(setup.plant.stiffness, 0.8 * ideal.plant.stiffness)
    np.testing.assert_allclose(setup.plant.motor_inertia, [1.2, 1.0] * ideal.plant.motor_inertia)
    np.testing.assert_allclose(setup.plant.rigid.standard_parameters(),
                               np.repeat([1.5, 0.5], 10) * ideal.rigid.standard_parameters(), rtol=1e-12)
    np.testing.assert_array_equal(setup.nominal.stacked(), ideal.nominal.stacked())
    np.testing.assert_array_equal(setup.controller.initial_estimates(), ideal.controller.initial_estimates())
    np.testing.assert_array_equal(setup.nominal_plant.stiffness, ideal.plant.stiffness)
    result, metrics = run(setup)
    true_beta = setup.base.from_standard(setup.plant.rigid.standard_parameters())
    np.testing.assert_allclose(metrics.loop.true_theta[: len(true_beta)], true_beta)
    assert metrics.loop.estimate_error.theta3 != metrics.loop.estimate_error_nominal.theta3
    saved = metrics.to_json()["loop"]  # written under metrics.json's key "loop", and read back
    assert set(saved["estimate_error"]) == {"theta1", "theta2", "theta3", "theta4"}
    assert type(metrics).from_json(metrics.to_json()).loop == metrics.loop


def test_effects_off_by_default():
    """Without the sections, no effect is on, the plant is the nominal one and the metrics gain no key."""
    setup = _setup()
    assert not setup.effects.active and setup.plant is setup.nominal_plant and setup.plant.friction is None
    _, metrics = run(setup)
    assert metrics.loop is None and "loop" not in metrics.to_json()
    assert not LoopEffects().active


@pytest.mark.parametrize("sections, key", [
    ({"sensors": {"noise": {"q": -1e-3}}}, "sensors.noise.q"),
    ({"sensors": {"encoder": {"link_counts": 0}}}, "sensors.encoder.link_counts"),
    ({"sensors": {"encoder": {"motor_counts": [4096, -1]}}}, "sensors.encoder.motor_counts"),
    ({"sensors": {"velocity": "filtered"}}, "sensors"),
    ({"sensors": {"velocity": "guess"}}, "sensors.velocity"),
    ({"sensors": {"seed": 1.5}}, "sensors.seed"),
    ({"sensors": {"noise": {"q": [1e-3, 1e-3, 1e-3]}}}, "sensors.noise.q"),
    ({"delay": {"samples": 0}}, "delay.samples"),
    ({"delay": {"samples": 1.5}}, "delay.samples"),
    ({"delay": {"steps": 1}}, "delay.steps"),
    ({"friction": {"motor_viscous": -0.1}}, "friction.motor_viscous"),
    ({"friction": {"coulomb_width": 0}}, "friction.coulomb_width"),
    ({"actuator": {"torque_limit": "max"}}, "actuator.torque_limit"),
    ({"actuator": {"torque_limit": [1.0, 2.0, 3.0]}}, "actuator.torque_limit"),
    ({"mismatch": {"payload": {"frame": "gripper", "mass": 1.0}}}, "mismatch.payload.frame"),
    ({"mismatch": {"payload": {"frame": "tip", "mass": 0}}}, "mismatch.payload.mass"),
    ({"mismatch": {"stiffness_scale": 0}}, "mismatch.stiffness_scale"),
    ({"mismatch": {"link_mass_scale": [1.0, 1.0, 1.0]}}, "mismatch.link_mass_scale"),
    ({"friction": {"motor_coulomb": [0.1, 0.2, 0.3]}}, "friction.motor_coulomb"),
    ({"sensors": {"noise": {"q": 1e-3}}, "simulation": {"mode": "continuous"}}, "sensors"),
    ({"delay": {"samples": 1}, "simulation": {"mode": "continuous"}}, "delay"),
])
def test_bad_values_refused_naming_the_key(sections, key):
    """A bad effect value is a one-line ConfigError naming its dotted key."""
    with pytest.raises(ConfigError) as info:
        _setup(**sections)
    assert info.value.key is not None and info.value.key.startswith(key), (info.value.key, str(info.value))
    assert key in str(info.value) and "\n" not in str(info.value)


def test_unknown_frame_lists_the_frames():
    """An unknown payload frame names the key and lists the arm's frames."""
    with pytest.raises(ConfigError, match=r"mismatch\.payload\.frame: no frame 'gripper'.*link2.*tip"):
        _setup(mismatch={"payload": {"frame": "gripper", "mass": 1.0}})
