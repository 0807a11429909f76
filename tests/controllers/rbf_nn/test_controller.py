"""The RBF-NN baseline against its equations written out independently, its basis, its engines and its config."""

from __future__ import annotations

import copy

import casadi as ca
import numpy as np
import pytest

from fjdsc.config import load_experiment
from fjdsc.config.loading import parse_experiment
from fjdsc.controllers import controller_class
from fjdsc.controllers.base import Measurement, ReferenceSample
from fjdsc.errors import ConfigError
from fjdsc.experiment.build import build, run
from fjdsc.plant import FlexibleJointPlant
from fjdsc.reference import SinusoidReference

KIND = "rbf_nn_backstepping"


def _controller(arm, rng, **network):
    n = arm.n
    plant = FlexibleJointPlant(arm, rng.uniform(50, 500, n), rng.uniform(0.01, 0.1, n))
    reference = SinusoidReference(amplitude=np.full(n, 0.3), frequency=np.full(n, 0.5), phase=np.zeros(n),
                                  offset=rng.uniform(-0.5, 0.5, n))
    gains = {k: rng.uniform(0.5, 5.0, n) for k in ("Lambda1", "Lambda2", "Lambda3", "Lambda4", "Gamma2", "eta2")}
    gains.update(tau1=rng.uniform(0.01, 0.05, n), tau2=rng.uniform(0.01, 0.05, n))
    network = {"Gamma_W1": rng.uniform(1, 5, n), "Gamma_W2": rng.uniform(1, 5, n), "sigma1": rng.uniform(0.1, 1, n),
               "sigma2": rng.uniform(0.1, 1, n), **network}
    return controller_class(KIND).for_arm(arm, plant, reference, gains, network, fraction=0.7), plant


def _gaussians(z, centres, widths):
    """s_j = exp(−Σ_k (z_k − c_jk)² / b_k²), centre by centre."""
    return np.array([np.exp(-np.sum((z - c) ** 2 / widths**2)) for c in centres])


def _expected(ctrl, x, y, ref):
    """u and ẋ_c as the module docstring writes them, with Ŵ1, Ŵ2 as matrices."""
    g, n = ctrl.gains, ctrl.n
    l1, l2 = ctrl.link.size, ctrl.motor.size
    alpha1, alpha2, th2 = x[:n], x[n : 2 * n], x[2 * n : 3 * n]
    W1 = x[3 * n : 3 * n + l1 * n].reshape(n, l1).T  # column i: joint i
    W2 = x[3 * n + l1 * n :].reshape(n, l2).T
    e = y.q - ref.q_d
    v1 = ref.dq_d - g.Lambda1 * e
    a1 = ref.ddq_d - g.Lambda1 * (y.dq - ref.dq_d)
    r1 = y.dq - v1
    S1 = _gaussians(np.concatenate([y.q, y.dq, v1, a1]), ctrl.link.centres, ctrl.link.widths)
    tau_d = W1.T @ S1 - np.diag(g.Lambda2) @ r1
    alpha1_bar = y.q + np.diag(tau_d) @ th2
    dalpha1 = (alpha1_bar - alpha1) / g.tau1
    z1 = y.q_m - alpha1
    alpha2_bar = dalpha1 - g.Lambda3 * z1
    dalpha2 = (alpha2_bar - alpha2) / g.tau2
    z2 = y.dq_m - alpha2
    S2 = np.array([_gaussians(np.array([y.q_m[i] - y.q[i], dalpha2[i]]), ctrl.motor.centres, ctrl.motor.widths)
                   for i in range(n)]).T  # column i: S2(Z2_i)
    u = np.array([W2[:, i] @ S2[:, i] for i in range(n)]) - g.Lambda4 * z2
    dth2 = -g.Gamma2 * tau_d * r1 - g.eta2 * g.Gamma2 * th2
    dW1 = -(np.outer(S1, r1) + W1 * g.sigma1) * g.Gamma_W1
    dW2 = -(S2 * z2 + W2 * g.sigma2) * g.Gamma_W2
    return u, np.concatenate([dalpha1, dalpha2, dth2, dW1.T.ravel(), dW2.T.ravel()])


def test_basis_is_the_gaussian_formula(arms, rng):
    """GaussianBasis gives exp(−Σ (z − c)²/b²) for each centre, numerically and on CasADi SX."""
    from fjdsc.controllers.ops import NUMPY, casadi_ops
    from fjdsc.controllers.rbf_nn.basis import GaussianBasis, grid_centres

    basis = GaussianBasis(rng.uniform(-2, 2, (9, 5)), rng.uniform(0.5, 3, 5))
    zs = ca.SX.sym("z", 5)
    f = ca.Function("S", [zs], [basis(casadi_ops(), zs)])
    for _ in range(3):
        z = rng.uniform(-3, 3, 5)
        want = _gaussians(z, basis.centres, basis.widths)
        np.testing.assert_allclose(basis(NUMPY, z), want, rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(np.array(f(z)).ravel(), want, rtol=1e-12, atol=1e-14)
    grid = grid_centres(3, np.array([1.0, 2.0]))
    assert grid.shape == (9, 2) and {tuple(c) for c in grid} == {(a, b) for a in (-1, 0, 1) for b in (-2, 0, 2)}


@pytest.mark.parametrize("arm_name", ("paper", "ur5", "panda"))
def test_law_is_its_equations_numerically_symbolically_and_in_step(arms, rng, arm_name):
    """u and every entry of ẋ_c equal the equations at random states: law, its SX form, and Controller.step."""
    ctrl, _ = _controller(arms[arm_name], rng)
    n, s = ctrl.n, ctrl.state_size
    xs, ys, rs = ca.SX.sym("x", s), ca.SX.sym("y", 4 * n), ca.SX.sym("r", 3 * n)
    sig = ctrl.symbolic_signals(ca.SX.sym("t"), xs, Measurement(*ca.vertsplit(ys, n)),
                                ReferenceSample(*ca.vertsplit(rs, n)), None)
    f = ca.Function("law", [xs, ys, rs], [sig.u, sig.dx])
    for _ in range(3):
        y = Measurement(*(rng.uniform(-1, 1, n) for _ in range(4)))
        ref = ReferenceSample(*(rng.uniform(-1, 1, n) for _ in range(3)))
        x = rng.uniform(-1, 1, s)
        u, dx = _expected(ctrl, x, y, ref)
        out = ctrl.law(0.0, x, y, ref)
        np.testing.assert_allclose(out.u, u, rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(out.dx, dx, rtol=1e-10, atol=1e-10)
        su, sdx = f(x, np.concatenate(y), np.concatenate(ref))
        np.testing.assert_allclose(np.array(su).ravel(), u, rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(np.array(sdx).ravel(), dx, rtol=1e-10, atol=1e-10)
    ctrl.reset()  # step: the law at the initial state, which starts the filters on their inputs
    x0 = ctrl.initial_state(0.0, y, ref)
    np.testing.assert_allclose(ctrl.step(0.0, *y, reference=ref), _expected(ctrl, x0, y, ref)[0],
                               rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(x0[2 * n : 3 * n], ctrl.theta2_0)
    assert np.all(x0[3 * n :] == 0.0)
    u0, dx0 = _expected(ctrl, x0, y, ref)
    assert np.allclose(dx0[:n], 0.0) and np.allclose(dx0[n : 2 * n], 0.0)  # α1(0) = ᾱ1, α2(0) = ᾱ2


def test_state_blocks_cover_the_state(arms, rng):
    """The blocks stack to x_c: α1, α2 not estimates; θ̂2, Ŵ1 (l1 n), Ŵ2 (l2 n) estimates; defaults l1 = 11, l2 = 25."""
    ctrl, plant = _controller(arms["ur5"], rng)
    blocks = ctrl.state_blocks()
    assert sum(b.size for b in blocks) == ctrl.state_size
    assert [b.name for b in ctrl.estimate_blocks()] == ["theta_hat2", "W_hat1", "W_hat2"]
    assert ctrl.link.size == 11 and ctrl.motor.size == 25 and ctrl.link.centres.shape[1] == 4 * ctrl.n
    np.testing.assert_allclose(ctrl.initial_estimates()[: ctrl.n], 0.7 / plant.stiffness)


def _experiment(name, controller, **simulation):
    exp = load_experiment(name)
    raw = copy.deepcopy(exp.raw)
    raw["controller"] = {"type": KIND, **controller}
    raw["simulation"] = {**raw.get("simulation", {}), **simulation}
    return parse_experiment(raw, exp.source)


def test_engines_and_step_agree_on_the_paper_arm():
    """0.3 s on the paper arm with one gain set: cvodes = scipy (continuous), compiled sampled = Controller.step
    sampled, and the 5 kHz sampled run stays near the continuous one."""
    gains = dict(build(_experiment("paper/baseline", {})).controller.gains.__dict__)
    explicit = {k: np.asarray(gains[k]).tolist() for k in ("Lambda1", "Lambda2", "Lambda3", "Lambda4", "tau1", "tau2",
                                                          "Gamma2", "eta2")}
    runs = {}
    for engine in ("cvodes", "scipy"):
        for mode in ("continuous", "sampled"):
            setup = build(_experiment("paper/baseline", {"gains": explicit}, duration=0.3, engine=engine, mode=mode,
                                      sample_rate=5000.0))
            runs[engine, mode] = run(setup)[0]
            assert not runs[engine, mode].diverged
    scale = np.max(np.abs(runs["cvodes", "continuous"].error))
    for mode in ("continuous", "sampled"):
        assert np.max(np.abs(runs["cvodes", mode].q - runs["scipy", mode].q)) < 1e-4 * (scale + 1e-3), mode
    assert np.max(np.abs(runs["cvodes", "continuous"].q - runs["cvodes", "sampled"].q)) < 0.05 * scale


@pytest.mark.parametrize("config", ("paper/baseline", "ur5_fj", "panda_fj"))
def test_default_runs_stay_bounded_on_each_arm(config):
    """With its default rules the baseline runs 0.5 s on the paper arm, UR5 and Panda without diverging,
    its error below the reference amplitude and its weights moved from 0."""
    setup = build(_experiment(config, {}, duration=0.5))
    result, metrics = run(setup)
    assert not result.diverged, result.message
    amplitude = setup.reference.amplitude_per_joint()
    assert np.all(np.asarray(metrics.max_abs_error) < amplitude)
    assert np.any(setup.controller.block(result.controller_state[-1], "W_hat1") != 0.0)


@pytest.mark.parametrize("controller, key", [
    ({"network": {"link": {"node": 3}}}, "controller.network.link.node"),
    ({"network": {"sigma1": -1.0}}, "controller.network.sigma1"),
    ({"network": {"motor": {"nodes_per_input": 0}}}, "controller.network.motor.nodes_per_input"),
    ({"network": {"link": {"nodes": 2.5}}}, "controller.network.link.nodes"),
    ({"network": {"link": {"range": [1.0, 2.0]}}}, "controller.network.link.range"),
    ({"network": {"motor": {"width": [1.0, 2.0, 3.0]}}}, "controller.network.motor.width"),
    ({"network": {"Gamma_W1": [1.0, 2.0, 3.0]}}, "controller.network.Gamma_W1"),
    ({"gains": {"Lambda1": 1.0}}, "controller.gains"),
    ({"gains": {"suggest": {}}, "theta_hat0": {"fraction": -0.5}}, "controller.theta_hat0.fraction"),
    ({"netwrk": {}}, "controller.netwrk"),
])
def test_bad_keys_are_refused_naming_the_key(controller, key):
    """Unknown keys, non-positive values, wrong counts: a ConfigError naming the key."""
    with pytest.raises(ConfigError) as info:
        build(_experiment("paper/baseline", controller))
    assert key in str(info.value)


def test_unknown_key_suggests_the_close_one():
    """A misspelt network key is refused with the key it was probably meant to be."""
    with pytest.raises(ConfigError, match="did you mean 'Gamma_W1'"):
        build(_experiment("paper/baseline", {"network": {"Gamma_w1": 1.0}}))
