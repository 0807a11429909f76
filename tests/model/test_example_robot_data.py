"""Every URDF that example-robot-data ships, in its fixed-base reading: it loads, its base-parameter count is
an independent rank, and a short closed-loop run finishes without diverging.

The list is generated from the installed package (every ``robots/*/*/*.urdf``), not written by hand. The
fixed-base reading is the one a user would write: the base stays where the URDF puts it (no root joint:
Pinocchio loads a fixed base), mimic joints are locked, and a robot with more than :data:`MAX_FREE`
joints keeps one chain free, the last :data:`MAX_FREE` joints of its longest chain (tiago's arm, one leg,
one finger), the other limbs locked. Files that cannot be read that way are expected to fail by a
criterion, not by name: Pinocchio itself cannot load them, or they have no movable joint.
"""

from __future__ import annotations

import importlib.metadata
import math
import os
import subprocess
import sys
import warnings
from functools import cache
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from lxml import etree

from fjdsc.config import parse_experiment
from fjdsc.errors import FjdscWarning, RobotModelError
from fjdsc.experiment.build import build, run
from fjdsc.model.base_parameters import RANK_RTOL, compute_base_parameters
from fjdsc.model.rigid import RobotSpec, load_robot, native_output_silenced

ROBOTS = Path(str(importlib.metadata.distribution("example-robot-data").locate_file(
    "cmeel.prefix/share/example-robot-data/robots")))
FILES = sorted(str(p.relative_to(ROBOTS)) for p in ROBOTS.glob("*/*/*.urdf"))

#: Most joints left free: a handful, so that the whole list runs in about a minute (a run's cost, most of it
#: the building of its CVODES integrator, grows with the joints: 0.6 s of CPU at 4, 1.7 s at 7).
MAX_FREE = 4

MOVABLE = ("revolute", "continuous", "prismatic")


def test_the_list_is_the_whole_package():
    """The files come from the installed package: all of them (69 in example-robot-data 6.0.0), none named here."""
    assert len(FILES) >= 60
    assert FILES == sorted(str(p.relative_to(ROBOTS)) for p in ROBOTS.rglob("*.urdf")
                           if p.parent.parent.parent == ROBOTS)


@cache
def fixed_base_reading(relative: str) -> tuple[str, ...]:
    """The joints a user would lock: mimic joints, and all but the last MAX_FREE joints of the longest chain."""
    root = etree.parse(str(ROBOTS / relative), etree.XMLParser(resolve_entities=False, no_network=True)).getroot()
    joints = [j for j in root.findall("joint") if j.get("type") in MOVABLE]
    mimic = {j.get("name") for j in joints if j.find("mimic") is not None}
    free = [j.get("name") for j in joints if j.get("name") not in mimic]
    if len(free) > MAX_FREE:
        parent_joint = {j.find("child").get("link"): j for j in root.findall("joint")}

        def chain(link: str) -> list[str]:  # the free joints from the root to a link, root first
            names = []
            while link in parent_joint:
                joint = parent_joint[link]
                if joint.get("name") in free:
                    names.append(joint.get("name"))
                link = joint.find("parent").get("link")
            return names[::-1]

        leaves = sorted(link.get("name") for link in root.findall("link"))
        longest = max((chain(leaf) for leaf in leaves), key=len)  # the first of the longest, in name order
        free = longest[-MAX_FREE:]
    return tuple(j.get("name") for j in joints if j.get("name") not in free)


def pinocchio_loads(relative: str) -> bool:
    """Whether Pinocchio's own URDF parser builds a model of the file."""
    try:
        with native_output_silenced():
            pin.buildModelFromUrdf(str(ROBOTS / relative))
    except Exception:  # Pinocchio's parser errors come as several Python types
        return False
    return True


def has_movable_joint(relative: str) -> bool:
    root = etree.parse(str(ROBOTS / relative)).getroot()
    return any(j.get("type") in MOVABLE for j in root.findall("joint"))


def expected_failure(relative: str) -> str | None:
    """Why a file has no fixed-base reading, by criterion: None when it has one."""
    if not pinocchio_loads(relative):
        return "Pinocchio cannot load it"
    if not has_movable_joint(relative):
        return "no movable joint"
    return None


@cache
def load(relative: str):
    """The arm (loaded once per file for the tests below) and the inertia warnings its load gave.

    As a user would, a joint the error names as moving no inertia (romeo's ``LHand``, whose fingers
    are locked mimic joints) is locked too, and the arm loaded again.
    """
    locked = fixed_base_reading(relative)
    for _ in range(MAX_FREE):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", FjdscWarning)
            try:
                arm = load_robot(RobotSpec(urdf=str(ROBOTS / relative), locked_joints=locked))
            except RobotModelError as e:
                if "moves no mass or inertia" not in str(e):
                    raise
                locked += (e.joint,)
                continue
        return arm, tuple(str(w.message) for w in caught if "inertia" in str(w.message))
    raise AssertionError(f"{relative}: no joint of its longest chain moves inertia")


def numpy_rank(arm, rng: np.random.Generator) -> int:
    """Rank of Pinocchio's regressor stacked at random states, by numpy's SVD on unit columns."""
    model, data = arm.model, arm.model.createData()
    prismatic = np.array([k == "prismatic" for k in arm.joint_kinds()])
    rows = []
    for _ in range(max(60, 12 * arm.n)):
        q = np.where(prismatic, rng.uniform(-1.0, 1.0, arm.n), rng.uniform(-np.pi, np.pi, arm.n))
        v, a = rng.standard_normal(arm.n), rng.standard_normal(arm.n)
        rows.append(np.array(pin.computeJointTorqueRegressor(model, data, q, v, a)).reshape(arm.n, -1).copy())
    W = np.vstack(rows)
    norms = np.linalg.norm(W, axis=0)
    W = W[:, norms > 1e-10 * norms.max()] / norms[norms > 1e-10 * norms.max()]
    singular = np.linalg.svd(W, compute_uv=False)
    return int(np.sum(singular > RANK_RTOL * singular[0]))


READABLE = [f for f in FILES if expected_failure(f) is None]
UNREADABLE = [f for f in FILES if f not in READABLE]


@pytest.mark.parametrize("relative", UNREADABLE)
def test_a_file_without_a_fixed_base_reading_is_one_clear_error(relative):
    """A file Pinocchio cannot load, or with no movable joint, is a one-line RobotModelError naming the file."""
    with pytest.raises(RobotModelError) as info:
        load_robot(RobotSpec(urdf=str(ROBOTS / relative)))
    message = str(info.value)
    assert message.startswith(f"{ROBOTS / relative}: ") and "\n" not in message
    if expected_failure(relative) == "no movable joint":
        assert "no actuated joint" in message
    else:  # ur3.urdf: an empty <robot> that xacro left, without a name
        assert "expected" in message


@pytest.mark.parametrize("relative", READABLE)
def test_loads_with_its_base_parameter_count_equal_to_an_independent_rank(relative):
    """The fixed-base reading loads, and its base-parameter count is the numpy SVD rank of the stacked regressor."""
    arm, _ = load(relative)
    assert 1 <= arm.n <= MAX_FREE
    assert compute_base_parameters(arm).count == numpy_rank(arm, np.random.default_rng(3))


def experiment(relative: str) -> dict:
    """A short run of the fixed-base reading: K and J from the arm's own D(q), 0.05 rad about q = 0."""
    arm, _ = load(relative)
    D = np.diag(arm.inertia(np.zeros(arm.n)))
    J = np.maximum(D, 1e-3 * D.max())  # [kg.m^2]: the motor reflected as heavy as the link it drives
    return {
        "name": "erd_" + Path(relative).stem.replace(".", "_").replace("-", "_"),
        "robot": {"urdf": str(ROBOTS / relative), "locked_joints": list(arm.spec.locked_joints),
                  "gravity": [0.0, 0.0, -9.81]},
        "joints": {"stiffness": (1e4 * J).tolist(), "motor_inertia": J.tolist()},  # sqrt(K/J) = 100 rad/s
        "reference": {"amplitude": 0.05, "frequency": 0.5, "phase": -math.pi / 2, "offset": 0.0},
        "controller": {"type": "adaptive_dsc", "gains": {"suggest": {"bandwidth": 10.0}}},
        "simulation": {"duration": 0.03, "mode": "continuous", "output_rate": 1000.0, "max_wall_time": 600.0},
    }


def dynamics(relative: str) -> tuple:
    """What a run of the reading depends on: joint types, placements and inertial parameters (not limits)."""
    arm, _ = load(relative)
    placements = np.concatenate([p.homogeneous.ravel() for p in arm.model.jointPlacements[1:]])
    return (tuple(j.shortname() for j in arm.model.joints[1:]), tuple(np.round(placements, 12)),
            tuple(np.round(arm.standard_parameters(), 12)))


#: Outcome of the run of each distinct dynamics: files that share it (ur5_robot and ur5_joint_limited_robot,
#: panda and panda_collision, ...) share one run, the costly part of this file (about 0.7 s of CPU each).
_RUNS: dict[tuple, tuple[bool, float, float]] = {}


@pytest.mark.parametrize("relative", READABLE)
def test_a_short_closed_loop_run_finishes(relative):
    """A 0.03 s continuous run of the adaptive DSC on the fixed-base reading reaches its end without diverging."""
    key = dynamics(relative)
    if key not in _RUNS:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", FjdscWarning)  # references outside URDF limits, the gain procedure's notes
            result, metrics = run(build(parse_experiment(experiment(relative))), diagnostics=False)
        finite = bool(np.all(np.isfinite(result.q)))
        _RUNS[key] = (bool(metrics.diverged), float(result.t[-1]),
                      float(np.max(np.abs(result.q))) if finite else np.inf)
    diverged, end, largest = _RUNS[key]
    assert not diverged
    assert end == pytest.approx(0.03, abs=1e-9)
    assert largest < 1.0  # [rad or m]: the arm stayed near its 0.05 rad reference


TIAGO = "tiago_description/robots/tiago_no_hand.urdf"
TIAGO_LOCKED = ["torso_lift_joint", "head_1_joint", "head_2_joint", "wheel_left_joint", "wheel_right_joint"]


def test_tiago_no_hand_with_its_arm_free_loads_and_runs():
    """tiago_no_hand, arm free (torso, head, wheels locked, as a user writes it): no word about its antenna's
    inertia (a link of the base), its base-parameter count is the independent rank, and a short run finishes."""
    data = experiment(TIAGO)
    data["robot"]["locked_joints"] = TIAGO_LOCKED
    data["joints"] = {"stiffness": 1e4, "motor_inertia": 1.0}  # [N.m/rad], [kg.m^2]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", FjdscWarning)
        setup = build(parse_experiment(data))
    assert setup.rigid.joint_names == tuple(f"arm_{i}_joint" for i in range(1, 8))
    assert not [w for w in caught if "inertia" in str(w.message) or "mass" in str(w.message)]
    assert setup.base.count == numpy_rank(setup.rigid, np.random.default_rng(5))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FjdscWarning)
        result, metrics = run(setup, diagnostics=False)
    assert not metrics.diverged and result.t[-1] == pytest.approx(0.03, abs=1e-9)


def test_cli_params_of_tiago_no_hand(tmp_path):
    """`fjdsc params tiago_no_hand.urdf --lock ...` prints the arm's base parameters, exit 0, no warning."""
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[2]))
    proc = subprocess.run([sys.executable, "-m", "fjdsc.cli.main", "params", str(ROBOTS / TIAGO),
                           "--lock", *TIAGO_LOCKED], capture_output=True, text=True, env=env, timeout=300, cwd=tmp_path)
    assert proc.returncode == 0 and proc.stderr == "", proc.stderr
    assert "7 joints (arm_1_joint" in proc.stdout and "base parameters" in proc.stdout
