"""Checks a URDF before Pinocchio sees it, so that a bad file fails with one clear message.

The file is read as bytes and parsed by lxml without entities or network;
then its structure is checked (named, unique links and joints; every joint's
parent and child exist; one root; no cycle), its numbers
(:mod:`fjdsc.model.urdf_values`: finite everywhere; masses and inertias physical, up to
rounding, on the links that move), and what a fixed-base arm of this package
needs: no floating or planar joint, every mimic joint
locked, at least one actuated joint. Continuous joints are rewritten as
unbounded revolute joints so that every joint has one coordinate (an angle in
[rad]); Pinocchio would otherwise give them two (cos, sin). A mesh that is not on
disk is left out of the geometry, with a warning (the dynamics do not use it).
"""

from __future__ import annotations

import re
import warnings
from dataclasses import dataclass
from pathlib import Path
from urllib.parse import urlparse

from lxml import etree

from fjdsc.errors import FjdscWarning, RobotModelError, quoted
from fjdsc.model.urdf_values import MOVABLE_TYPES, check_values

#: URDF joint types an arm of this package may have.
SUPPORTED_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed")

#: Largest URDF read [bytes]: the biggest of example-robot-data is under 1 MB.
MAX_URDF_BYTES = 64 * 2**20

#: Most actuated joints of an arm: the largest robot of example-robot-data has 43; a bigger model
#: would only cost minutes and gigabytes in the base-parameter identification.
MAX_ACTUATED = 100

#: Most links of a URDF, and the longest chain from the root: Pinocchio's parser recurses along
#: the chain and crashes the process (a C++ stack overflow) at a few thousand levels. The largest
#: robot of example-robot-data has about 100 links, chains under 40 deep.
MAX_LINKS = 5000
MAX_DEPTH = 200

#: Most names listed in one message.
_MAX_LISTED = 12


@dataclass(frozen=True)
class CheckedURDF:
    """A URDF that passed the checks.

    Attributes:
        path: the file on disk.
        xml: the text to build the Pinocchio model from (continuous joints made revolute).
        package_dirs: folders searched for ``package://`` URIs.
        actuated_joints: names of the movable joints, in file order.
        balanced_links: links whose inertia was balanced (``balance=True``), in file order.
    """

    path: Path
    xml: str
    package_dirs: tuple[Path, ...]
    actuated_joints: tuple[str, ...]
    balanced_links: tuple[str, ...] = ()


def resolve_mesh(filename: str, urdf_dir: Path, package_dirs: tuple[Path, ...]) -> Path | None:
    """The file a URDF mesh URI names, or None when it is on no search path."""
    if filename.startswith("package://"):
        rest = filename[len("package://"):].lstrip("/")  # talos writes package:///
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


def _listed(names) -> str:
    names = [quoted(n) for n in names]
    more = len(names) - _MAX_LISTED
    return ", ".join(names[:_MAX_LISTED]) + (f" and {more} more" if more > 0 else "")


def _one_line(text: object, limit: int = 200) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def read_urdf_root(path: Path):
    """The ``<robot>`` element of a URDF file, parsed safely (no entities, no network).

    Raises:
        RobotModelError: the file is missing, not a regular file, unreadable, empty, too
            large, not XML (binary, wrong encoding, nested too deep) or not a ``<robot>``.
    """
    where = dict(path=str(path))
    try:
        if not path.exists():
            raise RobotModelError(f"URDF file not found: {path}", **where)
        if path.is_dir():
            raise RobotModelError(f"{path}: is a folder, expected a URDF file", **where)
        if not path.is_file():
            raise RobotModelError(f"{path}: is not a regular file, expected a URDF file", **where)
        if path.stat().st_size > MAX_URDF_BYTES:
            raise RobotModelError(f"{path}: is {path.stat().st_size} bytes, expected a URDF under "
                                  f"{MAX_URDF_BYTES // 2**20} MiB", **where)
        data = path.read_bytes()
    except (OSError, ValueError) as e:
        raise RobotModelError(f"{path}: cannot be read: {_one_line(e)}", **where) from e
    if not data.strip():
        raise RobotModelError(f"{path}: is empty, expected a URDF (<robot> XML)", **where)
    parser = etree.XMLParser(resolve_entities=False, no_network=True, huge_tree=False, load_dtd=False)
    try:
        root = etree.fromstring(data, parser)
    except (etree.LxmlError, ValueError, TypeError, UnicodeError, RecursionError, MemoryError) as e:
        hint = " (a YAML file: a URDF is <robot> XML)" if path.suffix.lower() in (".yaml", ".yml") else ""
        reason = re.sub(r" \(<string>, line \d+\)", "", str(e))  # lxml names the in-memory string
        raise RobotModelError(f"{path}: malformed XML{hint}: {_one_line(reason)}", **where) from e
    if root is None or not isinstance(root.tag, str):
        raise RobotModelError(f"{path}: malformed XML: no root element, expected <robot>", **where)
    if root.tag != "robot":
        raise RobotModelError(f"{path}: the root element is <{_one_line(root.tag, 40)}>, expected <robot>", **where)
    return root


def _unique_names(path: Path, elements) -> set[str]:
    """The names of links (or joints), each present and given once."""
    names: set[str] = set()
    for element in elements:
        name, tag = element.get("name"), element.tag
        if not name:
            raise RobotModelError(f"{path}: a <{tag}> has no name, expected <{tag} name=...>", path=str(path))
        if name in names:
            raise RobotModelError(f"{path}: {tag} {quoted(name)} is defined twice, expected unique {tag} names",
                                  path=str(path), joint=name)
        names.add(name)
    return names


def _check_structure(path: Path, root) -> None:
    """Named, unique links and joints; known joint types; parents and children that exist; one tree."""
    where = dict(path=str(path))
    links = root.findall("link")
    if not links:
        raise RobotModelError(f"{path}: the URDF has no <link>, expected a tree of links and joints", **where)
    if len(links) > MAX_LINKS:
        raise RobotModelError(f"{path}: {len(links)} links, expected at most {MAX_LINKS}", **where)
    link_names = _unique_names(path, links)
    _unique_names(path, root.findall("joint"))
    parent_of: dict[str, str] = {}
    children: dict[str, list[str]] = {}
    for joint in root.findall("joint"):
        name, jtype = joint.get("name"), joint.get("type")
        if jtype in ("floating", "planar"):
            raise RobotModelError(
                f"{path}: joint {quoted(name)} is {jtype}: fjdsc controls fixed-base arms "
                "(every joint revolute, continuous or prismatic; fixed joints are kept rigid)", joint=name, **where)
        if jtype not in SUPPORTED_JOINT_TYPES:
            raise RobotModelError(f"{path}: joint {quoted(name)} has type {quoted(jtype)}, "
                                  f"expected one of {', '.join(SUPPORTED_JOINT_TYPES)}", joint=name, **where)
        ends: dict[str, str] = {}
        for tag in ("parent", "child"):
            element = joint.find(tag)
            link = element.get("link") if element is not None else None
            if not link:
                raise RobotModelError(f"{path}: joint {quoted(name)} has no <{tag} link=...>, "
                                      f"expected one naming a link", joint=name, **where)
            if link not in link_names:
                raise RobotModelError(f"{path}: joint {quoted(name)} {tag} link {quoted(link)} is not "
                                      "a <link> of the file", joint=name, **where)
            ends[tag] = link
        parent, child = ends["parent"], ends["child"]
        if child in parent_of:
            raise RobotModelError(f"{path}: link {quoted(child)} is the child of joints {quoted(parent_of[child])} "
                                  f"and {quoted(name)}, expected one parent joint per link (a tree)",
                                  joint=name, **where)
        parent_of[child] = name
        children.setdefault(parent, []).append(child)
    roots = [link.get("name") for link in links if link.get("name") not in parent_of]
    if len(roots) > 1:
        raise RobotModelError(f"{path}: the links form {len(roots)} separate trees (roots {_listed(roots)}), "
                              "expected one tree: join them with fixed joints", **where)
    reached, stack = set(roots), [(r, 0) for r in roots]
    while stack:
        link, depth = stack.pop()
        if depth > MAX_DEPTH:
            raise RobotModelError(f"{path}: a chain of over {MAX_DEPTH} links from the root (to {quoted(link)}), "
                                  f"expected at most {MAX_DEPTH}", joint=link, **where)
        for child in children.get(link, ()):
            if child not in reached:
                reached.add(child)
                stack.append((child, depth + 1))
    cycle = [link.get("name") for link in links if link.get("name") not in reached]
    if cycle:
        raise RobotModelError(f"{path}: the joints form a cycle through links {_listed(cycle)}, "
                              "expected a tree (closed chains are not supported)", **where)


def _check_locks_and_mimics(path: Path, root, locked_joints: tuple[str, ...]) -> list[str]:
    """The actuated joints, after checking the locked joints and that every mimic joint is locked."""
    joints = root.findall("joint")
    movable = [j.get("name") for j in joints if j.get("type") in MOVABLE_TYPES]
    fixed = {j.get("name") for j in joints if j.get("type") == "fixed"}
    if not movable:
        raise RobotModelError(f"{path}: the URDF has no actuated joint (all joints are fixed)", path=str(path))
    seen, twice = set(), []
    for name in locked_joints:
        if name in seen and name not in twice:
            twice.append(name)
        seen.add(name)
    if twice:
        raise RobotModelError(f"locked joint(s) {_listed(twice)} listed twice, expected each joint once",
                              path=str(path), joint=twice[0], key="locked_joints")
    unknown = [n for n in locked_joints if n not in movable]
    if unknown:
        fixed_note = [n for n in unknown if n in fixed]
        note = f" ({_listed(fixed_note)} fixed, already rigid)" if fixed_note else ""
        raise RobotModelError(
            f"locked joint(s) {_listed(unknown)} not movable joints of {path}{note}; "
            f"movable joints: {_listed(movable) or 'none'}",
            path=str(path), joint=unknown[0], key="locked_joints")
    mimics = [(j.get("name"), j.find("mimic").get("joint")) for j in joints
              if j.find("mimic") is not None and j.get("type") in MOVABLE_TYPES and j.get("name") not in locked_joints]
    if mimics:
        shown = [f"{quoted(n)} mimics {quoted(m)}" for n, m in mimics[:_MAX_LISTED]]
        listed = ", ".join(shown) + (f" and {len(mimics) - _MAX_LISTED} more" if len(mimics) > _MAX_LISTED else "")
        which = "it" if len(mimics) == 1 else f"all {len(mimics)}"
        raise RobotModelError(
            f"{path}: mimic joints are not supported, lock {which} (robot.locked_joints in a config, "
            f"--lock for fjdsc params): {listed}",
            path=str(path), joint=mimics[0][0], key="locked_joints")
    return [n for n in movable if n not in locked_joints]


def _check_meshes(path: Path, root, package_dirs: tuple[Path, ...]) -> None:
    """Every mesh names a file; a file that is on no search path is left out of the geometry, with a warning.

    The dynamics never read a mesh, so a missing one (romeo's ``file:///usr/Romeo/...``, a package not
    installed) does not stop a run: its ``<visual>`` or ``<collision>`` is removed, and a viewer draws
    the link without it.
    """
    missing = []
    for link in root.findall("link"):
        for kind in ("visual", "collision"):
            for item in link.findall(kind):
                for mesh in item.findall("geometry/mesh"):
                    filename = mesh.get("filename")
                    if not filename:
                        raise RobotModelError(f"{path}: link {quoted(link.get('name'))} {kind} <mesh> has no "
                                              "filename", path=str(path), joint=link.get("name"))
                    try:
                        found = resolve_mesh(filename, path.parent, package_dirs)
                    except (OSError, ValueError):
                        found = None
                    if found is None:
                        missing.append(f"link {quoted(link.get('name'))} {kind} mesh {_one_line(quoted(filename), 90)}")
                        link.remove(item)
                        break
    if missing:
        searched = ", ".join(str(p) for p in package_dirs[:2]) or "no package folder"
        if len(package_dirs) > 2:
            searched += f" and {len(package_dirs) - 2} more package folders"
        more = f" and {len(missing) - 1} more" if len(missing) > 1 else ""
        warnings.warn(f"{path}: {missing[0]} not found{more} (searched {path.parent} and {searched}): left out of "
                      "the geometry a viewer draws; the dynamics do not use meshes", FjdscWarning, stacklevel=3)


def check_urdf(
    path: str | Path, package_dirs: tuple[Path, ...] = (), locked_joints: tuple[str, ...] = (),
    balance_inertia: bool = False,
) -> CheckedURDF:
    """Parse and check a URDF for use as a fixed-base arm.

    Args:
        path: the URDF file.
        package_dirs: folders that hold the packages named by ``package://`` URIs.
        locked_joints: joints that will be held fixed; they may be mimic joints. Links that
            only they (or fixed joints) hold are not judged for their inertia.
        balance_inertia: set the principal moments of a moving link's inertia that breaks the
            triangle inequality beyond rounding to their mean (MuJoCo's ``balanceinertia``);
            otherwise it is kept, with a warning (:mod:`fjdsc.model.urdf_values`).

    Returns:
        The checked file, ready for Pinocchio.

    Raises:
        RobotModelError: missing or unreadable file, malformed XML, a broken tree, a number
            that cannot be simulated, a mesh without a file name, a floating or
            planar joint, an unsupported joint type, an unlocked mimic joint, a locked joint
            that is not a movable joint, or no actuated joint.
    """
    path = Path(path)
    root = read_urdf_root(path)
    _check_structure(path, root)
    balanced = check_values(path, root, tuple(locked_joints), balance_inertia)
    actuated = _check_locks_and_mimics(path, root, tuple(locked_joints))
    if len(actuated) > MAX_ACTUATED:
        raise RobotModelError(f"{path}: {len(actuated)} actuated joints, expected at most {MAX_ACTUATED} "
                              "(lock the others)", path=str(path), key="locked_joints")
    _check_meshes(path, root, tuple(package_dirs))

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
    return CheckedURDF(path=path, xml=xml, package_dirs=tuple(package_dirs), actuated_joints=tuple(actuated),
                       balanced_links=balanced)
