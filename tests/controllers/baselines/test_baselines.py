"""The baseline controllers against their equations written out independently, on the paper arm, UR5 and Panda."""

from __future__ import annotations

import copy

import casadi as ca
import numpy as np
import pytest

from fjdsc.config import load_experiment
from fjdsc.config.loading import parse_experiment
from fjdsc.controllers import CONTROLLER_TYPES, AdaptiveDSC, ThetaHat, controller_class
from fjdsc.controllers.base import Measurement, ReferenceSample
from fjdsc.errors import ConfigError
from fjdsc.experiment.build import build, run
from fjdsc.model.symbolic import SymbolicRigidModel
from fjdsc.plant import FlexibleJointPlant
from fjdsc.reference import SinusoidReference
from tests.oracles.baselines import baseline_torque

ARMS = ("paper", "ur5", "panda")
STATELESS = ("computed_torque_rigid", "pd_gravity", "singular_perturbation")


def _sample(n, rng):
    y = Measurement(*(rng.uniform(-1, 1, n) for _ in range(4)))
    ref = ReferenceSample(*(rng.uniform(-1, 1, n) for _ in range(3)))
    return y, ref


def _setup(arm, rng):
    n = arm.n
    K, J = rng.uniform(50, 500, n), rng.uniform(0.01, 0.1, n)
    plant = FlexibleJointPlant(arm, K, J)
    reference = SinusoidReference(amplitude=np.full(n, 0.3), frequency=np.full(n, 0.5), phase=np.zeros(n),
                                  offset=rng.uniform(-0.5, 0.5, n))
    return plant, reference


@pytest.mark.parametrize("arm_name", ARMS)
@pytest.mark.parametrize("kind", STATELESS)
def test_law_is_its_equation_numerically_symbolically_and_in_step(arms, rng, arm_name, kind):
    """law, the CasADi form and Controller.step all equal the source's equation at random states."""
    arm = arms[arm_name]
    plant, reference = _setup(arm, rng)
    ctrl = controller_class(kind).for_arm(arm, plant, reference)
    sym = SymbolicRigidModel(arm.model)
    n = arm.n
    ys, rs = ca.SX.sym("y", 4 * n), ca.SX.sym("r", 3 * n)
    sig = ctrl.symbolic_signals(ca.SX.sym("t"), ca.SX(0, 1), Measurement(*ca.vertsplit(ys, n)),
                                ReferenceSample(*ca.vertsplit(rs, n)), sym)
    f = ca.Function("u", [ys, rs], [sig.u])
    for k in range(3):
        y, ref = _sample(n, rng)
        want = baseline_torque(kind, arm, plant, ctrl, y, ref)
        tol = 1e-9 * (1 + np.max(np.abs(want)))
        out = ctrl.law(0.0, np.zeros(0), y, ref)
        assert out.dx.shape == (0,)
        np.testing.assert_allclose(out.u, want, rtol=0, atol=tol)
        np.testing.assert_allclose(np.array(f(np.concatenate(y), np.concatenate(ref))).ravel(), want, rtol=0, atol=tol)
        np.testing.assert_allclose(ctrl.step(0.1 * (k + 1), *y, reference=ref), want, rtol=0, atol=tol)


@pytest.mark.parametrize("arm_name", ARMS)
def test_default_gains_follow_the_documented_rules(arms, rng, arm_name):
    """Kp = ω², Kd = 2ζω (ω = 20, ζ = 1); PD: ω_i = min(20, √(K_i/M_i)), Kp = ω_i² M_i, Kd = 2ω_i M_i with
    M_i = D_ii(q_d(0)) + J_i; Kv = 2·0.7·√(K J)."""
    arm = arms[arm_name]
    plant, reference = _setup(arm, rng)
    ct = controller_class("computed_torque_rigid").for_arm(arm, plant, reference)
    np.testing.assert_allclose(ct.Kp, 400.0)
    np.testing.assert_allclose(ct.Kd, 40.0)
    pd = controller_class("pd_gravity").for_arm(arm, plant, reference)
    M = np.diag(arm.inertia(reference.sample(0.0)[0])) + plant.motor_inertia
    w = np.minimum(20.0, np.sqrt(plant.stiffness / M))
    np.testing.assert_allclose(pd.Kp, w * w * M)
    np.testing.assert_allclose(pd.Kd, 2.0 * w * M)
    soft = FlexibleJointPlant(arm, np.full(arm.n, 1e-2), plant.motor_inertia)  # a spring softer than any loop
    assert np.all(controller_class("pd_gravity").for_arm(arm, soft, reference).Kp < 400.0 * M)
    stiff = FlexibleJointPlant(arm, np.full(arm.n, 1e9), plant.motor_inertia)
    np.testing.assert_allclose(controller_class("pd_gravity").for_arm(arm, stiff, reference).Kp, 400.0 * M)
    sp = controller_class("singular_perturbation").for_arm(arm, plant, reference, bandwidth=5.0)
    np.testing.assert_allclose(sp.Kp, 25.0)
    np.testing.assert_allclose(sp.Kv, 1.4 * np.sqrt(plant.stiffness * plant.motor_inertia))


@pytest.mark.parametrize("arm_name", ARMS)
def test_dsc_known_is_the_dsc_with_the_truth_held(arms, base_sets, rng, arm_name):
    """dsc_known gives the adaptive DSC's torque and filter rates at θ̂ = θ, and θ̂̇ = 0."""
    from tests.oracles.paper_dsc import random_gains

    arm, base = arms[arm_name], base_sets[arm_name]
    n, p = arm.n, base.count
    plant, reference = _setup(arm, rng)
    truth = ThetaHat(base.nominal, *plant.nominal_theta())
    gains = random_gains(n, p, rng)
    known = controller_class("dsc_known")(arm, base, gains, truth, reference)
    adaptive = AdaptiveDSC(arm, base, gains, truth, reference)
    y, ref = _sample(n, rng)
    x = np.concatenate([rng.uniform(-1, 1, 2 * n), truth.stacked()])
    a, b = known.law(0.0, x, y, ref), adaptive.law(0.0, x, y, ref)
    np.testing.assert_allclose(a.u, b.u, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(a.dx[: 2 * n], b.dx[: 2 * n], rtol=1e-12, atol=1e-12)
    assert np.all(a.dx[2 * n :] == 0.0) and np.any(b.dx[2 * n :] != 0.0)
    assert known.estimate_blocks() == ()


def test_unknown_type_lists_the_known_ones():
    """controller_class of an unknown type is a ConfigError naming controller.type and every known type."""
    with pytest.raises(ConfigError, match="controller.type") as info:
        controller_class("pid")
    assert all(name in str(info.value) for name in CONTROLLER_TYPES)


def _experiment(kind, **simulation):
    exp = load_experiment("paper/baseline")
    raw = copy.deepcopy(exp.raw)
    raw["controller"] = {"type": kind} if not isinstance(kind, dict) else kind
    raw["simulation"] = {**raw.get("simulation", {}), **simulation}
    return parse_experiment(raw, exp.source)


@pytest.mark.parametrize("kind", STATELESS + ("dsc_known",))
def test_each_baseline_runs_alike_on_both_engines_and_sampled(kind):
    """A 0.5 s paper-arm run: cvodes and scipy agree (over the first 0.1 s, before the rigid law's divergence at
    0.21 s);
    a stateless law's sampled run stays near its continuous one (dsc_known's suggested gains differ by mode)."""
    runs = {}
    for engine in ("cvodes", "scipy"):
        for mode in ("continuous", "sampled"):
            setup = build(_experiment(kind, duration=0.5, engine=engine, mode=mode))
            runs[engine, mode] = run(setup)[0]
    w = 101  # samples of the first 0.1 s at 1 kHz
    for mode in ("continuous", "sampled"):
        a, b = runs["cvodes", mode].q[:w], runs["scipy", mode].q[:w]
        assert np.max(np.abs(a - b)) < 1e-4 * (np.max(np.abs(b)) + 1e-3), mode
    c, s = runs["cvodes", "continuous"], runs["cvodes", "sampled"]
    assert kind == "dsc_known" or np.max(np.abs(c.q[:w] - s.q[:w])) < 0.05 * (np.max(np.abs(c.error[:w])) + 0.01)


def test_a_baseline_gain_of_the_wrong_size_names_its_key():
    """controller.gains.Kp with 3 entries on the 2-joint arm is a ConfigError naming the key."""
    with pytest.raises(ConfigError, match=r"controller\.gains\.Kp"):
        build(_experiment({"type": "pd_gravity", "gains": {"Kp": [1.0, 2.0, 3.0]}}))
