"""Inverse kinematics of a pose path with pink: joint positions at every sample of a frame's path.

At each sample i the differential IK of pink (a QP solved by daqp through qpsolvers) is integrated over the
sample period Δt, starting from the joint positions of sample i − 1 (the seed posture for the first):

    minimise  ½‖J_f Δq + e_f‖² + ½ w²‖Δq + q − q_seed‖²   subject to  q_min ≤ q + Δq ≤ q_max,  |Δq| ≤ Δt q̇_max

(``FrameTask`` e_f: the pose error as a body twist [m, rad], cost 1 per m and per rad; ``PostureTask``
toward the seed with the small cost w, which picks one posture of a redundant arm; ``ConfigurationLimit``
for the URDF's position limits; ``VelocityLimit`` when the URDF gives velocity limits), q ← q + Δq, and
repeated until the frame is within the tolerances of the target (position [m], orientation [rad]) or
the iterations run out (then ``Unreachable``). The first sample may need many steps from the seed; it gets
``FIRST_SAMPLE_FACTOR`` times the iterations. Where the posture task's pull and the frame task balance short
of the tolerances (near the edge of the workspace: the weighted least squares settle a few µm off), the
error stops falling; the sample's remaining steps then pull toward the seed with ``WEAKER`` (1/100) times the cost
(``STALL``), so that a pose is refused only when it cannot be reached without that pull either.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from fjdsc._extras import require
from fjdsc.reference.cartesian_path import PoseSamples

#: The first sample starts from the seed, possibly far from the path: it may take this many times the iterations.
FIRST_SAMPLE_FACTOR = 20
#: A step that leaves more than this fraction of the pose error [m + rad] drops the posture task for the sample.
STALL = 0.9
#: The posture cost of a sample's steps after a stall, relative to ``posture_cost``.
WEAKER = 1e-2
#: A joint within this much of a position limit [rad or m] is named as "at its limit" when the IK fails.
AT_LIMIT = 1e-3


@dataclass(frozen=True)
class IKSettings:
    """How each sample is solved.

    Attributes:
        position_tolerance: largest distance of the frame from its target [m].
        orientation_tolerance: largest angle of the frame from its target orientation [rad].
        max_iterations: IK steps per sample (the first sample: ``FIRST_SAMPLE_FACTOR`` times as many).
        posture_cost: w, the cost of the posture task [1/rad] relative to the frame task's 1 [1/m, 1/rad].
        velocity_limits: bound every step by the URDF's joint velocity limits × the sample period.
        orientation: follow the target orientations; False: the position alone (orientation cost 0, its error
            not checked, σ_min of the linear rows of the Jacobian), for arms of fewer than 6 joints.
    """

    position_tolerance: float = 1e-5
    orientation_tolerance: float = 1e-4
    max_iterations: int = 100
    posture_cost: float = 1e-3
    velocity_limits: bool = True
    orientation: bool = True


class Unreachable(Exception):
    """The IK did not bring the frame within the tolerances of the sample's target.

    Attributes:
        index: the sample.
        position_error: distance left [m].
        orientation_error: angle left [rad].
        at_limits: indices of the joints at (within ``AT_LIMIT`` of) a position limit.
        smallest_singular_value: σ_min of the frame's Jacobian where the IK stopped (as ``JointPath``'s).
    """

    def __init__(self, index: int, position_error: float, orientation_error: float, at_limits: list[int],
                 smallest_singular_value: float):
        super().__init__(f"sample {index}: {position_error * 1e3:.3g} mm, {np.degrees(orientation_error):.3g}° left")
        self.index, self.position_error, self.orientation_error, self.at_limits = (
            index, position_error, orientation_error, at_limits)
        self.smallest_singular_value = smallest_singular_value


@dataclass(frozen=True)
class JointPath:
    """The joint positions that put the frame on its path.

    Attributes:
        q: (N, n) joint positions at the samples [rad or m].
        position_error, orientation_error: (N,) what is left of the pose error at each sample [m, rad].
        smallest_singular_value: (N,) σ_min of the frame's 6×n Jacobian (base-aligned axes: [m/rad] rows of
            the linear part, [1] of the angular) at each sample: near 0, the arm is near a singularity.
        iterations: the IK steps taken in all.
    """

    q: np.ndarray
    position_error: np.ndarray
    orientation_error: np.ndarray
    smallest_singular_value: np.ndarray
    iterations: int


def pose_error(model: pin.Model, data: pin.Data, frame_id: int, q: np.ndarray, target: pin.SE3) -> tuple[float, float]:
    """(distance [m], angle [rad]) of the frame at q from ``target`` (forward kinematics of ``model``)."""
    pin.framesForwardKinematics(model, data, q)
    placement = data.oMf[frame_id]
    return (float(np.linalg.norm(placement.translation - target.translation)),
            float(np.linalg.norm(pin.log3(placement.rotation.T @ target.rotation))))


def solve_path(model: pin.Model, frame: str, path: PoseSamples, seed: np.ndarray,
               settings: IKSettings = IKSettings()) -> JointPath:
    """Joint positions at every sample of ``path`` by pink's differential IK (see the module).

    Args:
        model: the arm's Pinocchio model (copied: pink attaches its limits to the model it is given).
        frame: the frame that follows the path (a frame of ``model``).
        path: the target poses and their times (the sample period Δt is their mean spacing).
        seed: the posture the first sample starts from and the posture task pulls toward, inside the limits.
        settings: tolerances, iterations, posture cost, velocity limits.

    Raises:
        Unreachable: a sample's target not reached within the iterations.
    """
    pink = require("trajectories", "pink", "reference.type: cartesian")
    from pink.limits import ConfigurationLimit, VelocityLimit
    from pink.tasks import FrameTask, PostureTask

    model = model.copy()
    data = model.createData()
    frame_id = model.getFrameId(frame)
    frame_task = FrameTask(frame, position_cost=1.0, orientation_cost=1.0 if settings.orientation else 0.0)
    posture = PostureTask(cost=settings.posture_cost)
    posture.set_target(np.asarray(seed, dtype=float))
    weak_posture = PostureTask(cost=settings.posture_cost * WEAKER)
    weak_posture.set_target(np.asarray(seed, dtype=float))
    limits = [ConfigurationLimit(model)]
    if settings.velocity_limits and np.any(np.asarray(model.velocityLimit) > 0.0):
        limits.append(VelocityLimit(model))
    dt = float(path.times[-1] - path.times[0]) / max(len(path.times) - 1, 1) or 0.01  # the mean sample period
    lower, upper = np.asarray(model.lowerPositionLimit), np.asarray(model.upperPositionLimit)
    angle_tolerance = settings.orientation_tolerance if settings.orientation else np.inf
    rows = slice(0, 6 if settings.orientation else 3)

    q = np.asarray(seed, dtype=float).copy()
    configuration = pink.Configuration(model, data, q)
    count = len(path.times)
    out = np.empty((count, model.nq))
    errors = np.empty((count, 2))
    sigma = np.empty(count)
    steps = 0

    def ik_step(configuration, q: np.ndarray, tasks: list) -> np.ndarray:
        nonlocal steps
        configuration.update(q)
        velocity = pink.solve_ik(configuration, tasks, dt, solver="daqp", limits=limits, safety_break=False)
        steps += 1
        return pin.integrate(model, q, velocity * dt)

    def smallest(q: np.ndarray) -> float:
        jacobian = pin.computeFrameJacobian(model, data, q, frame_id, pin.LOCAL_WORLD_ALIGNED)
        return float(np.linalg.svd(jacobian[rows], compute_uv=False)[-1])

    for i in range(count):
        target = path.pose(i)
        frame_task.set_target(target)
        budget = settings.max_iterations * (FIRST_SAMPLE_FACTOR if i == 0 else 1)
        tasks, previous = [frame_task, posture], np.inf
        for step in range(budget + 1):
            q = ik_step(configuration, q, tasks)  # at least one step, and one after the tolerances are met:
            errors[i] = pose_error(model, data, frame_id, q, target)  # the samples keep no stopping noise
            if errors[i, 0] <= settings.position_tolerance and errors[i, 1] <= angle_tolerance:
                q = ik_step(configuration, q, tasks)
                errors[i] = pose_error(model, data, frame_id, q, target)
                break
            size = float(errors[i].sum())
            if size > STALL * previous:  # the posture task holds the frame off its target: a weaker pull
                tasks = [frame_task, weak_posture]
            previous = size
            if step == budget:
                bounded = upper > lower
                at = np.flatnonzero(bounded & ((q - lower < AT_LIMIT) | (upper - q < AT_LIMIT)))
                raise Unreachable(i, float(errors[i, 0]), float(errors[i, 1]), at.tolist(), smallest(q))
        out[i] = q
        sigma[i] = smallest(q)
    return JointPath(out, errors[:, 0], errors[:, 1], sigma, steps)
