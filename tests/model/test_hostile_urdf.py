"""Hostile URDFs: each is refused with one RobotModelError line naming the file, link or joint at fault;
an inertia that breaks A + B >= C beyond rounding is kept with one warning (or balanced on request).

Every case is a small change to one valid two-link arm (checked to load first), so that a
case fails only for the fault it carries. A few go through the command line too: exit 2,
one line on stderr, no traceback.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

from fjdsc.errors import FjdscWarning, RobotModelError
from fjdsc.model.rigid import RobotSpec, load_robot

INERTIA = '<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>'
INERTIAL = f'<inertial><origin xyz="0.2 0 0" rpy="0 0 0"/><mass value="1"/>{INERTIA}</inertial>'
LIMIT = '<limit lower="-2" upper="2" effort="50" velocity="3"/>'


def _link(name: str, inertial: str = INERTIAL, extra: str = "") -> str:
    return f'<link name="{name}">{inertial}{extra}</link>'


def _joint(name: str, parent: str, child: str, jtype: str = "revolute", axis: str = '<axis xyz="0 0 1"/>',
           limit: str = LIMIT, origin: str = '<origin xyz="0.3 0 0" rpy="0 0 0"/>', extra: str = "") -> str:
    return (f'<joint name="{name}" type="{jtype}">{origin}<parent link="{parent}"/><child link="{child}"/>'
            f'{axis}{limit}{extra}</joint>')


def _robot(*parts: str) -> str:
    return '<?xml version="1.0"?><robot name="arm">' + "".join(parts) + "</robot>"


def _arm(l1: str = INERTIAL, l2: str = INERTIAL, j1: dict | None = None, j2: dict | None = None,
         more: str = "") -> str:
    """The valid arm base -j1- l1 -j2- l2, with the given parts changed."""
    return _robot(_link("base", ""), _link("l1", l1), _link("l2", l2),
                  _joint("j1", "base", "l1", **(j1 or {})), _joint("j2", "l1", "l2", **(j2 or {})), more)


def _inertial(mass="1", inertia=INERTIA, origin='<origin xyz="0.2 0 0" rpy="0 0 0"/>') -> str:
    mass_el = "" if mass is None else f'<mass value="{mass}"/>'
    return f"<inertial>{origin}{mass_el}{inertia}</inertial>"


def _inertia(ixx="0.01", iyy="0.01", izz="0.01", ixy="0", ixz="0", iyz="0") -> str:
    return f'<inertia ixx="{ixx}" ixy="{ixy}" ixz="{ixz}" iyy="{iyy}" iyz="{iyz}" izz="{izz}"/>'


_MESH = '<visual><geometry><mesh filename="{}"/></geometry></visual>'
_MIMIC = '<mimic joint="j1" multiplier="{}" offset="0"/>'
_AXIS = '<axis xyz="{}"/>'


def _limit(lower="-2", upper="2", effort="50", velocity="3") -> str:
    return f'<limit lower="{lower}" upper="{upper}" effort="{effort}" velocity="{velocity}"/>'


def _origin(xyz="0.3 0 0", rpy="0 0 0") -> str:
    return f'<origin xyz="{xyz}" rpy="{rpy}"/>'


def _deep(depth: int) -> str:
    return _arm(more="<a>" * depth + "</a>" * depth)


def _chain(count: int, jtype: str = "revolute") -> str:
    links = [_link("base", "")] + [_link(f"c{i}") for i in range(count)]
    joints = [_joint(f"q{i}", "base" if i == 0 else f"c{i - 1}", f"c{i}", jtype=jtype) for i in range(count)]
    return _robot(*links, *joints)


def _three_links_mimic() -> str:
    return _robot(_link("base", ""), _link("l1"), _link("l2"), _link("l3"), _joint("j1", "base", "l1"),
                  _joint("j2", "l1", "l2", extra=_MIMIC.format(1)), _joint("j3", "l2", "l3", extra=_MIMIC.format(1)))


# (case id, file content (str or bytes), regex the one-line message must match)
CASES = [
    # -- not a URDF at all
    ("empty", "", "is empty"),
    ("blank", "  \n\t\n", "is empty"),
    ("binary-garbage", bytes(np.random.default_rng(0).integers(0, 256, 4096, dtype=np.uint8)), "malformed XML"),
    ("nul-bytes", b"\0" * 64, "malformed XML"),
    ("latin1-in-utf8", _arm().replace('name="l2"', 'name="l\xe9"').replace('link="l2"', 'link="l\xe9"')
     .encode("latin-1"), "malformed XML"),
    ("invalid-utf8-in-comment", _arm().replace("<robot", "<!-- \udcff -->\n<robot").encode("utf-8", "surrogateescape"),
     "malformed XML"),
    ("unknown-encoding", _arm().replace('version="1.0"', 'version="1.0" encoding="klingon"').encode(), "malformed XML"),
    ("plain-text", "hello, robot", "malformed XML"),
    ("json", '{"robot": {"name": "arm"}}', "malformed XML"),
    ("yaml-config", "name: x\nrobot:\n  name: ur5\n", "malformed XML"),
    ("truncated", _arm()[:-40], "malformed XML"),
    ("unclosed-tag", "<robot name='x'><link name='a'></robot>", "malformed XML"),
    ("deep-nesting", _deep(100_000), "malformed XML"),
    ("entity-bomb", '<?xml version="1.0"?><!DOCTYPE r [<!ENTITY a "aaaaaaaaaa">'
     + "".join(f'<!ENTITY {c} "{("&" + p + ";") * 10}">' for p, c in zip("abcdefg", "bcdefgh"))
     + ']><robot name="&h;"><link name="&h;"/></robot>', "malformed XML"),
    ("external-entity", '<?xml version="1.0"?><!DOCTYPE r [<!ENTITY x SYSTEM "file:///etc/passwd">]>'
     '<robot name="a"><link name="&x;"/></robot>', "malformed XML"),
    ("root-sdf", "<sdf version='1.6'><model name='m'/></sdf>", "root element is <sdf>, expected <robot>"),
    ("root-namespaced", '<r:robot xmlns:r="urn:x" name="a"/>', "expected <robot>"),
    ("newline-in-names", _arm(l2=_inertial(mass="-1")).replace('"l2"', '"l&#10;2"'), r"link 'l\\n2': mass -1"),
    ("huge-name", _arm(j2={"axis": _AXIS.format("0 0 0")}).replace('"j2"', '"' + "j" * 10_000 + '"'),
     r"joint 'jjjj+\.\.\.: axis '0 0 0' is zero"),
    ("huge-number", _arm(l1=_inertial(mass="1e400")), "link 'l1': <mass value='1e400'>"),
    ("hex-number", _arm(l1=_inertial(mass="0x10")), "link 'l1': <mass value='0x10'>"),
    # -- the tree
    ("no-links", _robot(), "no <link>"),
    ("link-without-name", _robot('<link/>', _link("l1")), "a <link> has no name"),
    ("joint-without-name", _arm(more='<joint type="fixed"><parent link="l2"/><child link="base"/></joint>'),
     "a <joint> has no name"),
    ("duplicate-link", _arm(more=_link("l1")), "link 'l1' is defined twice"),
    ("duplicate-joint", _arm(more=_link("l3") + _joint("j2", "l2", "l3")), "joint 'j2' is defined twice"),
    ("missing-parent-element", _arm().replace('<parent link="l1"/>', ""), "joint 'j2' has no <parent"),
    ("missing-child-element", _arm().replace('<child link="l2"/>', ""), "joint 'j2' has no <child"),
    ("empty-parent-link", _arm().replace('<parent link="l1"/>', '<parent link=""/>'), "joint 'j2' has no <parent"),
    ("undefined-parent", _arm().replace('<parent link="l1"/>', '<parent link="ghost"/>'),
     "joint 'j2' parent link 'ghost' is not a <link>"),
    ("undefined-child", _arm().replace('<child link="l2"/>', '<child link="ghost"/>'),
     "joint 'j2' child link 'ghost' is not a <link>"),
    ("two-roots", _arm(more=_link("island")), r"2 separate trees \(roots 'base', 'island'\)"),
    ("cycle", _robot(_link("base", ""), _link("l1"), _link("l2"), _joint("j0", "base", "l1"),
                     _joint("j1", "l1", "l2"), _joint("j2", "l2", "l1")), "link 'l1' is the child of joints"),
    ("pure-cycle", _robot(_link("a"), _link("b"), _joint("j1", "a", "b"), _joint("j2", "b", "a")),
     "cycle through links 'a', 'b'"),
    ("self-loop", _arm(more=_link("l3") + _joint("j3", "l3", "l3")), "cycle through links 'l3'"),
    ("two-parents", _arm(more=_joint("j3", "base", "l2")), "link 'l2' is the child of joints 'j2' and 'j3'"),
    ("unknown-type", _arm(j2={"jtype": "spherical"}), "joint 'j2' has type 'spherical', expected one of"),
    ("no-type", _arm().replace('<joint name="j2" type="revolute">', '<joint name="j2">'),
     "joint 'j2' has type None"),
    ("floating", _arm(j1={"jtype": "floating"}), "joint 'j1' is floating: fjdsc controls fixed-base arms"),
    ("planar", _arm(j2={"jtype": "planar"}), "joint 'j2' is planar"),
    ("too-many-joints", _chain(150), "150 actuated joints, expected at most 100"),
    ("too-many-links", _robot(_link("base", ""), *[_link(f"x{i}") for i in range(5001)],
                              *[_joint(f"f{i}", "base", f"x{i}", jtype="fixed") for i in range(5001)]),
     "5002 links, expected at most 5000"),
    ("all-fixed", _arm(j1={"jtype": "fixed"}, j2={"jtype": "fixed"}), "no actuated joint"),
    ("mesh-without-filename", _arm(l1=INERTIAL + '<collision><geometry><mesh/></geometry></collision>'),
     "link 'l1' collision <mesh> has no filename"),
    # -- masses and inertias
    ("negative-mass", _arm(l2=_inertial(mass="-1")), "link 'l2': mass -1 kg, expected a mass >= 0"),
    ("nan-mass", _arm(l2=_inertial(mass="nan")), r"link 'l2': <mass value='nan'>, expected 1 finite"),
    ("inf-mass", _arm(l2=_inertial(mass="inf")), "link 'l2': <mass value='inf'>"),
    ("text-mass", _arm(l1=_inertial(mass="heavy")), "link 'l1': <mass value='heavy'>"),
    ("two-number-mass", _arm(l1=_inertial(mass="1 2")), "link 'l1': <mass value='1 2'>"),
    ("mass-without-value", _arm(l1=_inertial().replace('<mass value="1"/>', "<mass/>")),
     "link 'l1': <mass> has no 'value'"),
    ("inertial-without-mass", _arm(l2=_inertial(mass=None)), "link 'l2': <inertial> has no <mass>"),
    ("inertial-without-inertia", _arm(l2=_inertial(inertia="")), "link 'l2': <inertial> has no <inertia>"),
    ("inertia-without-izz", _arm(l1=_inertial(inertia=_inertia().replace(' izz="0.01"', ""))),
     "link 'l1': <inertia> has no 'izz'"),
    ("nan-inertia", _arm(l1=_inertial(inertia=_inertia(ixx="NaN"))), "link 'l1': <inertia ixx='NaN'>"),
    ("inf-inertia", _arm(l2=_inertial(inertia=_inertia(iyz="-inf"))), "link 'l2': <inertia iyz='-inf'>"),
    ("negative-moment-sum", _arm(l1=_inertial(inertia=_inertia("-0.01", "-0.01", "-0.01"))),
     r"link 'l1': inertia with principal moments -0.01, -0.01, -0.01 kg.m\^2, whose sum is negative"),
    ("negative-moment-about-the-axis", _arm(l2=_inertial(inertia=_inertia("0.0500", "0.0500", "-0.0300"),
                                                        origin=_origin(xyz="0 0 0"))),
     r"D\(q\) is not positive definite at q = .*: a link's inertia is not physical .* robot.balance_inertia: true"),
    ("negative-products-sum", _arm(l2=_inertial(inertia=_inertia("0.01", "-0.05", "0.01", ixy="0.02"))),
     "link 'l2': inertia with principal moments .* whose sum is negative: no body has it"),
    ("nan-inertial-origin", _arm(l1=_inertial(origin=_origin(xyz="0 nan 0"))),
     "link 'l1': <origin xyz='0 nan 0'>, expected 3 finite"),
    ("short-inertial-rpy", _arm(l2=_inertial(origin=_origin(rpy="0 0"))), "link 'l2': <origin rpy='0 0'>"),
    ("nan-visual-origin", _arm(l1=INERTIAL + f'<visual>{_origin(xyz="nan 0 0")}<geometry><box size="1 1 1"/>'
                                            '</geometry></visual>'), "link 'l1' visual: <origin xyz="),
    # -- joints: placement, axis, limits
    ("inf-joint-origin", _arm(j2={"origin": _origin(xyz="inf 0 0")}), "joint 'j2': <origin xyz='inf 0 0'>"),
    ("text-joint-origin", _arm(j1={"origin": _origin(xyz="1 2 x")}), "joint 'j1': <origin xyz='1 2 x'>"),
    ("nan-joint-rpy", _arm(j1={"origin": _origin(rpy="0 0 nan")}), "joint 'j1': <origin rpy='0 0 nan'>"),
    ("zero-axis", _arm(j2={"axis": _AXIS.format("0 0 0")}), "joint 'j2': axis '0 0 0' is zero"),
    ("tiny-axis", _arm(j1={"axis": _AXIS.format("1e-12 0 0")}), "joint 'j1': axis '1e-12 0 0' is zero"),
    ("nan-axis", _arm(j1={"axis": _AXIS.format("0 nan 1")}), "joint 'j1': <axis xyz='0 nan 1'>"),
    ("short-axis", _arm(j2={"axis": _AXIS.format("0 1")}), "joint 'j2': <axis xyz='0 1'>"),
    ("empty-axis", _arm(j2={"axis": _AXIS.format("")}), "joint 'j2': <axis xyz=''>"),
    ("lower-above-upper", _arm(j2={"limit": _limit(lower="1", upper="-1")}),
     "joint 'j2': limit lower 1 > upper -1"),
    ("prismatic-lower-above-upper", _arm(j1={"jtype": "prismatic", "limit": _limit(lower="0.5", upper="0.1")}),
     "joint 'j1': limit lower 0.5 > upper 0.1"),
    ("nan-lower", _arm(j1={"limit": _limit(lower="nan")}), "joint 'j1': <limit lower='nan'>"),
    ("inf-upper", _arm(j2={"limit": _limit(upper="inf")}), "joint 'j2': <limit upper='inf'>"),
    ("negative-effort", _arm(j1={"limit": _limit(effort="-5")}), "joint 'j1': limit effort -5, expected >= 0"),
    ("negative-velocity", _arm(j2={"limit": _limit(velocity="-1")}), "joint 'j2': limit velocity -1"),
    ("text-effort", _arm(j2={"limit": _limit(effort="lots")}), "joint 'j2': <limit effort='lots'>"),
    ("nan-mimic-multiplier", _arm(j2={"extra": _MIMIC.format("nan")}), "joint 'j2': <mimic multiplier='nan'>"),
    ("mimic-unlocked", _arm(j2={"extra": _MIMIC.format(1)}), "lock it .*: 'j2' mimics 'j1'"),
    ("two-mimics-unlocked", _three_links_mimic(), "lock all 2 .*'j2' mimics 'j1', 'j3' mimics 'j1'"),
    ("text-damping", _arm(j1={"extra": '<dynamics damping="x"/>'}), "joint 'j1': <dynamics damping='x'>"),
    ("nan-soft-limit", _arm(j2={"extra": '<safety_controller soft_lower_limit="nan" k_velocity="1"/>'}),
     "joint 'j2': <safety_controller soft_lower_limit='nan'>"),
    ("text-calibration", _arm(j2={"extra": '<calibration rising="up"/>'}), "joint 'j2': <calibration rising='up'>"),
    ("box-without-size", _arm(l1=INERTIAL + '<visual><geometry><box/></geometry></visual>'),
     "link 'l1' visual: <box> has no 'size'"),
    ("box-two-sizes", _arm(l2=INERTIAL + '<collision><geometry><box size="1 2"/></geometry></collision>'),
     "link 'l2' collision: <box size='1 2'>"),
    ("negative-radius", _arm(l1=INERTIAL + '<visual><geometry><sphere radius="-0.1"/></geometry></visual>'),
     "link 'l1' visual: <sphere radius='-0.1'>, expected sizes >= 0"),
    ("cylinder-without-length", _arm(l1=INERTIAL + '<visual><geometry><cylinder radius="1"/></geometry></visual>'),
     "link 'l1' visual: <cylinder> has no 'length'"),
    ("bad-mesh-scale", _arm(l1=INERTIAL + '<visual><geometry><mesh filename="l1.stl" scale="1 1"/></geometry>'
                                          '</visual>'), "link 'l1' visual: <mesh scale='1 1'>"),
    # -- joints that move no inertia: D(q) singular
    ("leaf-without-inertial", _arm(l2=""), "joint 'j2' moves no mass or inertia"),
    ("leaf-empty-inertial", _arm(l2=_inertial(mass="0", inertia=_inertia("0", "0", "0"))),
     "joint 'j2' moves no mass or inertia"),
    ("prismatic-leaf-without-inertial", _arm(l2="", j2={"jtype": "prismatic"}), "joint 'j2' moves no mass"),
    ("point-mass-on-axis", _arm(l2=_inertial(inertia=_inertia("0", "0", "0"), origin=_origin(xyz="0 0 0.1"))),
     "joint 'j2' moves no mass or inertia"),
    ("same-axis-massless-between", _arm(l1="", j2={"origin": _origin(xyz="0 0 0")}),
     "joints 'j1', 'j2' move the same inertia"),
    ("no-inertial-anywhere", _arm(l1="", l2=""), "joint 'j1' moves no mass or inertia"),
]


def _write(tmp_path: Path, content: str | bytes, name: str = "arm.urdf") -> Path:
    path = tmp_path / name
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, encoding="utf-8")
    return path


def _refused(spec: RobotSpec) -> RobotModelError:
    with pytest.raises(RobotModelError) as info:
        load_robot(spec)
    message = str(info.value)
    assert "\n" not in message and "\r" not in message, message
    assert len(message) < 600, message
    return info.value


def test_template_arm_loads(tmp_path):
    """The arm every case changes is valid (base -j1- l1 -j2- l2), so that each case fails for its own fault."""
    arm = load_robot(RobotSpec(urdf=str(_write(tmp_path, _arm()))))
    assert arm.joint_names == ("j1", "j2")
    assert np.all(np.linalg.eigvalsh(arm.inertia(np.array([0.3, -0.4]))) > 0)


def test_cases_are_many_and_distinct():
    """The suite holds over 60 distinct hostile files."""
    assert len(CASES) >= 60
    assert len({c[0] for c in CASES}) == len(CASES)
    assert len({c[1] for c in CASES}) == len(CASES)


@pytest.mark.parametrize("case, content, match", CASES, ids=[c[0] for c in CASES])
def test_hostile_urdf_refused_in_one_line(tmp_path, case, content, match):
    """A hostile URDF raises RobotModelError (nothing else), one line, naming what is wrong and where."""
    path = _write(tmp_path, content, f"{case}.urdf")
    error = _refused(RobotSpec(urdf=str(path)))
    assert f"{case}.urdf" in str(error), "the message names the file"
    assert error.path == str(path)
    assert re.search(match, str(error)), f"{str(error)!r} does not match {match!r}"


def test_utf16_with_bom_loads(tmp_path):
    """A UTF-16 URDF with its byte-order mark is valid XML and loads (the encoding is not the fault)."""
    assert load_robot(RobotSpec(urdf=str(_write(tmp_path, _arm().encode("utf-16"))))).n == 2


def test_folder_as_urdf(tmp_path):
    """A folder given as the URDF is named as a folder."""
    folder = tmp_path / "arm.urdf"
    folder.mkdir()
    assert "is a folder, expected a URDF file" in str(_refused(RobotSpec(urdf=str(folder))))


def test_missing_urdf(tmp_path):
    """A URDF that does not exist is named."""
    assert "URDF file not found" in str(_refused(RobotSpec(urdf=str(tmp_path / "ghost.urdf"))))


def test_device_as_urdf():
    """A character device (/dev/zero, endless) is refused without being read."""
    assert "not a regular file" in str(_refused(RobotSpec(urdf="/dev/zero")))


def test_unreadable_urdf(tmp_path):
    """A URDF without read permission is refused in one line (when not running as root)."""
    path = _write(tmp_path, _arm())
    path.chmod(0)
    try:
        if os.access(path, os.R_OK):
            pytest.skip("running as root: every file is readable")
        assert "cannot be read" in str(_refused(RobotSpec(urdf=str(path))))
    finally:
        path.chmod(0o644)


def test_external_entity_not_read(tmp_path):
    """An external entity is never resolved: the URDF is refused, and no file's content enters the message."""
    secret = _write(tmp_path, "TOPSECRET", "secret.txt")
    body = (f'<?xml version="1.0"?><!DOCTYPE r [<!ENTITY x SYSTEM "file://{secret}">]>'
            '<robot name="a"><link name="base">&x;</link></robot>')
    with pytest.raises(RobotModelError) as info:
        load_robot(RobotSpec(urdf=str(_write(tmp_path, body))))
    assert "TOPSECRET" not in str(info.value)


@pytest.mark.parametrize("locked, match", [
    (("ghost",), r"locked joint\(s\) 'ghost' not movable joints"),
    (("ghost", "j2", "phantom"), r"'ghost', 'phantom' not movable joints of .*; movable joints: 'j1', 'j2'"),
    (("j2", "j2"), r"locked joint\(s\) 'j2' listed twice"),
    (("jf",), r"'jf' not movable joints of .* \('jf' fixed, already rigid\)"),
    (("j1", "j2"), "no actuated joint is left after locking"),
])
def test_locked_joint_errors_name_every_joint(tmp_path, locked, match):
    """Bad locked joints are named all at once, with key locked_joints and the first one as the joint."""
    path = _write(tmp_path, _arm(more=_link("l3") + _joint("jf", "l2", "l3", jtype="fixed")))
    error = _refused(RobotSpec(urdf=str(path), locked_joints=locked))
    assert re.search(match, str(error)), str(error)
    assert error.key == "locked_joints"
    assert not str(error).startswith("locked_joints")
    if "left after" not in match:
        assert error.joint == [n for n in locked if n in ("ghost", "j2", "jf")][0]


def test_mimic_error_names_every_unlocked_mimic_joint(tmp_path):
    """Ten mimic joints are named in one message, so that one edit locks them all."""
    links = [_link("base", "")] + [_link(f"l{i}") for i in range(11)]
    joints = [_joint("j0", "base", "l0")] + [
        _joint(f"m{i}", f"l{i - 1}", f"l{i}", extra='<mimic joint="j0"/>') for i in range(1, 11)]
    path = _write(tmp_path, _robot(*links, *joints))
    error = _refused(RobotSpec(urdf=str(path)))
    for i in range(1, 11):
        assert f"'m{i}' mimics 'j0'" in str(error)
    assert error.key == "locked_joints" and error.joint == "m1"
    arm = load_robot(RobotSpec(urdf=str(path), locked_joints=tuple(f"m{i}" for i in range(1, 11))))
    assert arm.joint_names == ("j0",)


def test_limit_without_effort_or_velocity_loads(tmp_path):
    """A <limit> without effort and velocity (URDF requires them; Pinocchio fails) loads, with no effort limit."""
    arm = load_robot(RobotSpec(urdf=str(_write(tmp_path, _arm(j2={"limit": '<limit lower="-1" upper="1"/>'})))))
    assert np.isnan(arm.effort_limits()[1]) and arm.position_limits()[1][1] == 1.0


def test_pinocchio_parser_lines_are_silenced(tmp_path, capfd):
    """A <visual> without geometry makes Pinocchio's parser print lines; none reach stdout or stderr."""
    path = _write(tmp_path, _arm(l1=INERTIAL + "<visual></visual>"))
    arm = load_robot(RobotSpec(urdf=str(path)))
    arm.visual_model()
    out, err = capfd.readouterr()
    assert out == "" and err == "", (out, err)


def test_long_chain_refused_before_pinocchio_crashes(tmp_path):
    """A 4,000-link chain of fixed joints (Pinocchio's parser overflows its C++ stack near 6,000) is refused first."""
    body = _chain(4_000, "fixed").replace("</robot>", _link("tip") + _joint("last", "c3999", "tip") + "</robot>")
    assert "a chain of over 200 links from the root" in str(_refused(RobotSpec(urdf=str(_write(tmp_path, body)))))


def test_chain_of_150_fixed_links_loads(tmp_path):
    """A chain of 150 fixed joints then one joint loads: Pinocchio merges the fixed links."""
    body = _chain(150, "fixed").replace("</robot>", _link("tip") + _joint("last", "c149", "tip") + "</robot>")
    assert load_robot(RobotSpec(urdf=str(_write(tmp_path, body)))).joint_names == ("last",)


def test_massless_intermediate_links_work(tmp_path):
    """Links without <inertial> between joints are fine when mass lies beyond them: D(q) is positive definite."""
    body = _robot(_link("base", ""), _link("l1", ""), _link("l2", ""), _link("l3"),
                  _joint("j1", "base", "l1"), _joint("j2", "l1", "l2", axis=_AXIS.format("0 1 0")),
                  _joint("j3", "l2", "l3", axis=_AXIS.format("1 0 0")))
    arm = load_robot(RobotSpec(urdf=str(_write(tmp_path, body))))
    rng = np.random.default_rng(3)
    for _ in range(10):
        assert np.all(np.linalg.eigvalsh(arm.inertia(rng.uniform(-np.pi, np.pi, 3))) > 0)


def test_empty_inertial_on_an_inner_link_is_none(tmp_path):
    """An <inertial> of mass 0 and inertia 0 (UR's tool0) counts as none and is accepted."""
    empty = _inertial(mass="0", inertia=_inertia("0", "0", "0"))
    assert load_robot(RobotSpec(urdf=str(_write(tmp_path, _arm(l1=empty))))).n == 2


def test_point_mass_and_thin_rod_accepted(tmp_path):
    """A point mass (inertia 0) off the axis and a thin rod (one principal moment 0) are physical and load."""
    rod = _inertial(inertia=_inertia(ixx="0", iyy="0.01", izz="0.01"))
    point = _inertial(inertia=_inertia("0", "0", "0"))
    assert load_robot(RobotSpec(urdf=str(_write(tmp_path, _arm(l1=rod, l2=point))))).n == 2


#: (case id, arm, regex the one warning must match): an unphysical inertia on a moving link is kept, with a
#: warning that names the link and the amounts (and, for the triangle inequality, the rounding tolerated).
WARNED = [
    ("negative-moment", _arm(l1=_inertial(inertia=_inertia("-0.0100", "0.0100", "0.0100"))),
     r"link 'l1': inertia with principal moments -0.01, 0.01, 0.01 kg.m\^2: a negative moment, A \+ B >= C fails "
     r"by 0.01 kg.m\^2 \(100 % of the largest\), beyond the rounding fjdsc tolerates"),
    ("indefinite-products", _arm(l2=_inertial(inertia=_inertia("0.0100", "0.0100", "0.0100", ixy="0.0500"))),
     r"link 'l2': inertia with principal moments -0.04, 0.01, 0.06 kg.m\^2: a negative moment, A \+ B >= C fails by "
     r"0.09 kg.m\^2"),
    ("triangle-inequality", _arm(l2=_inertial(inertia=_inertia("0.0100", "0.0100", "0.0500"))),
     r"link 'l2': inertia with principal moments 0.01, 0.01, 0.05 kg.m\^2: A \+ B >= C fails by 0.03 kg.m\^2 "
     r"\(60 % of the largest\), beyond the rounding fjdsc tolerates \(0.00015 kg.m\^2, from the file's digits"),
    ("zero-mass-with-inertia", _arm(l1=_inertial(mass="0")), r"link 'l1': mass 0 kg with an inertia"),
    ("one-digit-triangle", _arm(l2=_inertial(inertia=_inertia("0.001", "0.001", "0.01"))),  # pr2's sensor mount
     r"link 'l2': .*A \+ B >= C fails by 0.008 kg.m\^2 .* tolerates \(0.006 kg.m\^2"),
]


def _load_warned(path: Path, **spec) -> tuple:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        arm = load_robot(RobotSpec(urdf=str(path), **spec))
    return arm, [str(w.message) for w in caught if issubclass(w.category, FjdscWarning)]


@pytest.mark.parametrize("case, content, match", WARNED, ids=[c[0] for c in WARNED])
def test_unphysical_inertia_of_a_moving_link_is_kept_with_one_warning(tmp_path, case, content, match):
    """A moving link's inertia beyond rounding (negative moment, A + B < C, no mass) loads as written, warned once."""
    arm, said = _load_warned(_write(tmp_path, content, f"{case}.urdf"))
    assert len(said) == 1 and re.search(match, said[0]), said
    assert f"{case}.urdf" in said[0] and "\n" not in said[0]
    assert arm.urdf.balanced_links == ()
    if "A + B" in said[0]:
        assert "balance_inertia" in said[0] and "balanceinertia" in said[0]


@pytest.mark.parametrize("case, content, match", WARNED[:3], ids=[c[0] for c in WARNED[:3]])
def test_balance_inertia_sets_the_moments_to_their_mean(tmp_path, case, content, match):
    """robot.balance_inertia sets the three principal moments to their mean (MuJoCo's balanceinertia), and says so."""
    path = _write(tmp_path, content, f"{case}.urdf")
    link = re.search(r"link '(l\d)'", match).group(1)
    kept, _ = _load_warned(path)
    arm, said = _load_warned(path, balance_inertia=True)
    assert arm.urdf.balanced_links == (link,)
    assert len(said) == 1 and "balanced: the three moments set to their mean" in said[0], said
    body = int(link[1])  # l1 hangs from joint 1, l2 from joint 2
    before, after = kept.model.inertias[body], arm.model.inertias[body]
    mean = np.trace(before.inertia) / 3
    np.testing.assert_allclose(after.inertia, mean * np.eye(3), rtol=1e-12)
    assert after.mass == before.mass and np.allclose(after.lever, before.lever)
    assert np.all(np.linalg.eigvalsh(after.inertia) >= 0)


#: Inertias that break A + B >= C by no more than rounding explains: loaded as written, without a word.
ROUNDED = [
    ("thin-rod-to-3-digits", _inertia("0.333", "0.333", "0.667")),  # (1/3, 1/3, 2/3) rounded: A + B < C by 1e-3
    ("one-digit-placeholder", _inertia(*["1e-6"] * 6)),  # anymal's base: moments (0, 0, 3e-6), within its digit
    ("float-noise-about-zero", _inertia("-5.42101e-20", "-5.42101e-20", "0")),  # iCub's r_hip_2, mass 1 kg
]


@pytest.mark.parametrize("case, inertia", ROUNDED, ids=[c[0] for c in ROUNDED])
def test_rounding_of_the_files_digits_is_tolerated(tmp_path, case, inertia):
    """An inertia A + B >= C misses by the rounding of its own digits (or round-off at the link's scale) loads
    silently."""
    arm, said = _load_warned(_write(tmp_path, _arm(l2=_inertial(inertia=inertia)), f"{case}.urdf"))
    assert said == [] and arm.n == 2


#: example-robot-data's tiago: base_antenna_left_link, principal moments (-3.5e-8, 3.5e-8, 9.1e-8) kg.m^2.
TIAGO_ANTENNA_INERTIA = _inertia("0.00000002371", "0.00000002833", "0.00000003849", ixy="0.00000006119",
                                 ixz="0.00000001179", iyz="0.00000000774")
TIAGO_ANTENNA = _inertial(mass="0.000001", origin="", inertia=TIAGO_ANTENNA_INERTIA)


def test_links_that_no_controlled_joint_moves_are_not_judged(tmp_path):
    """Links fixed to the base or behind locked joints never stop a run: tiago's antenna, a negative mass, no word."""
    static = (_link("antenna", TIAGO_ANTENNA) + _joint("antenna_joint", "base", "antenna", jtype="fixed")
              + _link("wheel", _inertial(mass="-2")) + _joint("wheel_joint", "base", "wheel", jtype="continuous")
              + _link("tyre", _inertial(inertia=_inertia(izz="0.5")))
              + _joint("tyre_joint", "wheel", "tyre", jtype="fixed"))
    path = _write(tmp_path, _arm(more=static))
    arm, said = _load_warned(path, locked_joints=("wheel_joint",))
    assert arm.joint_names == ("j1", "j2") and said == []
    assert "link 'wheel': mass -2 kg" in str(_refused(RobotSpec(urdf=str(path))))  # the wheel free: it moves


def test_tiago_antenna_inertia_is_beyond_its_rounding(tmp_path):
    """The antenna's inertia, written to 4 digits, is no rounding: on a moving link it is warned about."""
    _, said = _load_warned(_write(tmp_path, _arm(l2=_inertial(mass="0.000001", inertia=TIAGO_ANTENNA_INERTIA))))
    assert len(said) == 1 and "link 'l2'" in said[0] and "a negative moment" in said[0], said


def test_cli_params_warns_in_one_line_and_balances_on_request(tmp_path):
    """`fjdsc params FILE` of an arm breaking A + B >= C: exit 0, one warning line; --balance-inertia balances it."""
    path = _write(tmp_path, dict((c[0], c[1]) for c in WARNED)["triangle-inequality"], "triangle.urdf")
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[2]))
    for flag, said in (([], "kept as written"), (["--balance-inertia"], "balanced")):
        proc = subprocess.run([sys.executable, "-m", "fjdsc.cli.main", "params", str(path), *flag], capture_output=True,
                              text=True, env=env, timeout=120)
        assert proc.returncode == 0, proc.stderr
        lines = proc.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("fjdsc: warning: ") and "link 'l2'" in lines[0], proc.stderr
        assert said in lines[0] and "rounding" in lines[0]
        assert "base parameters" in proc.stdout


def test_non_unit_axis_is_normalised(tmp_path):
    """An axis of length 2 gives the model of the unit axis (URDF gives a direction)."""
    unit = load_robot(RobotSpec(urdf=str(_write(tmp_path, _arm(), "unit.urdf"))))
    long = load_robot(RobotSpec(urdf=str(_write(tmp_path, _arm(j2={"axis": _AXIS.format("0 0 2")}), "long.urdf"))))
    q = np.array([0.4, 1.1])
    np.testing.assert_allclose(long.inertia(q), unit.inertia(q), rtol=1e-12)
    np.testing.assert_allclose(long.gravity(q), unit.gravity(q), rtol=1e-12, atol=1e-12)


CLI_CASES = ["binary-garbage", "nan-mass", "zero-axis", "two-mimics-unlocked", "leaf-without-inertial", "cycle",
             "negative-moment-sum", "empty"]


@pytest.mark.parametrize("case", CLI_CASES)
def test_cli_params_refuses_in_one_line(tmp_path, case):
    """`fjdsc params FILE` on a hostile URDF exits 2 with one stderr line and no traceback."""
    content = dict((c[0], c[1]) for c in CASES)[case]
    path = _write(tmp_path, content, f"{case}.urdf")
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[2]))
    proc = subprocess.run([sys.executable, "-m", "fjdsc.cli.main", "params", str(path)], capture_output=True,
                          text=True, env=env, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and f"{case}.urdf" in lines[0], proc.stderr
    assert proc.stdout == ""


# -- property-based: random hostile values anywhere in the arm --------------------------------------------

from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from lxml import etree  # noqa: E402

from fjdsc.model.base_parameters import compute_base_parameters  # noqa: E402

#: (XPath of an element of the template arm, attribute) that a hostile value may replace.
_TARGETS = [
    ("link[@name='l1']/inertial/mass", "value"), ("link[@name='l2']/inertial/mass", "value"),
    ("link[@name='l1']/inertial/origin", "xyz"), ("link[@name='l2']/inertial/origin", "rpy"),
    *[(f"link[@name='{link}']/inertial/inertia", k)
      for link in ("l1", "l2") for k in ("ixx", "iyy", "izz", "ixy", "iyz")],
    ("joint[@name='j1']/origin", "xyz"), ("joint[@name='j2']/origin", "rpy"),
    ("joint[@name='j1']/axis", "xyz"), ("joint[@name='j2']/axis", "xyz"),
    ("joint[@name='j1']/limit", "lower"), ("joint[@name='j2']/limit", "upper"),
    ("joint[@name='j1']/limit", "effort"), ("joint[@name='j2']/limit", "velocity"),
    ("joint[@name='j1']", "type"), ("joint[@name='j2']", "type"),
    ("joint[@name='j2']/parent", "link"), ("joint[@name='j1']/child", "link"),
]
_WORDS = ["nan", "inf", "-inf", "", "abc", "0", "-0", "-1", "1e400", "1e-300", "1e300", "1 2", "0 0 0",
          "0 0 1", "1 0 0", "0 2 0", "3 4 0", "revolute", "prismatic", "continuous", "fixed", "floating",
          "l1", "l2", "base", "ghost"]
_VALUES = st.one_of(st.sampled_from(_WORDS), st.floats(allow_nan=True, allow_infinity=True).map(repr),
                    st.lists(st.floats(-10, 10), min_size=1, max_size=4).map(lambda v: " ".join(map(repr, v))))


@settings(max_examples=300, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(changes=st.lists(st.tuples(st.sampled_from(_TARGETS), _VALUES), min_size=1, max_size=4))
def test_random_hostile_values_give_a_right_model_or_one_line(tmp_path, changes):
    """Any values anywhere: load_robot either raises one RobotModelError line or gives a model whose D(q) is
    positive definite (unless it warned of a negative moment), whose numbers are finite, and whose base
    parameters reproduce inverse dynamics."""
    root = etree.fromstring(_arm().encode())
    for (xpath, attribute), value in changes:
        root.find(xpath).set(attribute, value)
    path = tmp_path / "fuzz.urdf"
    path.write_bytes(etree.tostring(root))
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", FjdscWarning)
            arm = load_robot(RobotSpec(urdf=str(path)))
    except RobotModelError as e:
        assert "\n" not in str(e) and len(str(e)) < 600
        return
    # A negative principal moment, warned about, may make D(q) indefinite at postures the load did not sample.
    physical = not any("a negative moment" in str(w.message) for w in caught)
    rng = np.random.default_rng(0)
    base = compute_base_parameters(arm)
    for _ in range(3):
        q, dq, ddq = rng.uniform(-1, 1, arm.n), rng.uniform(-1, 1, arm.n), rng.uniform(-1, 1, arm.n)
        D = arm.inertia(q)
        assert np.all(np.isfinite(D)) and (not physical or np.all(np.linalg.eigvalsh(D) > 0))
        tau = arm.inverse_dynamics(q, dq, ddq)
        assert np.all(np.isfinite(tau)) and np.all(np.isfinite(arm.gravity(q)))
        tau_b = base.base_regressor(arm.regressor(q, dq, dq, ddq)) @ base.nominal
        np.testing.assert_allclose(tau_b, tau, rtol=1e-7, atol=1e-9 * max(1.0, float(np.abs(tau).max())))
