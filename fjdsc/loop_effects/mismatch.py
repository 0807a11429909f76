"""The true plant when it is not the nominal one the controller was sized from.

The controller, its gains and its initial estimates come from the config's arm,
K and J (the nominal); the plant that is simulated may carry

- a payload: a rigid body (mass, centre of mass and inertia about it, in a named
  frame's axes) added to the body of the joint that carries the frame;
- link masses scaled by s per link: mass and inertia about the joint both times s
  (the centre of mass stays);
- K and J scaled per joint.

The adaptive law must then learn the true β, K⁻¹, K and J, not the nominal ones.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
import pinocchio as pin

from fjdsc.errors import ConfigError, quoted
from fjdsc.model.rigid import RigidModel
from fjdsc.plant import FlexibleJointPlant
from fjdsc.validation.arguments import per_joint
from fjdsc.validation.runtime import checked, positive_number, real_array


def frame_names(rigid: RigidModel) -> list[str]:
    """Names of the frames of the arm's model a payload may be attached to (the universe's excepted)."""
    return [f.name for f in rigid.model.frames if f.parentJoint > 0]


def with_payload(rigid: RigidModel, frame: str, mass: float, com: Any = (0.0, 0.0, 0.0),
                 inertia: Any = (0.0,) * 6) -> RigidModel:
    """A copy of the arm with a payload fixed at ``frame``.

    Args:
        rigid: the arm.
        frame: name of a frame of the model (a link, a joint or a tool frame).
        mass: payload mass [kg].
        com: its centre of mass in the frame [m].
        inertia: its inertia about the centre of mass in the frame's axes, URDF order
            (ixx, ixy, ixz, iyy, iyz, izz) [kg.m^2].

    Raises:
        ConfigError: as ``payload_body``, keys ``mismatch.payload.<name>``.
    """
    joint, body = payload_body(rigid, frame, mass, com, inertia)
    model = rigid.model.copy()
    model.inertias[joint] = model.inertias[joint] + body
    return dataclasses.replace(rigid, model=model)


def payload_body(rigid: RigidModel, frame: str, mass: float, com: Any = (0.0, 0.0, 0.0),
                 inertia: Any = (0.0,) * 6, key: str = "mismatch.payload") -> tuple[int, pin.Inertia]:
    """(the joint that carries ``frame``, the payload's inertia in that joint's frame) of a rigid body fixed at
    ``frame``: mass [kg], centre of mass ``com`` in the frame [m], inertia about it in the frame's axes (ixx, ixy,
    ixz, iyy, iyz, izz) [kg.m^2].

    Raises:
        ConfigError: an unknown frame (key ``<key>.frame``, the frames listed), a mass that is not
            finite and > 0, a centre of mass that is not 3 finite numbers, or an inertia that is not 6 finite
            numbers of a physical body (each named by its key ``<key>.<name>``).
    """
    names = frame_names(rigid)
    if not isinstance(frame, str) or frame not in names:
        shown = ", ".join(names[:40]) + (" ..." if len(names) > 40 else "")
        raise ConfigError(f"no frame {quoted(frame)} in the arm's model; frames: {shown}", key=f"{key}.frame")
    owner = "payload_body"
    m = checked(positive_number, mass, owner=owner, name=f"{key}.mass", expected="a finite mass > 0 [kg]")
    c = checked(real_array, com, (3,), owner=owner, name=f"{key}.com", expected="3 finite numbers [m]")
    ixx, ixy, ixz, iyy, iyz, izz = checked(real_array, inertia, (6,), owner=owner, name=f"{key}.inertia",
                                           expected="6 finite numbers (ixx, ixy, ixz, iyy, iyz, izz) [kg.m^2]")
    f = rigid.model.frames[rigid.model.getFrameId(frame)]
    tensor = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    principal = np.linalg.eigvalsh(tensor)
    if principal[0] < -1e-12 * max(1.0, abs(principal[-1])):  # Pinocchio checks the diagonal only
        raise ConfigError(f"not the inertia of a body: expected a positive semi-definite tensor, got principal "
                          f"moments {quoted([float(f'{v:.4g}') for v in principal])} kg.m^2", key=f"{key}.inertia")
    return int(f.parentJoint), f.placement.act(pin.Inertia(m, c, tensor))


def with_mass_scale(rigid: RigidModel, scale: Any) -> RigidModel:
    """A copy of the arm with each link's mass and inertia multiplied by its factor (one or n)."""
    s = per_joint(scale, rigid.n, "link_mass_scale", positive=True)
    if np.all(s == 1.0):
        return rigid
    model = rigid.model.copy()
    for i in range(1, model.njoints):
        inertia = model.inertias[i]
        model.inertias[i] = pin.Inertia(s[i - 1] * inertia.mass, inertia.lever.copy(), s[i - 1] * inertia.inertia)
    return dataclasses.replace(rigid, model=model)


def true_plant(nominal: FlexibleJointPlant, payload: dict | None = None, link_mass_scale: Any = 1.0,
               stiffness_scale: Any = 1.0, motor_inertia_scale: Any = 1.0) -> FlexibleJointPlant:
    """The true plant from the nominal one: payload added after the link masses are scaled, K and J scaled.

    Args:
        nominal: the plant the controller was sized from.
        payload: ``{"frame", "mass", "com", "inertia"}`` as ``with_payload`` takes them, or None.
        link_mass_scale, stiffness_scale, motor_inertia_scale: factors, one or one per joint.

    Raises:
        ConfigError: a nominal that is not a plant, a payload that is not such a mapping or has bad values,
            or factors that are not positive numbers, each naming the argument or key.
    """
    if not isinstance(nominal, FlexibleJointPlant):
        raise ConfigError(f"true_plant: nominal must be a FlexibleJointPlant, got {type(nominal).__name__}")
    if payload is not None:
        payload = _payload_arguments(payload)
    rigid = with_mass_scale(nominal.rigid, link_mass_scale)
    if payload is not None:
        rigid = with_payload(rigid, **payload)
    n = nominal.n
    K = nominal.stiffness * per_joint(stiffness_scale, n, "stiffness_scale", positive=True)
    J = nominal.motor_inertia * per_joint(motor_inertia_scale, n, "motor_inertia_scale", positive=True)
    return dataclasses.replace(nominal, rigid=rigid, stiffness=K, motor_inertia=J)


#: The keys of a payload mapping, and which of them are required.
PAYLOAD_KEYS, PAYLOAD_REQUIRED = ("frame", "mass", "com", "inertia"), ("frame", "mass")


def _payload_arguments(payload: Any) -> dict:
    """A payload mapping checked for its keys (``with_payload`` checks the values)."""
    key = "mismatch.payload"
    if not isinstance(payload, dict):
        raise ConfigError(f"expected a mapping of {', '.join(PAYLOAD_KEYS)}, got {quoted(payload)}", key=key)
    unknown = [str(k) for k in payload if k not in PAYLOAD_KEYS]
    missing = [k for k in PAYLOAD_REQUIRED if k not in payload]
    if unknown or missing:
        what = f"unknown key(s) {quoted(unknown)}" if unknown else f"missing key(s) {', '.join(missing)}"
        raise ConfigError(f"{what}; expected {', '.join(PAYLOAD_KEYS)} (frame and mass required)", key=key)
    return payload
