"""Checks the numbers of a URDF before Pinocchio sees them: finite, physical, one line per fault.

Every number a model is built from is checked: the placement of each joint and
inertial (``origin xyz rpy``), each mass and inertia, each joint axis and limit.
A mass must be positive, except an empty ``<inertial>`` (mass 0 and inertia 0,
as UR's ``tool0`` has), which counts as none. The inertia about the centre of
mass must be physical: its principal moments non-negative and each at most
the sum of the other two (the triangle inequality), up to a relative round-off
of :data:`INERTIA_RTOL`. A point mass (inertia 0) or a thin rod (one principal
moment 0) is physical and accepted; whether the joints then move any inertia is
checked on the built model (:mod:`fjdsc.model.rigid`). A movable joint's axis
must be non-zero; it is normalised, as URDF gives a direction (Pinocchio
normalises it too, so the model is the same).
"""

from __future__ import annotations

import math
import re
import warnings
from pathlib import Path

import numpy as np

from ..errors import FjdscWarning, RobotModelError, quoted

#: Relative tolerance [-] on the inertia checks (principal moments against the trace):
#: CAD exporters round to about six digits.
INERTIA_RTOL = 1e-6

#: Absolute tolerance [kg.m^2] on the same checks: a thousand times below the inertia of a
#: 1 g, 1 mm body, so that round-off about a zero inertia (iCub's 1e-35) passes.
INERTIA_ATOL = 1e-12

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


def check_inertial(path: Path, link) -> None:
    """Check one link's ``<inertial>``: placement, mass and a physical inertia.

    Raises:
        RobotModelError: naming the link and what was expected.
    """
    name = link.get("name")
    inertial = link.find("inertial")
    if inertial is None:
        return
    where = f"link {quoted(name)}"
    _check_origin(path, where, inertial)
    mass_el, inertia_el = inertial.find("mass"), inertial.find("inertia")
    if mass_el is None or inertia_el is None:
        missing = "<mass>" if mass_el is None else "<inertia>"
        raise RobotModelError(f"{path}: {where}: <inertial> has no {missing}, expected both <mass> and <inertia>",
                              path=str(path), joint=name)
    (mass,) = _numbers(path, where, mass_el, "value", 1, None)
    values = dict(zip(_INERTIA_KEYS, (_numbers(path, where, inertia_el, k, 1, None)[0] for k in _INERTIA_KEYS)))
    inertia = np.array([[values["ixx"], values["ixy"], values["ixz"]],
                        [values["ixy"], values["iyy"], values["iyz"]],
                        [values["ixz"], values["iyz"], values["izz"]]])
    empty = not np.any(inertia)
    if mass < 0 or (mass == 0 and not empty):
        raise RobotModelError(
            f"{path}: {where}: mass {mass:g} kg, expected a positive mass "
            "(or mass 0 with inertia 0 for a link that has no inertia)", path=str(path), joint=name)
    if empty:
        return
    moments = np.linalg.eigvalsh(inertia)  # principal moments [kg.m^2], ascending
    tol = INERTIA_RTOL * float(np.sum(np.abs(moments))) + INERTIA_ATOL
    shown = ", ".join(f"{m:.4g}" for m in moments)
    if moments[0] < -tol:
        raise RobotModelError(
            f"{path}: {where}: inertia is not positive semi-definite (principal moments {shown} kg.m^2), "
            "expected every principal moment >= 0", path=str(path), joint=name)
    if moments[2] > moments[0] + moments[1] + tol:
        raise RobotModelError(
            f"{path}: {where}: inertia breaks the triangle inequality (principal moments {shown} kg.m^2), "
            "expected each moment at most the sum of the other two", path=str(path), joint=name)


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


def check_values(path: Path, root) -> None:
    """Check every link's inertial and every joint's numbers (see the module docstring)."""
    for link in root.findall("link"):
        check_inertial(path, link)
        for kind in ("visual", "collision"):
            for item in link.findall(kind):
                _check_geometry(path, f"link {quoted(link.get('name'))} {kind}", item)
    for joint in root.findall("joint"):
        check_joint(path, joint)
