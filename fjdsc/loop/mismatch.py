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

from ..checks import per_joint
from ..errors import ConfigError
from ..model.rigid import RigidModel
from ..plant import FlexibleJointPlant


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
        ConfigError: an unknown frame (key ``mismatch.payload.frame``, the frames listed).
    """
    names = frame_names(rigid)
    if frame not in names:
        shown = ", ".join(names[:40]) + (" ..." if len(names) > 40 else "")
        raise ConfigError(f"no frame {frame!r} in the arm's model; frames: {shown}", key="mismatch.payload.frame")
    model = rigid.model.copy()
    f = model.frames[model.getFrameId(frame)]
    ixx, ixy, ixz, iyy, iyz, izz = (float(v) for v in inertia)
    body = pin.Inertia(float(mass), np.asarray(com, dtype=float),
                       np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]))
    model.inertias[f.parentJoint] = model.inertias[f.parentJoint] + f.placement.act(body)
    return dataclasses.replace(rigid, model=model)


def with_mass_scale(rigid: RigidModel, scale: Any) -> RigidModel:
    """A copy of the arm with each link's mass and inertia multiplied by its factor (one or n)."""
    s = per_joint(scale, rigid.n, "link_mass_scale", positive=True)
    if np.all(s == 1.0):
        return rigid
    model = rigid.model.copy()
    for i in range(1, model.njoints):
        I = model.inertias[i]
        model.inertias[i] = pin.Inertia(s[i - 1] * I.mass, I.lever.copy(), s[i - 1] * I.inertia)
    return dataclasses.replace(rigid, model=model)


def true_plant(nominal: FlexibleJointPlant, payload: dict | None = None, link_mass_scale: Any = 1.0,
               stiffness_scale: Any = 1.0, motor_inertia_scale: Any = 1.0) -> FlexibleJointPlant:
    """The true plant from the nominal one: payload added after the link masses are scaled, K and J scaled.

    Args:
        nominal: the plant the controller was sized from.
        payload: ``{"frame", "mass", "com", "inertia"}`` as ``with_payload`` takes them, or None.
        link_mass_scale, stiffness_scale, motor_inertia_scale: factors, one or one per joint.
    """
    rigid = with_mass_scale(nominal.rigid, link_mass_scale)
    if payload is not None:
        rigid = with_payload(rigid, **payload)
    n = nominal.n
    K = nominal.stiffness * per_joint(stiffness_scale, n, "stiffness_scale", positive=True)
    J = nominal.motor_inertia * per_joint(motor_inertia_scale, n, "motor_inertia_scale", positive=True)
    return dataclasses.replace(nominal, rigid=rigid, stiffness=K, motor_inertia=J)
