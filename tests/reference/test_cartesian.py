"""reference.type: cartesian: the joint trajectory puts the frame on its path, is smooth, keeps the limits, and
refuses what it cannot do (an unknown frame, an unreachable pose) naming the key and the waypoint."""

from __future__ import annotations

import re
import sys
import warnings

import numpy as np
import pinocchio as pin
import pytest
import yaml

from fjdsc.config import load_experiment
from fjdsc.errors import ConfigError, FjdscWarning
from fjdsc.experiment.build import build as build_experiment
from fjdsc.model.rigid import load_robot
from fjdsc.reference.cartesian import CartesianSection, build
from fjdsc.reference.cartesian_path import Circle, waypoint_path, waypoint_rotation_vectors
from fjdsc.reference.plugin import TrajectoryContext
from fjdsc.simulation import simulate
from tests.conftest import ARM_SPECS

READY = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])  # [rad] Panda's "ready" posture
FLANGE = "panda_link8"


def _reference(rigid, duration: float = 10.0, start=None, **section):
    section = CartesianSection.model_validate({"type": "cartesian", "frame": FLANGE, "seed": READY.tolist(),
                                               "sample_rate": 20.0, **section})
    return build(TrajectoryContext("test", rigid, duration, lambda key: "test.yaml", start), section)


def _pose(rigid, q):
    data = rigid.model.createData()
    pin.framesForwardKinematics(rigid.model, data, q)
    return data.oMf[rigid.model.getFrameId(FLANGE)].copy()


@pytest.fixture(scope="module")
def panda(arms):
    return arms["panda"]


@pytest.fixture(scope="module")
def start(panda):
    """The flange's pose at the ready posture."""
    return _pose(panda, READY)


@pytest.fixture(scope="module")
def waypoints(start):
    """Three positions about the ready posture's flange, and a turn of the flange about z at the last."""
    p0 = start.translation
    positions = [p0, p0 + [0.05, 0.03, -0.04], p0 + [0.0, 0.08, 0.02]]
    rpy = pin.rpy.matrixToRpy(start.rotation)
    orientations = [rpy, rpy, rpy + [0.0, 0.0, 0.3]]
    return {"times": [0.0, 0.6, 1.2], "positions": [list(p) for p in positions],
            "orientations": [list(o) for o in orientations]}


@pytest.fixture(scope="module")
def solved(panda, waypoints):
    return _reference(panda, **waypoints)


def test_forward_kinematics_of_the_joint_trajectory_meets_every_waypoint(panda, waypoints, solved):
    """At each waypoint's time the flange is within the IK's tolerances (1e-5 m, 1e-4 rad) of its pose."""
    for t, p, rpy in zip(waypoints["times"], waypoints["positions"], waypoints["orientations"]):
        pose = _pose(panda, solved.sample(t)[0])
        assert np.linalg.norm(pose.translation - p) < 1e-5
        assert np.linalg.norm(pin.log3(pose.rotation.T @ pin.rpy.rpyToMatrix(*rpy))) < 1e-4


def test_between_samples_the_flange_stays_near_the_path(panda, waypoints, solved):
    """Halfway between two IK samples (20 Hz) the interpolated joints keep the flange within 0.1 mm of the path
    (the path sampled at 40 Hz: its odd samples are those midpoints)."""
    rotations = np.array([pin.rpy.rpyToMatrix(*o) for o in waypoints["orientations"]])
    fine = waypoint_path(np.array(waypoints["times"]), np.array(waypoints["positions"]), rotations, 40.0)
    np.testing.assert_allclose(fine.times[::2], solved.samples.times, atol=1e-12)
    worst = max(np.linalg.norm(_pose(panda, solved.sample(t)[0]).translation - p)
                for t, p in zip(fine.times[1::2], fine.positions[1::2]))
    assert 1e-9 < worst < 1e-4


def test_derivatives_are_those_of_q_d(solved):
    """q̇_d and q̈_d are the derivatives of q_d (central differences at times between the samples)."""
    h = 1e-6
    for t in np.random.default_rng(3).uniform(0.01, 1.19, 15):
        q, dq, ddq = solved.sample(t)
        (qp, dqp, _), (qm, dqm, _) = solved.sample(t + h), solved.sample(t - h)
        np.testing.assert_allclose((qp - qm) / (2 * h), dq, atol=1e-6 * (1 + np.abs(dq).max()))
        np.testing.assert_allclose((dqp - dqm) / (2 * h), ddq, atol=1e-5 * (1 + np.abs(ddq).max()))


def test_continuous_at_every_sample_and_at_rest_at_both_ends(solved):
    """q_d, q̇_d, q̈_d agree from both sides of every break, and q̇_d = q̈_d = 0 at the start and the end."""
    for t in solved.breaks[1:-1]:
        for left, right in zip(solved.sample(t - 1e-10), solved.sample(t + 1e-10)):
            np.testing.assert_allclose(left, right, atol=1e-6)
    for t in (solved.breaks[0], solved.breaks[-1]):
        _, dq, ddq = solved.sample(t)
        np.testing.assert_allclose(dq, 0.0, atol=1e-9)
        np.testing.assert_allclose(ddq, 0.0, atol=1e-7)


def test_a_narrowed_joint_range_is_kept_by_the_redundant_arm(waypoints):
    """With panda_joint3 held to ±0.02 rad of the seed, the IK moves the others: every sample stays inside.

    Without the limit the same path moves joint 3 by more than 0.02 rad (checked first)."""
    free = load_robot(ARM_SPECS["panda"])
    assert np.ptp(_reference(free, **waypoints).joints[:, 2]) > 0.04
    narrowed = load_robot(ARM_SPECS["panda"])
    narrowed.model.lowerPositionLimit[2], narrowed.model.upperPositionLimit[2] = -0.02, 0.02
    joints = _reference(narrowed, **waypoints).joints
    assert np.all(np.abs(joints[:, 2]) <= 0.02 + 1e-9)


def test_an_unreachable_pose_is_refused_naming_the_waypoint(panda, start):
    """A path that leaves the arm's reach: refused, naming the first waypoint it cannot reach and its time."""
    p0 = start.translation
    far = {"times": [0.0, 1.0, 2.0], "positions": [list(p0), list(p0 + [0.02, 0.0, 0.0]), [1.5, 0.0, 0.5]],
           "max_iterations": 20}
    with pytest.raises(ConfigError, match=r"reference\.positions: .*waypoints 2 and 3.* is not reachable: "
                                          r"the IK stopped [0-9.]+ mm") as caught:
        _reference(panda, **far)
    assert caught.value.source == "test.yaml"
    with pytest.raises(ConfigError, match=r"waypoint 1 of 2 \(t = 0 s\) is not reachable"):
        _reference(panda, times=[0.0, 1.0], positions=[[1.5, 0.0, 0.5], [1.5, 0.0, 0.6]], max_iterations=10)


def test_an_unknown_frame_is_refused_naming_frames_that_exist(panda):
    with pytest.raises(ConfigError, match=r"reference\.frame: no frame 'panda_link9'.*did you mean.*panda_link8"):
        _reference(panda, frame="panda_link9", times=[0, 1], positions=[[0.3, 0, 0.5]] * 2)


@pytest.mark.parametrize("section, key", [
    ({"times": [0, 1], "positions": [[0.3, 0, 0.5]] * 2, "circle": {"radius": 0.1, "period": 1}}, "circle"),
    ({"times": [0, 1, 2], "positions": [[0.3, 0, 0.5]] * 2}, "times"),
    ({"times": [0, 1], "positions": [[0.3, 0, 0.5]] * 2, "orientations": [[0, 0, 0]] * 3}, "orientations"),
    ({"circle": {"radius": 0.1, "period": 1, "turns": 1, "ramp": 2}}, "circle.ramp"),
    ({"circle": {"radius": 0.1, "period": 1, "turns": 1e6}}, "sample_rate"),
    ({"circle": {"radius": 0.1, "period": 1}, "seed": [0.0] * 7},
     r"seed: joint 'panda_joint4' at 0 is outside its limits \[-3\.072, -0\.0698\]"),
    ({"times": [0, 1], "positions": [[0.3, 0, 0.5]] * 2, "orientations": [[0, 0, 0], [0, 0, 3.1416]]},
     r"orientations: waypoint 2 of 2: its orientation is 180\.0° from the one before it"),
])
def test_inconsistent_sections_name_their_key(panda, section, key):
    with pytest.raises(ConfigError, match=rf"reference\.{key}(: |$)"):
        _reference(panda, **section)


def test_without_seed_or_initial_posture_it_asks_for_one(panda):
    section = CartesianSection.model_validate({"type": "cartesian", "frame": FLANGE, "times": [0, 1],
                                               "positions": [[0.3, 0, 0.5]] * 2})
    with pytest.raises(ConfigError, match=r"reference\.seed: give the posture the IK starts from"):
        build(TrajectoryContext("test", panda, 2.0, lambda key: "test.yaml"), section)


def test_the_circle_turns_at_a_constant_rate_between_rest_at_both_ends():
    """φ covers 2π·turns over turns·period + ramp; its rate is 2π/period between the ramps, 0 at both ends."""
    circle = Circle(np.zeros(3), 0.1, np.array([0, 0, 1.0]), np.array([1.0, 0, 0]), period=2.0, turns=2, ramp=1.0)
    t = np.linspace(0.0, circle.duration, 5001)
    phi = circle.angle(t)
    rate = np.gradient(phi, t)
    assert circle.duration == 5.0 and abs(phi[-1] - 4 * np.pi) < 1e-12 and phi[0] == 0.0
    np.testing.assert_allclose(rate[(t > 1.0) & (t < 4.0)], np.pi, rtol=1e-6)
    assert abs(rate[0]) < 1e-6 and abs(rate[-1]) < 1e-6 and np.all(np.diff(phi) >= 0.0)


def test_the_flange_draws_the_circle_through_its_start(panda, start):
    """circle without a center: it passes through the flange's start; every sample is r from the center in the
    horizontal plane, at the start's height and orientation (hold)."""
    r = _reference(panda, circle={"radius": 0.05, "period": 1.0, "ramp": 0.5})
    for q in r.joints:
        pose = _pose(panda, q)
        offset = pose.translation - (start.translation - [0.05, 0.0, 0.0])
        assert abs(np.hypot(offset[0], offset[1]) - 0.05) < 1e-5 and abs(offset[2]) < 1e-5
        assert np.linalg.norm(pin.log3(pose.rotation.T @ start.rotation)) < 1e-4
    np.testing.assert_allclose(r.joints[0], READY, atol=1e-6)


def test_a_waypoint_file_is_read_and_a_bad_cell_named(panda, start, tmp_path):
    p = start.translation
    good = tmp_path / "path.csv"
    good.write_text(f"# a comment\nt,x,y,z\n0,{p[0]},{p[1]},{p[2]}\n1,{p[0] + 0.03},{p[1]},{p[2]}\n")
    section = CartesianSection.model_validate({"type": "cartesian", "frame": FLANGE, "seed": READY.tolist(),
                                               "sample_rate": 10.0, "file": "path.csv"})
    ctx = TrajectoryContext("test", panda, 2.0, lambda key: str(tmp_path / "exp.yaml"))
    (tmp_path / "exp.yaml").write_text("")
    reference = build(ctx, section)
    assert abs(_pose(panda, reference.sample(1.0)[0]).translation[0] - p[0] - 0.03) < 1e-5
    good.write_text("t,x,y,z\n0,0.3,0,0.5\n1,0.3,zero,0.5\n")
    with pytest.raises(ConfigError, match=r"reference\.file: .*path\.csv: column 'y', row 2 \(line 3\): expected a "
                                          r"number, got 'zero'"):
        build(ctx, section)
    good.write_text("t,x,y,z,roll,pitch\n0,0.3,0,0.5,0,0\n1,0.3,0,0.5,0,0\n")
    with pytest.raises(ConfigError, match=r"all of roll, pitch, yaw or all of qx, qy, qz, qw"):
        build(ctx, section)


@pytest.fixture(scope="module")
def experiment_file(tmp_path_factory, start):
    """A short Panda experiment whose flange moves 3 cm along x and back."""
    p = start.translation.tolist()
    with open("configs/trajectories/panda_circle.yaml", encoding="utf-8") as f:
        raw = yaml.safe_load(f)
    raw["reference"] = {"type": "cartesian", "frame": FLANGE, "seed": READY.tolist(), "sample_rate": 50.0,
                        "times": [0.0, 0.15, 0.3], "positions": [p, [p[0] + 0.03, p[1], p[2]], p]}
    raw["simulation"].update(duration=0.3, output_rate=200.0)
    path = tmp_path_factory.mktemp("cart") / "short.yaml"
    path.write_text(yaml.safe_dump(raw))
    return path


#: The sampled mode at 5 kHz with the sampled loops' ladder ratio (benchmarks/arm_runs.py, SAMPLED_5K).
SAMPLED = {"simulation": {"mode": "sampled", "sample_rate": 5000.0}, "controller": {"gains": {"suggest": {"ratio": 2}}}}


@pytest.mark.parametrize("mode", ["continuous", "sampled"])
def test_every_engine_runs_it_alike(experiment_file, mode):
    """The compiled engines (CVODES; the compiled sampled loop) and the scipy engines track the solved trajectory
    alike."""
    runs = {}
    for engine in ("cvodes", "scipy"):
        overrides = {"simulation": dict(engine=engine, rtol=1e-9, atol=1e-11)}
        if mode == "sampled":
            overrides = {**SAMPLED, "simulation": {**SAMPLED["simulation"], **overrides["simulation"]}}
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", FjdscWarning)
            setup = build_experiment(load_experiment(experiment_file, overrides))
        runs[engine] = simulate(setup.plant, setup.controller, setup.reference, setup.x0, setup.experiment.options)
    a, b = runs["cvodes"], runs["scipy"]
    assert not a.diverged and np.abs(a.q_d - a.q_d[0]).max() > 0.01  # the arm moves, and tracks
    np.testing.assert_allclose(a.q, b.q, atol=1e-7)
    np.testing.assert_allclose(a.u, b.u, atol=1e-5 * np.abs(b.u).max())


def test_the_run_folder_keeps_the_joint_trajectory(experiment_file, tmp_path):
    """``fjdsc run`` writes reference_joints.csv (t and one column per joint: the IK's samples) and
    reference_pose.csv into the run folder."""
    from fjdsc.cli.main import main

    out = tmp_path / "run"
    assert main(["run", str(experiment_file), "--duration", "0.05", "--no-plots", "--out", str(out), "-q"]) == 0
    table = np.loadtxt(out / "reference_joints.csv", delimiter=",", skiprows=1)
    header = (out / "reference_joints.csv").read_text().splitlines()[0].split(",")
    assert header == ["t", *(f"panda_joint{j}" for j in range(1, 8))]
    assert table.shape == (16, 8) and table[-1, 0] == pytest.approx(0.3)
    np.testing.assert_allclose(table[0, 1:], READY, atol=1e-6)
    pose = (out / "reference_pose.csv").read_text().splitlines()
    assert pose[0] == "t,x,y,z,qx,qy,qz,qw" and len(pose) == 17


def test_near_singular_samples_are_warned_and_fast_paths_by_the_feasibility_check(panda, start, experiment_file):
    """A threshold above every sample's σ_min warns with the value, naming the sample; a 0.25 m move in 0.3 s,
    faster than the URDF allows panda_joint2 (2.175 rad/s), is warned by the experiment's feasibility check."""
    p0 = start.translation.tolist()
    quick = {"times": [0.0, 0.3], "positions": [p0, [p0[0] + 0.25, p0[1], p0[2]]], "sample_rate": 50.0}
    with pytest.warns(FjdscWarning, match=r"(waypoint|the path at).*near a singularity: the smallest singular value "
                                          r"of the Jacobian of 'panda_link8' is [0-9.]+ \(< singular_threshold 10\)"):
        _reference(panda, singular_threshold=10.0, **quick)
    with warnings.catch_warnings():
        warnings.simplefilter("error", FjdscWarning)  # the default threshold: this path is not near a singularity
        _reference(panda, **{**quick, "times": [0.0, 3.0]})
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", FjdscWarning)
        build_experiment(load_experiment(experiment_file, {"reference": quick}))
    assert any(re.search(r"joint 'panda_joint2' moves at [3-9][0-9.]* rad/s .*above its URDF velocity limit 2\.175",
                         str(w.message)) for w in caught), [str(w.message) for w in caught]


def test_without_pink_the_error_says_which_extra_installs_it(panda, waypoints, monkeypatch):
    from fjdsc._extras import MissingExtra

    monkeypatch.setitem(sys.modules, "pink", None)  # import pink raises ImportError
    with pytest.raises(MissingExtra, match=r"reference\.type: cartesian needs pink: pip install 'fjdsc\[traj"):
        _reference(panda, **waypoints)


def test_the_bundled_panda_circle_draws_two_turns_of_10_cm_in_8_s():
    """configs/trajectories/panda_circle.yaml: the flange's targets lie on a horizontal circle of radius 0.1 m
    through its ready pose, turning 4π in 8 s, the run lasts the path, and the second turn repeats the first's
    joint positions."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", FjdscWarning)  # no singularity, speed or duration warning
        setup = build_experiment(load_experiment("trajectories/panda_circle"))
    reference = setup.reference
    positions = reference.samples.positions
    center = positions[0] - [0.1, 0.0, 0.0]
    np.testing.assert_allclose(np.hypot(*(positions - center)[:, :2].T), 0.1, atol=1e-12)
    np.testing.assert_allclose(positions[:, 2], positions[0, 2], atol=1e-12)
    turned = np.unwrap(np.arctan2(*(positions - center)[:, 1::-1].T))
    assert reference.duration == setup.experiment.options.duration == 8.0
    assert turned[-1] - turned[0] == pytest.approx(4 * np.pi, abs=1e-9)
    # the IK is a function of the pose (the posture task settles the redundancy): both turns, the same joints
    t = np.linspace(1.0, 3.5, 101)  # the first turn at the constant rate; the second is 3.5 s later
    # (to 1e-6 rad: at 25 Hz the second turn's samples fall at other phases, 5e-8 rad of interpolation apart)
    np.testing.assert_allclose(reference.on_grid(t)[0], reference.on_grid(t + 3.5)[0], atol=1e-6)


def test_orientations_turn_the_short_way_from_each_waypoint_and_may_pass_half_a_turn():
    """Yaw 0°, 120°, 240° about z: ρ_z = 0, 2π/3, 4π/3 (not −2π/3 at the last), and the sampled orientations
    turn monotonically about z; yaw 0° then 200°: the short way, −160°."""
    about_z = [pin.rpy.rpyToMatrix(0.0, 0.0, np.radians(a)) for a in (0.0, 120.0, 240.0)]
    np.testing.assert_allclose(waypoint_rotation_vectors(np.array(about_z))[:, 2], [0, 2 * np.pi / 3, 4 * np.pi / 3],
                               atol=1e-12)
    path = waypoint_path(np.array([0.0, 1.0, 2.0]), np.zeros((3, 3)), np.array(about_z), 50.0)
    yaw = np.unwrap([np.arctan2(R[1, 0], R[0, 0]) for R in path.rotations])
    assert np.all(np.diff(yaw) >= -1e-12) and yaw[-1] == pytest.approx(4 * np.pi / 3)
    back = [pin.rpy.rpyToMatrix(0.0, 0.0, 0.0), pin.rpy.rpyToMatrix(0.0, 0.0, np.radians(200.0))]
    assert waypoint_rotation_vectors(np.array(back))[1, 2] == pytest.approx(np.radians(-160.0))


def test_an_arm_of_two_joints_follows_the_position_alone(paper_arm):
    """The paper's planar arm (2 joints) draws a circle with its tip under ``orientations: free``; with the
    orientation held the same circle is refused, saying that free follows the position alone."""
    seed = [0.3, 0.5]
    circle = {"radius": 0.05, "period": 1.0}
    section = {"type": "cartesian", "frame": "tip", "seed": seed, "circle": circle, "sample_rate": 20.0}
    ctx = TrajectoryContext("test", paper_arm, 5.0, lambda key: "test.yaml")
    reference = build(ctx, CartesianSection.model_validate({**section, "orientations": "free"}))
    data = paper_arm.model.createData()
    tips = []
    for q in reference.joints:
        pin.framesForwardKinematics(paper_arm.model, data, q)
        tips.append(data.oMf[paper_arm.model.getFrameId("tip")].translation.copy())
    offsets = np.array(tips) - (tips[0] - [0.05, 0.0, 0.0])
    np.testing.assert_allclose(np.hypot(offsets[:, 0], offsets[:, 1]), 0.05, atol=1e-5)
    with pytest.raises(ConfigError, match=r"an arm of 2 joints cannot set all 6 pose coordinates: orientations: free"):
        build(ctx, CartesianSection.model_validate({**section, "max_iterations": 5}))


def test_a_sample_the_posture_task_holds_off_its_pose_finishes_with_a_weaker_pull(panda, start, monkeypatch):
    """With a posture cost of 0.1 the frame and posture tasks balance 18 µm short of a 10 cm move's samples;
    the IK then weakens the pull and meets the tolerances. Without that (STALL = inf) the same path is refused."""
    import fjdsc.reference.cartesian_ik as ik

    p = start.translation.tolist()
    move = {"times": [0, 1], "positions": [p, [p[0] + 0.1, p[1] + 0.1, p[2] - 0.1]], "posture_cost": 0.1}
    reference = _reference(panda, **move)
    assert np.linalg.norm(_pose(panda, reference.sample(1.0)[0]).translation - move["positions"][1]) < 1e-5
    monkeypatch.setattr(ik, "STALL", np.inf)
    with pytest.raises(ConfigError, match=r"is not reachable: the IK stopped 0\.0[0-9]+ mm"):
        _reference(panda, **move)
