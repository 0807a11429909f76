"""Any URDF arm: UR5 and Panda under the flexible-joint DSC, gains from the tuning procedure, URDFs from disk."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
import yaml
from scipy.integrate import solve_ivp

from fjdsc._resources import configs_dir
from fjdsc.config import load_experiment, parse_experiment
from fjdsc.controllers.dsc.tuning.suggest import joint_closed_loop, sinusoid_error_ratio, suggest_gains
from fjdsc.errors import RobotModelError
from fjdsc.experiment.build import build, run
from fjdsc.model.rigid import RobotSpec, load_robot
from fjdsc.plant import FlexibleJointPlant
from fjdsc.reference import SinusoidReference

ARM_CONFIGS = {"ur5": "ur5_fj", "panda": "panda_fj"}


@pytest.fixture(scope="module", params=sorted(ARM_CONFIGS))
def short_run(request):
    """The arm's config over its first 0.3 s (estimates from 50 % of the truth)."""
    setup = build(load_experiment(ARM_CONFIGS[request.param], {"simulation": {"duration": 0.3}}))
    result, metrics = run(setup)
    return setup, result, metrics


def test_short_run_tracks(short_run):
    """Over 0.3 s from wrong estimates the run stays bounded and every joint within 5 % of its amplitude."""
    setup, result, metrics = short_run
    assert not metrics.diverged
    assert np.all(np.abs(result.error) <= 0.05 * setup.reference.amplitude)


def test_short_run_stiffness_inverse_estimate_moves_to_truth(short_run):
    """θ̂2 = K̂⁻¹ is closer to the true K⁻¹ after 0.3 s than at the start, on every joint."""
    setup, result, _ = short_run
    n, p = setup.rigid.n, setup.base.count
    truth = 1.0 / setup.plant.stiffness
    start, end = result.theta_hat[0, p : p + n], result.theta_hat[-1, p : p + n]
    assert np.all(np.abs(end - truth) < np.abs(start - truth))


def test_short_run_torques_within_effort_limits(short_run):
    """The motor torques stay within the URDF's effort limits."""
    setup, _, metrics = short_run
    assert np.all(np.asarray(metrics.max_abs_torque) <= setup.rigid.effort_limits())


def _rigid_with_motor_inertia(rigid, J, u):
    """q̈ of the rigid arm with the motor inertia added to D: the K → ∞ limit of eqs. (1)-(2)."""
    def rhs(t, x):
        n = rigid.n
        q, dq = x[:n], x[n:]
        D = rigid.inertia(q) + np.diag(J)
        h = rigid.inverse_dynamics(q, dq, np.zeros(n))
        return np.concatenate([dq, np.linalg.solve(D, u(t) - h)])
    return rhs


def test_flexible_plant_tends_to_rigid_as_stiffness_grows(arms):
    """Under the same motor torque, the UR5's link motion approaches the rigid arm's (with J added) as K grows."""
    rigid = arms["ur5"]
    n = rigid.n
    J = np.full(n, 0.05)
    q0 = np.array([0.0, -1.2, 1.5, -1.9, -1.57, 0.0])
    G0 = rigid.gravity(q0)
    u = lambda t: G0 + 2.0 * np.sin(2 * np.pi * 2.0 * t + np.arange(n))  # noqa: E731
    t_eval = np.linspace(0.0, 0.2, 41)
    rigid_q = solve_ivp(_rigid_with_motor_inertia(rigid, J, u), (0, 0.2), np.concatenate([q0, np.zeros(n)]),
                        t_eval=t_eval, rtol=1e-9, atol=1e-11).y[:n]
    gaps = []
    for K in (1e2, 1e3, 1e4):
        plant = FlexibleJointPlant(rigid, np.full(n, K), J)
        x0 = np.concatenate([q0, np.zeros(n), q0 + G0 / K, np.zeros(n)])
        sol = solve_ivp(lambda t, x, plant=plant: plant.derivative(x, u(t)), (0, 0.2), x0, method="LSODA",
                        t_eval=t_eval, rtol=1e-9, atol=1e-11)
        gaps.append(np.max(np.abs(sol.y[:n] - rigid_q)))
    assert gaps[0] > gaps[1] > gaps[2]
    assert gaps[2] < 0.05 * gaps[0]


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_suggested_gains_meet_their_budget(arms, base_sets, name):
    """The ladder's linear model predicts a steady error within the budget and stable poles on every joint."""
    exp = load_experiment(ARM_CONFIGS[name])
    setup = build(exp)
    s = suggest_gains(arms[name], setup.plant.stiffness, setup.plant.motor_inertia, setup.reference, 20.0,
                      error_budget=0.005, base=base_sets[name])
    assert np.all(s.predicted_error_ratio <= 0.0055)
    assert all(np.all(poles.real < 0) for poles in s.poles)
    assert np.all(s.bandwidth >= 20.0)


def test_error_estimate_matches_linear_model():
    """The filter-lag estimate K τ1 ω_ref / (Λ1 Λ2) is the linear model's steady error when small."""
    d, k, j, w, rho, w_ref = 2.0, 2e4, 0.2, 30.0, 3.0, np.pi
    gains = dict(Lambda1=w, Lambda2=rho * w * d, Lambda3=rho**2 * w, Lambda4=rho**3 * w * j,
                 tau1=1 / (rho**4 * w), tau2=1 / (rho**4 * w))
    A, B = joint_closed_loop(d, k, j, **gains)
    estimate = k * gains["tau1"] * w_ref / (gains["Lambda1"] * gains["Lambda2"])
    assert sinusoid_error_ratio(A, B, w_ref) == pytest.approx(estimate, rel=0.05)


def test_gains_yaml_is_a_valid_controller_section(arms, base_sets):
    """``to_yaml`` gives a controller section the config schema accepts and the arm's sizes fit."""
    rigid = arms["ur5"]
    ref = SinusoidReference(np.full(6, 0.3), np.full(6, 0.5), np.full(6, -np.pi / 2),
                            np.array([0.0, -1.2, 1.5, -1.9, -1.57, 0.0]))
    s = suggest_gains(rigid, 2e4, 0.2, ref, 20.0, base=base_sets["ur5"], sample_rate=5000.0)
    data = yaml.safe_load((configs_dir() / "ur5_fj.yaml").read_text())
    data["controller"] = yaml.safe_load(s.to_yaml(rigid.joint_names))["controller"]
    setup = build(parse_experiment(data))
    np.testing.assert_allclose(setup.controller.gains.tau1, s.gains["tau1"], rtol=1e-3)
    assert any("sampled loop" in note for note in s.notes)


def test_urdf_from_disk_works_like_a_name(arms, tmp_path):
    """A copy of the UR5 URDF loaded by path (and from a config) gives the same arm as the name."""
    path = tmp_path / "my_ur5.urdf"
    shutil.copy(RobotSpec(name="ur5").urdf_path(), path)
    by_path = load_robot(RobotSpec(urdf=str(path)))
    q = np.linspace(-1, 1, 6)
    np.testing.assert_allclose(by_path.inertia(q), arms["ur5"].inertia(q), rtol=1e-12)
    data = yaml.safe_load((configs_dir() / "ur5_fj.yaml").read_text())
    data["robot"] = {"urdf": str(path), "gravity": [0.0, 0.0, -9.81]}
    assert build(parse_experiment(data)).rigid.joint_names == arms["ur5"].joint_names


_LINK = ('<link name="{0}"><inertial><mass value="1"/>'
         '<inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>')


def _urdf(tmp_path, joint_type):
    limit = '<limit lower="-1" upper="1" effort="10" velocity="1"/>' if joint_type in ("revolute", "prismatic") else ""
    body = (_LINK.format("base") + _LINK.format("l1")
            + f'<joint name="j1" type="{joint_type}"><parent link="base"/><child link="l1"/>'
            f'<axis xyz="0 0 1"/>{limit}</joint>')
    path = tmp_path / f"{joint_type}.urdf"
    path.write_text(f'<?xml version="1.0"?><robot name="arm">{body}</robot>')
    return path


@pytest.mark.parametrize("joint_type, message", [
    ("floating", "joint 'j1' is floating: fjdsc controls fixed-base arms"),
    ("fixed", "no actuated joint"),
    ("screw", "joint 'j1' has type 'screw', expected one of revolute"),
])
def test_unsupported_urdf_gives_a_clear_error(tmp_path, joint_type, message):
    """A floating base, no actuated joint or an unknown joint type fails with one message naming the file."""
    path = _urdf(tmp_path, joint_type)
    with pytest.raises(RobotModelError, match=message) as err:
        load_robot(RobotSpec(urdf=str(path)))
    assert str(path) in str(err.value)


def test_gains_command_prints_pasteable_yaml(capsys):
    """``fjdsc gains CONFIG`` prints a controller section with one Γ1 entry per base parameter."""
    from fjdsc.cli.main import main

    assert main(["gains", str(configs_dir() / "ur5_fj.yaml"), "--bandwidth", "20"]) == 0
    section = yaml.safe_load(capsys.readouterr().out)["controller"]
    assert len(section["gains"]["Gamma1"]) == 36 and len(section["gains"]["Lambda1"]) == 6


def test_gains_command_needs_stiffness(capsys):
    """``fjdsc gains ur5`` without K and J is a user error with a one-line message."""
    from fjdsc.cli.main import EXIT_USER_ERROR, main

    assert main(["gains", "ur5"]) == EXIT_USER_ERROR
    assert "--stiffness" in capsys.readouterr().err


def test_suggested_gains_keep_xarm7_bounded_with_motor_inertia_estimates_positive():
    """On xarm7 (no tuned config) suggested gains track for 1 s from 50 % estimates, every Ĵ staying positive."""
    # its 120 s budget guards a crawl
    setup = build(load_experiment("arms/xarm7_fj", {"simulation": {"duration": 1.0}}))
    result, metrics = run(setup)
    n, p = setup.rigid.n, setup.base.count
    assert not metrics.diverged
    assert np.all(result.theta_hat[:, p + 2 * n :] > 0)
    assert np.all(np.abs(result.error) <= 0.05 * setup.reference.amplitude)


def test_adaptation_gains_scale_with_drift_fraction_over_adaptation_time(arms, base_sets):
    """Γ2, Γ3, Γ4 are proportional to the drift fraction f (f ≤ 1) and inversely to the adaptation time T_a."""
    rigid, base = arms["ur5"], base_sets["ur5"]
    ref = SinusoidReference(np.full(6, 0.3), np.full(6, 0.5), np.full(6, -np.pi / 2),
                            np.array([0.0, -1.2, 1.5, -1.9, -1.57, 0.0]))
    K, J = np.array([2e4, 2e4, 2e4, 3e3, 3e3, 3e3]), np.array([0.2, 0.2, 0.2, 0.05, 0.05, 0.05])
    g = {(f, T): suggest_gains(rigid, K, J, ref, 20.0, drift_fraction=f, adaptation_time=T, base=base).gains
         for f, T in ((1.0, 1.0), (0.5, 1.0), (1.0, 2.0))}
    for name in ("Gamma2", "Gamma3", "Gamma4"):
        np.testing.assert_allclose(g[0.5, 1.0][name], 0.5 * np.asarray(g[1.0, 1.0][name]), rtol=1e-6)
        np.testing.assert_allclose(g[1.0, 2.0][name], 0.5 * np.asarray(g[1.0, 1.0][name]), rtol=1e-6)
