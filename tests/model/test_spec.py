"""RobotSpec: a robot name, a URDF path, locked joints and gravity, each refused in one line when wrong."""

from __future__ import annotations

import pytest

from fjdsc.errors import RobotModelError
from fjdsc.model.rigid import RobotSpec


@pytest.mark.parametrize("name, match", [
    (["ur5", "panda"], "robot name must be a short string"),
    ({"a": 1}, "robot name must be a short string"),
    (5, "robot name must be a short string"),
    ("x" * 300, "is not a robot name: expected up to 64"),
    ("", "is not a robot name"),
    ("robots/ur5", "has a path separator"),
    ("..\\ur5", "has a path separator"),
    ("ur 5", "is not a robot name"),
    ("ur5\n", "is not a robot name"),
    ("ur5\0", "is not a robot name"),
])
def test_bad_robot_name(name, match):
    """A name that is not a short string of name characters is refused in one line, with key 'name'."""
    with pytest.raises(RobotModelError, match=match) as info:
        RobotSpec(name=name)
    assert "\n" not in str(info.value) and len(str(info.value)) < 200
    assert info.value.key == "name"


@pytest.mark.parametrize("kwargs, key", [
    (dict(urdf=["a.urdf"]), "urdf"),
    (dict(urdf=""), "urdf"),
    (dict(urdf="a\0.urdf"), "urdf"),
    (dict(name="ur5", gravity=(0, 0)), "gravity"),
    (dict(name="ur5", gravity="0 0 -9.81"), "gravity"),
    (dict(name="ur5", gravity=(0, 0, float("nan"))), "gravity"),
    (dict(name="ur5", gravity=(0, "down", 0)), "gravity"),
    (dict(name="ur5", gravity=(0, 0, 10**400)), "gravity"),
    (dict(name="ur5", locked_joints="gripper"), "locked_joints"),
    (dict(name="ur5", locked_joints=("a", 3)), "locked_joints"),
    (dict(name="ur5", locked_joints=("a",), locked_positions=(0.0, 1.0)), "locked_positions"),
    (dict(name="ur5", locked_joints=("a",), locked_positions=(float("inf"),)), "locked_positions"),
])
def test_bad_spec_fields(kwargs, key):
    """A urdf, gravity, locked joint or locked position of the wrong kind is refused with its key."""
    with pytest.raises(RobotModelError) as info:
        RobotSpec(**kwargs)
    assert info.value.key == key and "\n" not in str(info.value)


def test_neither_or_both():
    """A spec needs exactly one of urdf and name."""
    for kwargs in ({}, {"urdf": "a.urdf", "name": "ur5"}):
        with pytest.raises(RobotModelError, match="exactly one of"):
            RobotSpec(**kwargs)


def test_fields_are_normalised():
    """Lists become tuples of floats and strings, so specs compare and hash."""
    spec = RobotSpec(name="ur5", locked_joints=["a"], locked_positions=[1], gravity=[0, 0, -9.81])
    assert spec == RobotSpec(name="ur5", locked_joints=("a",), locked_positions=(1.0,), gravity=(0.0, 0.0, -9.81))
    assert hash(spec)


@pytest.mark.parametrize("gravity", [["a", "b", "c"], ["nan", "0", "0"], ["0", "0", "inf"], ["1", "2"]])
def test_from_argument_bad_gravity_names_the_option(gravity):
    """`--gravity a b c` or `nan` is refused naming --gravity, not with a traceback."""
    with pytest.raises(RobotModelError, match="^--gravity: expected three finite numbers") as info:
        RobotSpec.from_argument("ur5", None, gravity)
    assert info.value.key == "--gravity"


def test_from_argument_tells_paths_from_names(tmp_path):
    """A *.urdf, a path with a separator or an existing file is a URDF; anything else a name."""
    existing = tmp_path / "arm.xml"
    existing.write_text("<robot/>")
    assert RobotSpec.from_argument(str(existing)).urdf == str(existing)
    assert RobotSpec.from_argument("x.urdf").urdf == "x.urdf"
    assert RobotSpec.from_argument("some/dir/arm").urdf == "some/dir/arm"
    assert RobotSpec.from_argument("ur5", ["g"], ["0", "0", "-9.8"]) == RobotSpec(
        name="ur5", locked_joints=("g",), gravity=(0.0, 0.0, -9.8))


def test_from_argument_overlong_target_is_one_line():
    """A 5000-character target (too long for a file name) is refused as a robot name, not with an OSError."""
    with pytest.raises(RobotModelError, match="is not a robot name"):
        RobotSpec.from_argument("x" * 5000)
