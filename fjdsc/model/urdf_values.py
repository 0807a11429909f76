"""Checks the numbers of a URDF before Pinocchio sees them: finite, physical, one line per fault.

Every number a model is built from is checked: the placement of each joint and
inertial (``origin xyz rpy``), each mass and inertia, each joint axis and limit.
A number that is not a finite decimal is refused wherever it is.

The mass and inertia of a link are judged only where they act: on a link that
moves with a controlled joint. A link fixed to the base, or held still behind
locked joints, is never refused nor warned about for its inertia (published
URDFs give such links placeholder inertias). On a moving link:

- a negative mass is refused (it cannot be simulated); an ``<inertial>`` of mass 0
  and inertia 0 (as UR's ``tool0`` has) counts as none; mass 0 with an inertia is
  kept, with a :class:`FjdscWarning`;
- the inertia about the centre of mass should be physical: principal moments
  A <= B <= C with A + B >= C (the triangle inequality, which also makes every
  moment >= 0). A published file is rounded, so the check tolerates a shortfall
  up to what rounding explains (:func:`inertia_tolerance`: half a unit in the
  last digit the file writes for each entry, and :data:`INERTIA_RTOL` of the
  link's scale). A larger shortfall is a :class:`FjdscWarning` naming the link
  and the amounts; the inertia is kept as written, or, with ``balance``, its
  principal moments are all set to their mean, as MuJoCo's compiler option
  ``balanceinertia`` does. Moments whose sum is negative are refused: no
  balancing makes a body of them.

A point mass (inertia 0) or a thin rod (A = 0, B = C) is physical; whether the
joints then move any inertia is checked on the built model
(:mod:`fjdsc.model.rigid`). A movable joint's axis must be non-zero; it is
normalised, as URDF gives a direction (Pinocchio normalises it too, so the model
is the same).
"""

from __future__ import annotations

import math
import re
import warnings
from pathlib import Path

import numpy as np

from fjdsc.errors import FjdscWarning, RobotModelError, quoted

#: Relative tolerance [-] of the inertia check, of the link's scale max(|largest moment|, m L^2)
#: (L the link's size): round-off of the exporter's own arithmetic, such as iCub's 1e-20 kg.m^2
#: written for inertias that are zero, next to m L^2 of 1e-3 kg.m^2.
INERTIA_RTOL = 1e-6

#: Joint types that have an axis and one coordinate.
MOVABLE_TYPES = ("revolute", "continuous", "prismatic")

_INERTIA_KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")

#: Numbers a joint may carry beyond its origin, axis and limit (checked finite where present).
_OPTIONAL_JOINT_NUMBERS = {
    "dynamics": ("damping", "friction"),
    "safety_controller": ("soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity"),
    "calibration": ("rising", "falling"),
}

#: Required numbers of each URDF shape: (attribute, count); a mesh's scale is optional.
_SHAPE_NUMBERS = {"box": (("size", 3),), "cylinder": (("radius", 1), ("length", 1)), "sphere": (("radius", 1),)}

#: URDF effort limits at or above this are placeholders, not a drive [N.m] (the paper arm's URDF states 10000).
PLACEHOLDER_LIMIT = 1e4


#: A number as a URDF writes it: ASCII digits, an optional point and exponent.
_DECIMAL = re.compile(r"[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?")


def _numbers(path: Path, where: str, element, attribute: str, count: int, default: str | None) -> list[float]:
    """The ``count`` finite numbers of an attribute, or a one-line error naming the element."""
    text = element.get(attribute, default)
    if text is None:
        raise RobotModelError(f"{path}: {where}: <{element.tag}> has no '{attribute}', expected {count} number(s)",
                              path=str(path))
    parts = text.split()
    # Pinocchio's URDF reader takes plain decimals only: " 6.07 " (one value with spaces) or "6_07"
    # (Python's float reads both) would be read one way here and another way there.
    plain = all(_DECIMAL.fullmatch(p) for p in parts) and (count > 1 or text == text.strip())
    values = [float(p) for p in parts] if plain else []
    if len(values) != count or not all(math.isfinite(v) for v in values):
        raise RobotModelError(
            f"{path}: {where}: <{element.tag} {attribute}={quoted(text)}>, expected {count} finite number(s)",
            path=str(path))
    return values


def _check_origin(path: Path, where: str, parent) -> None:
    origin = parent.find("origin")
    if origin is not None:
        _numbers(path, where, origin, "xyz", 3, "0 0 0")
        _numbers(path, where, origin, "rpy", 3, "0 0 0")


def _half_unit(text: str) -> float:
    """Half a unit in the last digit of a decimal as written ("0.00123" -> 5e-6, "1.5e-3" -> 5e-5);
    0 for a zero, which a file writes for an exact zero (a symmetric body's product of inertia)."""
    match = _DECIMAL.fullmatch(text.strip())
    if match is None or float(text) == 0.0:
        return 0.0
    mantissa, exponent = match.group(1), match.group(2)
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    try:
        return 0.5 * 10.0 ** (int(exponent[1:] if exponent else 0) - decimals)
    except OverflowError:  # a mantissa with hundreds of zeros before its point
        return math.inf


def inertia_tolerance(inertia: np.ndarray, half_units: np.ndarray, mass: float, size: float) -> tuple[float, float]:
    """How far rounding can move A + B - C, and the sum A + B + C, of one link's inertia [kg.m^2].

    Two sources are added:

    - the file's digits: each entry may be off by ``half_units`` (half a unit in its last
      written digit); to first order a principal moment moves by ``|v|^T H |v|``, v its
      axis and H the matrix of half units, so A + B - C by at most the sum over the three;
      the sum moves by at most the diagonal's half units;
    - the exporter's arithmetic: :data:`INERTIA_RTOL` of the link's scale, the larger of
      its largest moment and m L^2.

    Args:
        inertia: the 3 x 3 inertia about the centre of mass [kg.m^2].
        half_units: the 3 x 3 half units of its written entries [kg.m^2].
        mass: the link's mass [kg].
        size: the link's size L [m]: its centre of mass and joints from its frame.

    Returns:
        The tolerances on A + B - C and on A + B + C [kg.m^2].
    """
    moments, axes = np.linalg.eigh(inertia)
    digits = sum(float(np.abs(v) @ half_units @ np.abs(v)) for v in axes.T)
    arithmetic = INERTIA_RTOL * max(float(np.max(np.abs(moments))), mass * size * size)
    return digits + arithmetic, float(np.trace(half_units)) + arithmetic


def check_inertial(path: Path, link, moving: bool = True, size: float = 0.0, balance: bool = False) -> bool:
    """Check one link's ``<inertial>``: placement, mass and inertia (see the module docstring).

    Args:
        path: the URDF, for messages.
        link: the ``<link>`` element; its inertia is rewritten when it is balanced.
        moving: whether a controlled joint moves the link; a link that does not move is only
            checked for finite numbers.
        size: the link's size L [m], for the tolerance of :func:`inertia_tolerance`.
        balance: set the principal moments of an inertia that breaks A + B >= C to their mean.

    Returns:
        Whether the inertia was balanced.

    Raises:
        RobotModelError: naming the link and what was expected.
    """
    name = link.get("name")
    inertial = link.find("inertial")
    if inertial is None:
        return False
    where = f"link {quoted(name)}"
    _check_origin(path, where, inertial)
    mass_el, inertia_el = inertial.find("mass"), inertial.find("inertia")
    if mass_el is None or inertia_el is None:
        missing = "<mass>" if mass_el is None else "<inertia>"
        raise RobotModelError(f"{path}: {where}: <inertial> has no {missing}, expected both <mass> and <inertia>",
                              path=str(path), joint=name)
    (mass,) = _numbers(path, where, mass_el, "value", 1, None)
    values = dict(zip(_INERTIA_KEYS, (_numbers(path, where, inertia_el, k, 1, None)[0] for k in _INERTIA_KEYS)))
    if not moving:
        return False
    inertia = np.array([[values["ixx"], values["ixy"], values["ixz"]],
                        [values["ixy"], values["iyy"], values["iyz"]],
                        [values["ixz"], values["iyz"], values["izz"]]])
    empty = not np.any(inertia)
    if mass < 0:
        raise RobotModelError(f"{path}: {where}: mass {mass:g} kg, expected a mass >= 0", path=str(path), joint=name)
    if empty:
        return False
    moments = np.linalg.eigvalsh(inertia)  # principal moments [kg.m^2], ascending
    shown = ", ".join(f"{m:.4g}" for m in moments)
    if mass == 0:
        warnings.warn(f"{path}: {where}: mass 0 kg with an inertia (principal moments {shown} kg.m^2): "
                      "kept as written, a body that resists rotation but has no weight", FjdscWarning, stacklevel=3)
    units = {k: _half_unit(inertia_el.get(k)) for k in _INERTIA_KEYS}
    half_units = np.array([[units["ixx"], units["ixy"], units["ixz"]],
                           [units["ixy"], units["iyy"], units["iyz"]],
                           [units["ixz"], units["iyz"], units["izz"]]])
    tol, sum_tol = inertia_tolerance(inertia, half_units, mass, size)
    if np.sum(moments) < -sum_tol:
        raise RobotModelError(
            f"{path}: {where}: inertia with principal moments {shown} kg.m^2, whose sum is negative: no body has it, "
            "expected moments A <= B <= C with A + B >= C", path=str(path), joint=name)
    shortfall = moments[2] - moments[0] - moments[1]  # > 0: A + B >= C fails
    if shortfall <= tol:
        return False
    mean = float(np.sum(moments)) / 3.0
    if balance and mean <= 0:
        raise RobotModelError(
            f"{path}: {where}: inertia with principal moments {shown} kg.m^2 cannot be balanced: their mean is not "
            "positive, expected moments A <= B <= C with A + B >= C", path=str(path), joint=name)
    fault = "a negative moment, A + B >= C fails" if moments[0] < -tol else "A + B >= C fails"
    said = (f"{path}: {where}: inertia with principal moments {shown} kg.m^2: {fault} by {shortfall:.3g} kg.m^2 "
            f"({100 * shortfall / max(abs(moments[2]), 1e-300):.3g} % of the largest), beyond the rounding fjdsc "
            f"tolerates ({tol:.2g} kg.m^2, from the file's digits and the link's size)")
    if balance:
        for key in _INERTIA_KEYS:
            inertia_el.set(key, repr(mean) if key in ("ixx", "iyy", "izz") else "0")
        warnings.warn(f"{said}; balanced: the three moments set to their mean {mean:.4g} kg.m^2, as MuJoCo's "
                      "balanceinertia does", FjdscWarning, stacklevel=3)
        return True
    warnings.warn(f"{said}; kept as written (robot.balance_inertia: true, or --balance-inertia, sets the moments "
                  "to their mean, as MuJoCo's balanceinertia does)", FjdscWarning, stacklevel=3)
    return False


def check_joint(path: Path, joint) -> None:
    """Check one joint's numbers; normalise a movable joint's axis and give a joint without ``<limit>`` one.

    A revolute or prismatic joint without ``<limit>`` (Pinocchio would give it the
    range [0, 0]), or whose range has no width (an exporter's placeholder ``lower="0"
    upper="0"``), is given an unbounded range, with a :class:`FjdscWarning`.

    Raises:
        RobotModelError: naming the joint and what was expected.
    """
    name, jtype = joint.get("name"), joint.get("type")
    where = f"joint {quoted(name)}"
    _check_origin(path, where, joint)
    for tag, keys in _OPTIONAL_JOINT_NUMBERS.items():
        for element in joint.findall(tag):
            for key in keys:
                if key in element.attrib:
                    _numbers(path, where, element, key, 1, None)
    if jtype not in MOVABLE_TYPES:
        return
    axis_el = joint.find("axis")
    if axis_el is not None:
        axis = np.array(_numbers(path, where, axis_el, "xyz", 3, "1 0 0"))
        norm = float(np.linalg.norm(axis))
        if norm < 1e-9:
            raise RobotModelError(f"{path}: {where}: axis {quoted(axis_el.get('xyz'))} is zero, "
                                  "expected a non-zero direction", path=str(path), joint=name)
        if abs(norm - 1.0) > 1e-12:
            axis_el.set("xyz", " ".join(repr(float(a)) for a in axis / norm))
    for mimic in joint.findall("mimic"):
        _numbers(path, where, mimic, "multiplier", 1, "1")
        _numbers(path, where, mimic, "offset", 1, "0")
    limit = joint.find("limit")
    if limit is None:
        if jtype != "continuous":
            warnings.warn(f"{path}: {where} ({jtype}) has no <limit>: taken as unbounded, "
                          "with no effort or velocity limit", FjdscWarning, stacklevel=3)
            limit = joint.makeelement("limit", {"lower": str(-1e10), "upper": str(1e10), "effort": "0",
                                                "velocity": "0"})
            joint.append(limit)
        return
    bounds = {}
    for key in ("lower", "upper", "effort", "velocity"):
        if key in limit.attrib:
            (bounds[key],) = _numbers(path, where, limit, key, 1, None)
        elif key in ("effort", "velocity"):
            limit.set(key, "0")  # URDF requires both; 0 is fjdsc's "not stated" (Pinocchio refuses a gap)
    for key in ("effort", "velocity"):
        if bounds.get(key, 0.0) < 0:
            raise RobotModelError(f"{path}: {where}: limit {key} {bounds[key]:g}, expected >= 0",
                                  path=str(path), joint=name)
    if jtype != "continuous" and bounds.get("lower", 0.0) > bounds.get("upper", 0.0):
        raise RobotModelError(
            f"{path}: {where}: limit lower {bounds.get('lower', 0.0):g} > upper {bounds.get('upper', 0.0):g}, "
            "expected lower <= upper", path=str(path), joint=name)
    if jtype != "continuous" and bounds.get("lower", 0.0) == bounds.get("upper", 0.0):
        unit = "m" if jtype == "prismatic" else "rad"
        warnings.warn(f"{path}: {where} ({jtype}) has the range [{bounds.get('lower', 0.0):g}, "
                      f"{bounds.get('upper', 0.0):g}] {unit}, in which it cannot move: taken as unbounded",
                      FjdscWarning, stacklevel=3)
        limit.set("lower", str(-1e10))
        limit.set("upper", str(1e10))


def _check_geometry(path: Path, where: str, item) -> None:
    """A visual or collision's placement and shape numbers (finite; sizes positive)."""
    _check_origin(path, where, item)
    for shape, attributes in _SHAPE_NUMBERS.items():
        for element in item.findall(f"geometry/{shape}"):
            for key, count in attributes:
                if any(v < 0 for v in _numbers(path, where, element, key, count, None)):
                    raise RobotModelError(f"{path}: {where}: <{shape} {key}={quoted(element.get(key))}>, "
                                          "expected sizes >= 0 [m]", path=str(path))
    for mesh in item.findall("geometry/mesh"):
        if "scale" in mesh.attrib:
            _numbers(path, where, mesh, "scale", 3, None)


def _moving_links(root, locked_joints: tuple[str, ...]) -> set[str]:
    """The links that a controlled joint moves: a movable, unlocked joint between them and the root."""
    parent_joint = {j.find("child").get("link"): j for j in root.findall("joint")}
    moving: dict[str, bool] = {}

    def moves(link: str) -> bool:
        chain = []
        while link not in moving and link in parent_joint:
            chain.append(link)
            link = parent_joint[link].find("parent").get("link")
        result = moving.get(link, False)
        for below in reversed(chain):
            joint = parent_joint[below]
            result = result or (joint.get("type") in MOVABLE_TYPES and joint.get("name") not in locked_joints)
            moving[below] = result
        return result

    return {link.get("name") for link in root.findall("link") if moves(link.get("name"))}


def _link_sizes(root) -> dict[str, float]:
    """Each link's size L [m]: the farthest of its centre of mass and the joints it carries or hangs from."""
    sizes: dict[str, float] = {}

    def offset(element) -> float:  # a placement that is not three finite numbers is refused later: 0 here
        origin = element.find("origin")
        try:
            size = float(np.linalg.norm([float(v) for v in origin.get("xyz", "0 0 0").split()]))
        except (AttributeError, ValueError):
            return 0.0
        return size if math.isfinite(size) else 0.0

    for link in root.findall("link"):
        inertial = link.find("inertial")
        sizes[link.get("name")] = offset(inertial) if inertial is not None else 0.0
    for joint in root.findall("joint"):
        for tag in ("parent", "child"):
            name = joint.find(tag).get("link")
            sizes[name] = max(sizes.get(name, 0.0), offset(joint))
    return sizes


def check_values(path: Path, root, locked_joints: tuple[str, ...] = (), balance: bool = False) -> tuple[str, ...]:
    """Check every link's inertial and every joint's numbers (see the module docstring).

    Args:
        path: the URDF, for messages.
        root: its ``<robot>`` element (a checked tree); changed in place (axes, limits, balanced inertias).
        locked_joints: joints that will be held fixed: the links they alone move are not judged.
        balance: balance the inertias that break the triangle inequality beyond rounding.

    Returns:
        The names of the links whose inertia was balanced.
    """
    moving, sizes = _moving_links(root, tuple(locked_joints)), _link_sizes(root)
    balanced = []
    for link in root.findall("link"):
        name = link.get("name")
        if check_inertial(path, link, name in moving, sizes.get(name, 0.0), balance):
            balanced.append(name)
        for kind in ("visual", "collision"):
            for item in link.findall(kind):
                _check_geometry(path, f"link {quoted(name)} {kind}", item)
    for joint in root.findall("joint"):
        check_joint(path, joint)
    return tuple(balanced)
