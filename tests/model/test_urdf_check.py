"""URDF checks: each bad file is reported by name in one clear error."""

from __future__ import annotations

import pytest

from fjdsc.errors import FjdscWarning, RobotModelError
from fjdsc.model.rigid import RobotSpec, load_robot
from fjdsc.model.urdf_check import check_urdf

LINK = ('<link name="{name}"><inertial><mass value="1"/>'
        '<inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>{extra}</link>')


def _joint(name, jtype, parent, child, extra=""):
    limit = '<limit lower="-1" upper="1" effort="10" velocity="1"/>' if jtype in ("revolute", "prismatic") else ""
    return (f'<joint name="{name}" type="{jtype}"><parent link="{parent}"/><child link="{child}"/>'
            f'<axis xyz="0 0 1"/>{limit}{extra}</joint>')


def _write(tmp_path, body, name="arm.urdf"):
    path = tmp_path / name
    path.write_text(f'<?xml version="1.0"?><robot name="arm">{body}</robot>')
    return path


def _arm(joint_type="revolute", link_extra=""):
    return (LINK.format(name="base", extra="") + LINK.format(name="l1", extra=link_extra)
            + _joint("j1", joint_type, "base", "l1"))


def test_valid_urdf_passes(tmp_path):
    """A one-joint revolute arm passes and lists its actuated joint."""
    checked = check_urdf(_write(tmp_path, _arm()))
    assert checked.actuated_joints == ("j1",)


def test_missing_file(tmp_path):
    """A URDF path that does not exist is named in the error."""
    with pytest.raises(RobotModelError, match="not found.*nope.urdf"):
        check_urdf(tmp_path / "nope.urdf")


def test_malformed_xml(tmp_path):
    """Broken XML is reported as malformed, with the file."""
    path = tmp_path / "bad.urdf"
    path.write_text("<robot name='x'><link name='a'></robot>")
    with pytest.raises(RobotModelError, match="bad.urdf: malformed XML"):
        check_urdf(path)


def test_wrong_root_element(tmp_path):
    """An XML file that is not a <robot> is rejected."""
    path = tmp_path / "x.urdf"
    path.write_text("<sdf/>")
    with pytest.raises(RobotModelError, match="expected <robot>"):
        check_urdf(path)


@pytest.mark.parametrize("filename", ["package://ghost/meshes/l1.stl", "file:///usr/Romeo/meshes/l1.dae",
                                      "meshes/nope.dae"])
def test_missing_mesh_is_left_out_with_a_warning(tmp_path, filename):
    """A mesh on no search path (romeo's absolute paths) is named in one warning and left out; the arm loads."""
    visual = f'<visual><geometry><mesh filename="{filename}"/></geometry></visual>'
    path = _write(tmp_path, _arm(link_extra=visual + visual.replace("visual", "collision")))
    with pytest.warns(FjdscWarning,
                      match=f"link 'l1' visual mesh '{filename}' not found and 1 more .*left out") as said:
        arm = load_robot(RobotSpec(urdf=str(path)))
    assert len(said) == 1 and filename not in arm.urdf.xml
    assert arm.joint_names == ("j1",) and len(arm.visual_model().geometryObjects) == 0


def test_relative_mesh_found(tmp_path):
    """A relative mesh path is resolved against the URDF's folder."""
    (tmp_path / "l1.stl").write_text("solid x\nendsolid x\n")
    visual = '<visual><geometry><mesh filename="l1.stl"/></geometry></visual>'
    assert check_urdf(_write(tmp_path, _arm(link_extra=visual))).actuated_joints == ("j1",)


@pytest.mark.parametrize("jtype", ["floating", "planar"])
def test_floating_or_planar_joint_rejected(tmp_path, jtype):
    """A floating base or planar joint is rejected by joint name: fjdsc controls fixed-base arms."""
    with pytest.raises(RobotModelError, match=f"joint 'j1' is {jtype}"):
        check_urdf(_write(tmp_path, _arm(jtype)))


def test_no_actuated_joint(tmp_path):
    """A URDF whose joints are all fixed has nothing to control."""
    with pytest.raises(RobotModelError, match="no actuated joint"):
        check_urdf(_write(tmp_path, _arm("fixed")))


def test_unknown_joint_type(tmp_path):
    """A joint type outside URDF's set is reported with the joint's name and the supported types."""
    with pytest.raises(RobotModelError, match="joint 'j1' has type 'spherical', expected one of revolute"):
        check_urdf(_write(tmp_path, _arm("spherical")))


def test_mimic_joint_must_be_locked(tmp_path):
    """A mimic joint is rejected unless it is locked."""
    body = (LINK.format(name="base", extra="") + LINK.format(name="l1", extra="") + LINK.format(name="l2", extra="")
            + _joint("j1", "revolute", "base", "l1") + _joint("j2", "revolute", "l1", "l2", '<mimic joint="j1"/>'))
    path = _write(tmp_path, body)
    with pytest.raises(RobotModelError, match="lock it .*: 'j2' mimics 'j1'$"):
        check_urdf(path)
    assert load_robot(RobotSpec(urdf=str(path), locked_joints=("j2",))).joint_names == ("j1",)


def test_continuous_joint_becomes_one_angle(tmp_path):
    """A continuous joint is modelled as an unbounded revolute joint with one coordinate."""
    arm = load_robot(RobotSpec(urdf=str(_write(tmp_path, _arm("continuous")))))
    assert arm.model.nq == arm.model.nv == 1


def test_unknown_locked_joint(tmp_path):
    """Locking a joint that does not exist names it and lists the movable ones."""
    with pytest.raises(RobotModelError,
                       match="locked joint.* 'gripper' not movable joints of .*arm.urdf; movable joints: 'j1'"):
        load_robot(RobotSpec(urdf=str(_write(tmp_path, _arm())), locked_joints=("gripper",)))


def test_unknown_robot_name():
    """An unknown robot name lists the arms that exist."""
    with pytest.raises(RobotModelError, match="unknown robot 'wall-e'.*panda.*ur5"):
        load_robot(RobotSpec(name="wall-e"))


def test_joint_named_like_a_link_can_be_locked(tmp_path):
    """A joint that shares its name with a link (so100's 'gripper') is locked; the link is renamed."""
    body = (LINK.format(name="base", extra="") + LINK.format(name="l1", extra="") + LINK.format(name="grip", extra="")
            + _joint("j1", "revolute", "base", "l1") + _joint("grip", "revolute", "l1", "grip"))
    path = _write(tmp_path, body)
    assert 'name="grip_link"' in check_urdf(path).xml
    assert load_robot(RobotSpec(urdf=str(path), locked_joints=("grip",))).joint_names == ("j1",)


def test_missing_bundled_folder_is_a_fjdsc_error(tmp_path):
    """A broken install without the bundled urdf/ or configs/ folder raises fjdsc's own errors, naming the folder."""
    from fjdsc import _resources as resources
    from fjdsc.errors import ConfigError

    broken = tmp_path / "fjdsc"
    with pytest.raises(RobotModelError, match="bundled 'urdf/' folder is missing"):
        resources.urdf_dir(broken)
    with pytest.raises(ConfigError, match="bundled 'configs/' folder is missing"):
        resources.configs_dir(broken)
    assert resources.bundled_urdf("two_link_fj", broken) is None
    assert resources.bundled_urdf("two_link_fj") is not None


def test_package_mesh_found_in_a_workspace_above_the_urdf(tmp_path):
    """package://NAME/... resolves to a folder NAME anywhere above the URDF (a ROS workspace), for the viewer too."""
    package = tmp_path / "ws" / "src" / "my_arm_description"
    (package / "meshes" / "deep").mkdir(parents=True)
    (package / "meshes" / "deep" / "l1.stl").write_text("solid x\nendsolid x\n")
    folder = package / "urdf" / "robots" / "v2"
    folder.mkdir(parents=True)
    visual = '<visual><geometry><mesh filename="package://my_arm_description/meshes/deep/l1.stl"/></geometry></visual>'
    path = _write(folder, _arm(link_extra=visual))
    spec = RobotSpec(urdf=str(path))
    assert check_urdf(path, spec.package_dirs()).actuated_joints == ("j1",)
    assert package.parent in spec.package_dirs()


def test_balance_inertia_is_a_robot_key():
    """``robot.balance_inertia: true`` reaches the robot spec; a value that is not true/false is named by its key."""
    import yaml

    from fjdsc._resources import configs_dir
    from fjdsc.config import parse_experiment
    from fjdsc.errors import ConfigError

    data = yaml.safe_load((configs_dir() / "paper" / "baseline.yaml").read_text())
    data["robot"]["urdf"] = str(configs_dir().parent / "urdf" / "two_link_fj.urdf")
    assert parse_experiment(data).robot.balance_inertia is False
    data["robot"]["balance_inertia"] = True
    assert parse_experiment(data).robot.balance_inertia is True
    data["robot"]["balance_inertia"] = "yes"
    with pytest.raises(ConfigError, match="robot.balance_inertia"):
        parse_experiment(data)


@pytest.mark.parametrize("text, half", [("0.00123", 5e-6), ("1.5e-3", 5e-5), ("12", 0.5), ("978.26e-6", 5e-9),
                                        ("-0.0100", 5e-5), ("0", 0.0), ("0.0", 0.0), (".5E+2", 5.0)])
def test_half_unit_of_the_last_written_digit(text, half):
    """The rounding a number carries is half a unit in its last written digit; a written zero is exact."""
    from fjdsc.model.urdf_values import _half_unit

    assert _half_unit(text) == pytest.approx(half, rel=1e-12, abs=0)
