"""Every fixed-base arm of example-robot-data: base-parameter count equal to an independent rank.

The independent rank does not use the regressor: it perturbs each body's ten
inertial parameters in turn (``pin.Inertia.FromDynamicParameters``), evaluates
``pin.rnea`` at random states, and takes the numerical rank (SVD) of the
resulting linear map. Every URDF file of example-robot-data is classified
explicitly (fixed-base arm, refused with a reason, or skipped as floating-base),
so that a new file in a new version is noticed.
"""

from __future__ import annotations

import warnings

import numpy as np
import pinocchio as pin
import pytest

from fjdsc._resources import example_robot_data_share
from fjdsc.errors import FjdscWarning, RobotModelError
from fjdsc.model.base_parameters import RANK_RTOL, compute_base_parameters
from fjdsc.model.rigid import RobotSpec, load_robot

ROBOTS = example_robot_data_share() / "example-robot-data" / "robots"

PANDA_FINGERS = ("panda_finger_joint1", "panda_finger_joint2")

#: Fixed-base arms (file under robots/, joints to lock: mimic joints and grippers).
FIXED_BASE = {
    "ur_description/urdf/ur3_robot.urdf": (),
    "ur_description/urdf/ur3_joint_limited_robot.urdf": (),
    "ur_description/urdf/ur3_gripper.urdf": (),
    "ur_description/urdf/ur5_robot.urdf": (),
    "ur_description/urdf/ur5_joint_limited_robot.urdf": (),
    "ur_description/urdf/ur5_gripper.urdf": (),
    "ur_description/urdf/ur10_robot.urdf": (),
    "ur_description/urdf/ur10_joint_limited_robot.urdf": (),
    "panda_description/urdf/panda.urdf": PANDA_FINGERS,
    "panda_description/urdf/panda_collision.urdf": PANDA_FINGERS,
    "kinova_description/robots/kinova.urdf": (),
    "xarm_description/urdf/xarm7.urdf": (),
    "z1_description/urdf/z1.urdf": (),
    "so_arm_description/urdf/so100.urdf": (),
    "so_arm_description/urdf/so101.urdf": (),
    "double_pendulum_description/urdf/double_pendulum.urdf": (),
    "double_pendulum_description/urdf/double_pendulum_continuous.urdf": (),
    "double_pendulum_description/urdf/double_pendulum_simple.urdf": (),
    "finger_edu_description/robots/finger_edu.urdf": (),
    "asr_twodof_description/urdf/TwoDofs.urdf": (),
    "talos_data/robots/talos_left_arm.urdf": (),
    "baxter_description/urdf/baxter.urdf": ("l_gripper_r_finger_joint", "r_gripper_r_finger_joint"),
    # their finger links break A + B >= C by 20 %: loaded as written, with a warning (test_hostile_urdf.py)
    "allegro_hand_description/urdf/allegro_left_hand.urdf": (),
    "allegro_hand_description/urdf/allegro_right_hand.urdf": (),
}

#: Fixed-base files fjdsc refuses, with the fault the message must name.
REFUSED = {
    "ur_description/urdf/ur3.urdf": "has no <link>",  # an empty <robot> left by xacro
}

#: Folders whose robots have a floating base (legged, humanoid, flying, mobile): not arms of this package.
FLOATING_BASE = {
    "a1_description": "quadruped", "alex_description": "humanoid upper body on a moving base",
    "alexander_description": "biped", "anymal_b_simple_description": "quadruped",
    "anymal_c_simple_description": "quadruped", "b1_description": "quadruped", "bolt_description": "biped",
    "borinot_description": "flying arm", "centauro_description": "legged", "g1_description": "humanoid",
    "go1_description": "quadruped", "go2_description": "quadruped", "hector_description": "quadrotor",
    "hextilt_description": "flying arm", "human_description": "humanoid", "hyq_description": "quadruped",
    "icub_description": "humanoid", "iris_description": "quadrotor", "laikago_description": "quadruped",
    "pr2_description": "mobile base", "quadruped_description": "quadruped", "romeo_description": "humanoid",
    "simple_humanoid_description": "humanoid", "solo_description": "quadruped", "talos_data": "humanoid",
    "tiago_description": "mobile base", "tiago_pro_description": "mobile base",
}


def _all_urdfs() -> list[str]:
    return sorted(str(p.relative_to(ROBOTS)) for p in ROBOTS.glob("*/*/*.urdf"))


def _load(relative: str, locked=()):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FjdscWarning)  # joints without limits: tested elsewhere
        return load_robot(RobotSpec(urdf=str(ROBOTS / relative), locked_joints=tuple(locked)))


def _states(arm, count: int, rng: np.random.Generator):
    lower = np.array([-np.pi if k == "revolute" else -1.0 for k in arm.joint_kinds()])
    return [(rng.uniform(lower, -lower), rng.standard_normal(arm.n), rng.standard_normal(arm.n)) for _ in range(count)]


def independent_rank(arm, rng: np.random.Generator) -> int:
    """Rank of θ ↦ rnea(q, q̇, q̈; θ) over random states, by perturbing each body's parameters (no regressor)."""
    model = arm.model.copy()
    data = model.createData()
    states = _states(arm, max(30, 6 * arm.n), rng)
    # A physical reference point (unit mass), so that FromDynamicParameters never divides by a zero mass.
    reference = np.array([1.0, 0.1, 0.1, 0.1, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0])
    for body in range(1, model.njoints):
        model.inertias[body] = pin.Inertia.FromDynamicParameters(reference)

    def torques() -> np.ndarray:
        return np.concatenate([pin.rnea(model, data, q, dq, ddq) for q, dq, ddq in states])

    tau0 = torques()
    columns = []
    for body in range(1, model.njoints):
        for k in range(10):
            perturbed = reference.copy()
            perturbed[k] += 1.0
            model.inertias[body] = pin.Inertia.FromDynamicParameters(perturbed)
            columns.append(torques() - tau0)  # rnea is linear in θ: exactly column k of body
        model.inertias[body] = pin.Inertia.FromDynamicParameters(reference)
    M = np.array(columns).T
    norms = np.linalg.norm(M, axis=0)
    active = norms > 1e-9 * norms.max()
    singular = np.linalg.svd(M[:, active] / norms[active], compute_uv=False)
    return int(np.sum(singular > RANK_RTOL * singular[0]))  # the same definition of 'zero', another method


def test_every_file_is_classified():
    """Each URDF of example-robot-data is a fixed-base arm, refused with a reason, or floating-base."""
    unclassified = [f for f in _all_urdfs()
                    if f not in FIXED_BASE and f not in REFUSED and f.split("/")[0] not in FLOATING_BASE]
    assert not unclassified
    missing = [f for f in (*FIXED_BASE, *REFUSED) if not (ROBOTS / f).is_file()]
    assert not missing


@pytest.mark.parametrize("relative", sorted(FIXED_BASE))
def test_base_count_equals_independent_rank_and_beta_reproduces_rnea(relative):
    """The base-parameter count equals the rank of rnea's map from θ, and Y_b β equals rnea at random states."""
    arm = _load(relative, FIXED_BASE[relative])
    base = compute_base_parameters(arm)
    rng = np.random.default_rng(7)
    assert base.count == independent_rank(arm, rng)
    for q, dq, ddq in _states(arm, 5, rng):
        Y = arm.regressor(q, dq, dq, ddq)
        tau = arm.inverse_dynamics(q, dq, ddq)
        np.testing.assert_allclose(base.base_regressor(Y) @ base.nominal, tau, rtol=1e-8,
                                   atol=1e-9 * max(1.0, float(np.abs(tau).max())))


@pytest.mark.parametrize("relative", sorted(REFUSED))
def test_refused_files_say_why(relative):
    """A fixed-base file fjdsc cannot use is refused in one line naming the fault."""
    with pytest.raises(RobotModelError) as info:
        _load(relative)
    assert REFUSED[relative] in str(info.value) and "\n" not in str(info.value)


SCARA = """<?xml version="1.0"?><robot name="scara"><link name="base"/>
<link name="a"><inertial><origin xyz="0.2 0.01 0.03"/><mass value="3"/>
<inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.05" iyz="0" izz="0.05"/></inertial></link>
<link name="b"><inertial><origin xyz="0.15 0 -0.02"/><mass value="2"/>
<inertia ixx="0.008" ixy="0" ixz="0.001" iyy="0.03" iyz="0" izz="0.03"/></inertial></link>
<link name="c"><inertial><origin xyz="0 0.02 -0.1"/><mass value="0.7"/>
<inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.0005"/></inertial></link>
<link name="d"><inertial><origin xyz="0.01 0 0"/><mass value="0.2"/>
<inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0003"/></inertial></link>
<joint name="shoulder" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
<limit lower="-0.1" upper="0.1" effort="50" velocity="3"/></joint>
<joint name="elbow" type="continuous"><parent link="a"/><child link="b"/><origin xyz="0.4 0 0"/>
<axis xyz="0 0 1"/></joint>
<joint name="quill" type="prismatic"><parent link="b"/><child link="c"/><origin xyz="0.3 0 0"/>
<axis xyz="0 0 -1"/><limit lower="0" upper="0.02" effort="100" velocity="0.5"/></joint>
<joint name="tilt" type="revolute"><parent link="c"/><child link="d"/><origin xyz="0 0 -0.2"/>
<axis xyz="0 1 0"/><limit lower="-0.2" upper="0.2" effort="5" velocity="3"/></joint></robot>"""


@pytest.mark.parametrize("gravity", [(0.0, 0.0, -9.81), (0.0, -9.81, 0.0), (0.0, 0.0, 0.0)])
def test_mixed_revolute_prismatic_arm_base_count_is_its_rank(tmp_path, gravity):
    """An arm with narrow limits, a continuous and a prismatic joint: count = independent rank, Y_b β = rnea."""
    path = tmp_path / "scara.urdf"
    path.write_text(SCARA)
    arm = load_robot(RobotSpec(urdf=str(path), gravity=gravity))
    assert arm.joint_kinds() == ("revolute", "revolute", "prismatic", "revolute")
    base = compute_base_parameters(arm)
    rng = np.random.default_rng(11)
    assert base.count == independent_rank(arm, rng)
    for q, dq, ddq in _states(arm, 5, rng):
        np.testing.assert_allclose(base.base_regressor(arm.regressor(q, dq, dq, ddq)) @ base.nominal,
                                   arm.inverse_dynamics(q, dq, ddq), rtol=1e-8, atol=1e-10)


def test_kinova_extra_directions_are_rounding_of_pi(tmp_path):
    """kinova writes π as 3.14159265359: at machine precision its rank is 38, two directions of ~1e-9 relative
    size; with π exact they vanish and the rank is 36, the count fjdsc gives (its tolerance, 1e-8, sees the
    arm its authors meant)."""
    relative = "kinova_description/robots/kinova.urdf"
    text = (ROBOTS / relative).read_text()
    exact = text.replace("3.14159265359", repr(np.pi)).replace("1.57079632679", repr(np.pi / 2))
    assert exact != text
    path = tmp_path / "kinova_exact.urdf"
    path.write_text(exact)
    rounded, fixed = _load(relative), load_robot(RobotSpec(urdf=str(path)))
    assert compute_base_parameters(rounded).count == compute_base_parameters(fixed).count == 36

    def machine_rank(arm) -> int:
        rng = np.random.default_rng(5)
        W = np.vstack([arm.regressor(q, dq, dq, ddq) for q, dq, ddq in _states(arm, 40, rng)])
        return int(np.linalg.matrix_rank(W))  # numpy's default: round-off tolerance

    assert machine_rank(fixed) == 36
    assert machine_rank(rounded) == 38
