"""``payload``: a body the plant picks up and releases during the run (``fjdsc.loop_effects.payload``)."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pinocchio as pin
import pytest

from fjdsc.config import load_experiment
from fjdsc.errors import ConfigError
from fjdsc.experiment.build import build
from fjdsc.loop_effects import Payload, PayloadPlant, holding
from fjdsc.model.symbolic import SymbolicRigidModel
from fjdsc.simulation import simulate
from fjdsc.simulation.compiled.graph import loop_functions, symbolic_ops

CONFIG = "configs/trajectories/ur5_payload_sinusoid.yaml"
SAMPLED = "configs/sampled/ur5_1khz.yaml"
#: A short run: picked up at 0.05 s, released at 0.15 s.
SHORT = {"pick_up": 0.05, "release": 0.15, "transition": 0.02}
RNG = np.random.default_rng(7)


def _setup(payload=None, engine: str = "cvodes", duration: float = 0.25, config: str = CONFIG, **simulation):
    over = {"payload": {**{"mass": 2.0, "frame": "tool0"}, **SHORT, **(payload or {})} if payload is not False
            else None, "simulation": {"duration": duration, "engine": engine, "rtol": 1e-9, "atol": 1e-11,
                                      **simulation}}
    return build(load_experiment(config, over))


def _run(setup, plant=None):
    return simulate(plant or setup.plant, setup.controller, setup.reference, setup.x0, setup.experiment.options,
                    setup.disturbance)


@pytest.fixture(scope="module")
def loaded():
    """The UR5's plant holding 2 kg at tool0, offset 5 cm along its z, picked at 0.05 s, released at 0.15 s."""
    return _setup({"offset": [0.0, 0.0, 0.05]}).plant


def test_config_builds_a_payload_plant(loaded):
    """``payload`` makes the true plant a PayloadPlant on the arm's parent joint of tool0; the controller's arm is
    the one without it."""
    assert isinstance(loaded, PayloadPlant)
    p = loaded.payload
    assert p.frame == "tool0" and p.mass == 2.0 and p.joint == loaded.rigid.model.frames[
        loaded.rigid.model.getFrameId("tool0")].parentJoint
    assert (p.pick_up[0], p.release[0], p.transition[0]) == (0.05, 0.15, 0.02)


def test_weight_goes_up_holds_and_comes_down(loaded):
    """w(t) = 0 before the pick-up, the quintic rise over the transition, 1 while held, 0 after the release."""
    p = loaded.payload
    assert [p.weight(t) for t in (0.0, 0.05, 0.07, 0.1, 0.15, 0.17, 0.2)] == [0.0, 0.0, 1.0, 1.0, 1.0, 0.0, 0.0]
    assert p.weight(0.06) == pytest.approx(0.5, abs=1e-12) and p.weight(0.16) == pytest.approx(0.5, abs=1e-12)
    t = ca.SX.sym("t")
    f = ca.Function("w", [t], [p.weight(t, symbolic_ops())])
    for ti in np.linspace(0.0, 0.25, 101):
        assert float(f(ti)) == pytest.approx(p.weight(ti), abs=1e-15)


def _frame_point_jacobian(rigid, q, frame, offset):
    """The translational Jacobian (world axes) of the point at ``offset`` [m] in ``frame``."""
    model, data = rigid.model, rigid.data
    fid = model.getFrameId(frame)
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    J = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
    arm = data.oMf[fid].rotation @ np.asarray(offset)
    return J[:3] - pin.skew(arm) @ J[3:]  # v_point = v_frame + ω × r = v − [r]x ω


def test_loaded_gravity_is_the_payloads_weight_through_the_jacobian(loaded):
    """G(q) of the loaded model minus the arm's is J_p(q)ᵀ(−m g) at random postures (the payload's static torque)."""
    arm, full = loaded.rigid, loaded.loaded()
    g = arm.model.gravity.linear
    for _ in range(5):
        q = RNG.uniform(-np.pi, np.pi, arm.n)
        J = _frame_point_jacobian(arm, q, "tool0", [0.0, 0.0, 0.05])
        np.testing.assert_allclose(full.gravity(q) - arm.gravity(q), J.T @ (-2.0 * g), atol=1e-12)


@pytest.mark.parametrize("t, w", [(0.0, 0.0), (0.06, 0.5), (0.1, 1.0), (0.2, 0.0)])
def test_blended_plant_holds_still_on_the_blended_gravity(loaded, t, w):
    """At rest with the springs holding G(q) + w ΔG(q) (w the payload's weight at t), the plant's q̈ is zero:
    the static torque the plant feels jumps by the payload's gravity torque at pick-up, numerically and
    symbolically."""
    arm, full = loaded.rigid, loaded.loaded()
    q = RNG.uniform(-1.0, 1.0, arm.n)
    G = arm.gravity(q) + w * (full.gravity(q) - arm.gravity(q))
    x = np.concatenate([q, np.zeros(arm.n), q + G / loaded.stiffness, np.zeros(arm.n)])
    u = G  # the motors hold the springs: q̈_m = (u − K(q_m − q))/J = 0
    xdot = loaded.derivative(x, u, t=t)
    np.testing.assert_allclose(xdot, 0.0, atol=1e-9)
    ts, xs, us = ca.SX.sym("t"), ca.SX.sym("x", len(x)), ca.SX.sym("u", arm.n)
    f = ca.Function("f", [ts, xs, us], [loaded.derivative(xs, us, None, symbolic_ops(),
                                                          SymbolicRigidModel(arm.model), ts)])
    np.testing.assert_allclose(np.array(f(t, x, u)).ravel(), 0.0, atol=1e-9)
    if w > 0:  # the arm without the payload would not hold still
        assert np.abs(arm.forward_dynamics(q, 0 * q, G)).max() > 1e-3
    else:  # not held: the plant's q̈ is the arm's, bit for bit
        tau = RNG.normal(0.0, 5.0, arm.n)
        held = loaded.link_dynamics(t).forward_dynamics(q, 0 * q, tau)
        assert np.array_equal(held, arm.forward_dynamics(q, 0 * q, tau))


def test_symbolic_plant_is_the_numeric_one(loaded):
    """The compiled engines' ẋ of the payload plant equals the numeric one at random states, before, during and
    after each blend."""
    arm = loaded.rigid
    ts, xs, us = ca.SX.sym("t"), ca.SX.sym("x", 4 * arm.n), ca.SX.sym("u", arm.n)
    f = ca.Function("f", [ts, xs, us], [loaded.derivative(xs, us, None, symbolic_ops(),
                                                          SymbolicRigidModel(arm.model), ts)])
    for t in (0.0, 0.055, 0.1, 0.16, 0.3):
        x, u = RNG.normal(0.0, 0.3, 4 * arm.n), RNG.normal(0.0, 5.0, arm.n)
        a, b = loaded.derivative(x, u, t=t), np.array(f(t, x, u)).ravel()
        np.testing.assert_allclose(b, a, rtol=1e-10, atol=1e-9)


@pytest.fixture(scope="module")
def runs():
    """The short UR5 run with the payload and without, on both engines."""
    out = {}
    for engine in ("cvodes", "scipy"):
        out[engine, "none"] = _run(_setup(False, engine))
        out[engine, "payload"] = _run(_setup(None, engine))
    return out


@pytest.mark.parametrize("engine, atol", [("cvodes", 1e-10), ("scipy", 1e-12)])
def test_massless_payload_is_no_payload(engine, atol, runs):
    """A payload of zero inertial parameters (mass 0) gives the run without payload: to 1e-12 rad on scipy, to
    1e-10 rad on CVODES (rtol 1e-9: its graph with θ + w·0 rounds apart from the constant θ's, and the step sizes
    follow)."""
    setup = _setup(None, engine)
    p = setup.plant.payload
    massless = holding(setup.plant, Payload(p.joint, np.zeros(10), p.pick_up, p.release, p.transition, p.frame))
    a, b = _run(setup, massless), runs[engine, "none"]
    np.testing.assert_allclose(a.q, b.q, rtol=0, atol=atol)
    np.testing.assert_allclose(a.u, b.u, rtol=0, atol=1e2 * atol * np.abs(b.u).max())  # the law's gains amplify


@pytest.mark.parametrize("engine, atol", [("cvodes", 1e-10), ("scipy", 0.0)])
def test_before_pick_up_the_run_is_the_one_without(engine, atol, runs):
    """Until the pick-up the payload run is the run without payload (bit for bit on scipy, whose steps before it
    see the same numbers), and after it differs."""
    a, b = runs[engine, "payload"], runs[engine, "none"]
    before = a.t <= 0.04
    np.testing.assert_allclose(a.q[before], b.q[before], rtol=0, atol=atol)
    assert np.abs(a.q[a.t >= 0.1] - b.q[a.t >= 0.1]).max() > 1e-6


def test_cvodes_and_scipy_agree(runs):
    """The payload run on CVODES (compiled) and on scipy's BDF agree, as the runs without payload do."""
    a, b = runs["cvodes", "payload"], runs["scipy", "payload"]
    np.testing.assert_allclose(a.q, b.q, atol=1e-8)
    np.testing.assert_allclose(a.u, b.u, atol=1e-5 * np.abs(b.u).max())


def test_sampled_engines_agree():
    """Sampled mode (1 kHz, RK4 substeps): the compiled loop and scipy's ``Controller.step`` loop agree with the
    payload, and the payload changes the run."""
    a, b = (_run(_setup(None, engine, 0.2, SAMPLED)) for engine in ("cvodes", "scipy"))
    none = _run(_setup(False, "cvodes", 0.2, SAMPLED))
    assert not a.diverged and not b.diverged
    np.testing.assert_allclose(a.q, b.q, atol=1e-9)
    assert np.abs(a.q - none.q).max() > 1e-6


def test_runs_differing_in_mass_and_times_share_one_loop():
    """Δθ and the times are inputs of the compiled loop: another mass, offset and pick-up reuse its functions."""
    a, b = _setup(), _setup({"mass": 0.5, "offset": [0.01, 0.0, 0.02], "pick_up": 0.1, "release": 0.2})
    fa, fb = (loop_functions(s.plant, s.controller, s.reference, s.disturbance) for s in (a, b))
    assert fa.rhs is fb.rhs and not np.array_equal(fa.values, fb.values)


@pytest.mark.parametrize("payload, key, words", [
    ({"frame": "nowhere"}, "payload.frame", "frames: "),
    ({"mass": 0.0}, "payload.mass", "positive"),
    ({"mass": -1.0}, "payload.mass", "positive"),
    ({"pick_up": 0.2, "release": 0.1}, "payload.release", "release > pick_up"),
    ({"transition": 0.0}, "payload.transition", "positive"),
    ({"inertia": [1.0, 0.0, 0.0, -1.0, 0.0, 1.0]}, "payload.inertia", "positive semi-definite"),
    ({"com": [0.0, 0.0, 0.1]}, "payload.com", "unknown"),
])
def test_bad_payload_is_one_error_naming_its_key(payload, key, words):
    """An unknown frame (the frames listed), a mass not > 0, release before pick-up, ...: a ConfigError naming the
    key and the file."""
    with pytest.raises(ConfigError) as e:
        _setup(payload)
    message = str(e.value)
    assert key in message and words in message and "\n" not in message


def test_payload_goes_with_mismatch_and_friction():
    """``payload`` is added to the true plant of ``mismatch`` (K scaled here) and keeps ``friction``."""
    exp = load_experiment(CONFIG, {"mismatch": {"stiffness_scale": 0.8}, "friction": {"link_viscous": 0.5},
                                   "simulation": {"duration": 0.1}})
    setup = build(exp)
    assert isinstance(setup.plant, PayloadPlant) and setup.plant.friction is not None
    np.testing.assert_allclose(setup.plant.stiffness, 0.8 * setup.nominal_plant.stiffness)
    assert setup.plant.payload.mass == 2.0
