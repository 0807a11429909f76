"""Checks a URDF before Pinocchio sees it, so that a bad file fails with one clear message.

yourdfpy parses the file and validates its structure; fjdsc then checks what
a fixed-base arm for this package needs: every mesh on disk, no floating or
planar joint, at least one actuated joint. Continuous joints are rewritten as
unbounded revolute joints so that every joint has one coordinate (an angle in
[rad]); Pinocchio would otherwise give them two (cos, sin).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path
from urllib.parse import urlparse

from lxml import etree

from ..errors import RobotModelError

#: URDF joint types an arm of this package may have.
SUPPORTED_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed")


@dataclass(frozen=True)
class CheckedURDF:
    """A URDF that passed the checks.

    Attributes:
        path: the file on disk.
        xml: the text to build the Pinocchio model from (continuous joints made revolute).
        package_dirs: folders searched for ``package://`` URIs.
        actuated_joints: names of the movable joints, in file order.
    """

    path: Path
    xml: str
    package_dirs: tuple[Path, ...]
    actuated_joints: tuple[str, ...]


def resolve_mesh(filename: str, urdf_dir: Path, package_dirs: tuple[Path, ...]) -> Path | None:
    """The file a URDF mesh URI names, or None when it is on no search path."""
    if filename.startswith("package://"):
        rest = filename[len("package://"):]
        for base in package_dirs:
            candidate = base / rest
            if candidate.is_file():
                return candidate
        return None
    if filename.startswith("file://"):
        candidate = Path(urlparse(filename).path)
    else:
        candidate = Path(filename)
        if not candidate.is_absolute():
            candidate = urdf_dir / candidate
    return candidate if candidate.is_file() else None


def _rename_links_named_like_joints(root) -> None:
    """Give a link that shares its name with a joint the name ``<name>_link``.

    Pinocchio names a frame after each link and each joint, and cannot lock a
    joint whose name also names a link frame ("several frames match").
    """
    joints = {j.get("name") for j in root.findall("joint")}
    links = {link.get("name") for link in root.iter("link")}
    for name in joints & links:
        new = f"{name}_link"
        while new in links or new in joints:
            new += "_"
        for link in root.iter("link"):
            if link.get("name") == name:
                link.set("name", new)
        for tag in ("parent", "child"):
            for ref in root.iter(tag):
                if ref.get("link") == name:
                    ref.set("link", new)


def check_urdf(
    path: str | Path, package_dirs: tuple[Path, ...] = (), locked_joints: tuple[str, ...] = ()
) -> CheckedURDF:
    """Parse and check a URDF for use as a fixed-base arm.

    Args:
        path: the URDF file.
        package_dirs: folders that hold the packages named by ``package://`` URIs.
        locked_joints: joints that will be held fixed; they may be mimic joints.

    Returns:
        The checked file, ready for Pinocchio.

    Raises:
        RobotModelError: missing file, malformed XML, invalid URDF structure, a mesh that is
            not on disk, a floating or planar joint, an unsupported joint type, or no actuated joint.
    """
    import yourdfpy  # imported here: parsing is needed only when a model is built

    path = Path(path)
    if not path.is_file():
        raise RobotModelError(f"URDF file not found: {path}")
    try:
        tree = etree.parse(str(path))
    except etree.XMLSyntaxError as e:
        raise RobotModelError(f"{path}: malformed XML: {e}") from e
    root = tree.getroot()
    if root.tag != "robot":
        raise RobotModelError(f"{path}: the root element is <{root.tag}>, expected <robot>")

    for element in root.findall("joint"):  # named here: yourdfpy's message does not name the joint
        jtype = element.get("type")
        if jtype not in SUPPORTED_JOINT_TYPES + ("floating", "planar"):
            raise RobotModelError(
                f"{path}: joint '{element.get('name')}' has type '{jtype}', "
                f"expected one of {', '.join(SUPPORTED_JOINT_TYPES)}"
            )

    logging.getLogger("yourdfpy").setLevel(logging.CRITICAL)
    try:
        robot = yourdfpy.URDF(
            robot=yourdfpy.URDF._parse_robot(xml_element=root),
            build_scene_graph=False,
            load_meshes=False,
        )
    except Exception as e:  # yourdfpy raises plain exceptions for broken structure
        raise RobotModelError(f"{path}: not a valid URDF: {e}") from e
    if not robot.validate():
        raise RobotModelError(f"{path}: not a valid URDF: {'; '.join(str(e) for e in robot._errors) or 'yourdfpy rejected it'}")

    actuated = []
    for joint in robot.robot.joints:
        if joint.type in ("floating", "planar"):
            raise RobotModelError(
                f"{path}: joint '{joint.name}' is {joint.type}: fjdsc controls fixed-base arms "
                "(every joint revolute, continuous or prismatic; fixed joints are kept rigid)"
            )
        if joint.type not in SUPPORTED_JOINT_TYPES:
            raise RobotModelError(
                f"{path}: joint '{joint.name}' has type '{joint.type}', "
                f"expected one of {', '.join(SUPPORTED_JOINT_TYPES)}"
            )
        if joint.mimic is not None and joint.name not in locked_joints:
            raise RobotModelError(
                f"{path}: joint '{joint.name}' mimics '{joint.mimic.joint}'; mimic joints are not "
                "supported: lock it (robot.locked_joints in a config, --lock for fjdsc params)"
            )
        if joint.type != "fixed":
            actuated.append(joint.name)
    if not actuated:
        raise RobotModelError(f"{path}: the URDF has no actuated joint (all joints are fixed)")

    for link in robot.robot.links:
        for kind, items in (("visual", link.visuals), ("collision", link.collisions)):
            for item in items:
                mesh = item.geometry.mesh if item.geometry is not None else None
                if mesh is not None and resolve_mesh(mesh.filename, path.parent, package_dirs) is None:
                    searched = ", ".join(str(p) for p in package_dirs) or "no package folder"
                    raise RobotModelError(
                        f"{path}: link '{link.name}' {kind} mesh '{mesh.filename}' not found "
                        f"(searched {path.parent} and {searched})"
                    )

    _rename_links_named_like_joints(root)
    for element in root.findall("joint"):
        if element.get("type") == "continuous":
            element.set("type", "revolute")
            limit = element.find("limit")
            if limit is None:
                limit = etree.SubElement(element, "limit")
            limit.set("lower", str(-1e10))
            limit.set("upper", str(1e10))
            limit.set("effort", limit.get("effort", "0"))
            limit.set("velocity", limit.get("velocity", "0"))
    xml = etree.tostring(root, encoding="unicode")
    return CheckedURDF(path=path, xml=xml, package_dirs=tuple(package_dirs), actuated_joints=tuple(actuated))
