"""``reference.type: cartesian``: a frame's pose path (waypoints, a CSV file or a circle) solved into joints.

Before the run, the path (``fjdsc.reference.cartesian_path``: C² in time, at rest at both ends) is sampled at
``sample_rate``, each sample solved by pink's differential IK (``fjdsc.reference.cartesian_ik``) from the
previous one (the first from the seed posture), and the joint samples interpolated by a quintic spline with
q̇ = q̈ = 0 at both ends (C⁴ inside, C² across the ends where the trajectory holds): a
``PiecewisePolynomialReference`` the engines run like any other. The run folder keeps the joint samples
(``reference_joints.csv``) and the target poses (``reference_pose.csv``).
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from fjdsc.errors import ConfigError, quoted
from fjdsc.reference.cartesian_ik import IKSettings, JointPath, Unreachable, solve_path
from fjdsc.reference.cartesian_path import PoseSamples
from fjdsc.reference.cartesian_section import CartesianSection, CircleSection, SampledPath, section_path
from fjdsc.reference.piecewise import PiecewisePolynomialReference, quintic_hermite
from fjdsc.reference.plugin import ReferenceType, TrajectoryContext

__all__ = ["CartesianReference", "CartesianSection", "CircleSection", "TYPE", "build"]


@dataclass(frozen=True, eq=False)
class CartesianReference(PiecewisePolynomialReference):
    """The joint trajectory that puts ``frame`` on its path; the pieces are ``PiecewisePolynomialReference``'s.

    Attributes:
        joint_names: the arm's joints, the columns of ``reference_joints.csv``.
        frame: the frame that follows the path.
        samples: the target poses at the IK's samples (the breaks).
        joints: the joint positions solved at those samples (n columns) [rad or m].
    """

    joint_names: tuple[str, ...] = ()
    frame: str = ""
    samples: PoseSamples | None = None
    joints: np.ndarray | None = None

    #: Neither the names nor the path are read by the loop: runs of different paths share one compiled loop.
    graph_ignored = ("joint_names", "frame", "samples", "joints")

    def run_files(self) -> dict[str, str]:
        """``reference_joints.csv`` (t [s], one column per joint: the IK's solution at each sample) and
        ``reference_pose.csv`` (t, x, y, z [m], qx, qy, qz, qw: the frame's target pose)."""
        if self.samples is None or self.joints is None:
            return {}
        t = self.samples.times[:, None]
        joints = _csv(["t", *self.joint_names], np.hstack([t, self.joints]))
        pose = _csv(["t", "x", "y", "z", "qx", "qy", "qz", "qw"],
                    np.hstack([t, self.samples.positions, self.samples.quaternions()]))
        return {"reference_joints.csv": joints, "reference_pose.csv": pose}


def _csv(header: list[str], table: np.ndarray) -> str:
    rows = "\n".join(",".join(f"{v:.12g}" for v in row) for row in table)
    return ",".join(header) + "\n" + rows + "\n"


def joint_spline(times: np.ndarray, q: np.ndarray) -> PiecewisePolynomialReference:
    """The quintic spline through (times, q) with q̇ = q̈ = 0 at both ends, as quintic pieces (its values and
    first two derivatives at the samples determine each degree-5 piece exactly)."""
    from scipy.interpolate import make_interp_spline

    rest = [(1, np.zeros(q.shape[1])), (2, np.zeros(q.shape[1]))]
    spline = make_interp_spline(times, q, k=5, bc_type=(rest, rest))
    return quintic_hermite(times, q, spline(times, 1), spline(times, 2))


def check_frame(ctx: TrajectoryContext, frame: str) -> None:
    """Refuse a frame the arm's model does not have, naming the closest and the last links that exist."""
    model = ctx.rigid.model
    if model.existFrame(frame):
        return
    links = [f.name for f in model.frames if f.type == pin.FrameType.BODY]
    close = difflib.get_close_matches(frame, [f.name for f in model.frames], n=3)
    hint = f" (did you mean {', '.join(map(repr, close))}?)" if close else ""
    raise ctx.error(f"no frame {quoted(frame)} in the arm's model{hint}; its links end with "
                    f"{', '.join(links[-6:])}", "frame")


def seed_posture(ctx: TrajectoryContext, section: CartesianSection) -> np.ndarray:
    """``seed`` or ``initial_state.q``, inside the joint limits.

    Raises:
        ConfigError: neither given, or a joint outside its limits (naming it and the key).
    """
    if section.seed is not None:
        seed, key = ctx.vector(section.seed, "seed"), ctx.key("seed")
    elif ctx.start is not None:
        seed, key = np.asarray(ctx.start, dtype=float), "initial_state.q"
    else:
        raise ctx.error("give the posture the IK starts from: reference.seed or initial_state.q [rad]", "seed")
    lower, upper = ctx.rigid.stated_position_limits()  # NaN where the URDF states none: never outside
    for j in np.flatnonzero((seed < lower) | (seed > upper)):
        raise ConfigError(f"joint {quoted(ctx.rigid.joint_names[j])} at {seed[j]:.4g} is outside its limits "
                          f"[{lower[j]:.4g}, {upper[j]:.4g}]", source=ctx.source_of(key), key=key)
    return seed


def solve(ctx: TrajectoryContext, section: CartesianSection, path: SampledPath, seed: np.ndarray) -> JointPath:
    """The IK of every sample, a failure refused naming its waypoint and the joints at their limits."""
    settings = IKSettings(section.position_tolerance, section.orientation_tolerance, section.max_iterations,
                          section.posture_cost, section.velocity_limits, section.orientations != "free")
    try:
        return solve_path(ctx.rigid.model, section.frame, path.samples, seed, settings)
    except Unreachable as e:
        at = [quoted(ctx.rigid.joint_names[j]) for j in e.at_limits]
        limits = f", with {', '.join(at)} at {'its' if len(at) == 1 else 'their'} limit" if at else ""
        sigma = e.smallest_singular_value
        singular = (f"; the arm is near a singularity there (smallest singular value of the Jacobian {sigma:.3g})"
                    if sigma < section.singular_threshold else "")
        few = (f" (an arm of {ctx.n} joints cannot set all 6 pose coordinates: orientations: free follows "
               "the position alone)" if ctx.n < 6 and settings.orientation else "")
        left = f"{e.position_error * 1e3:.3g} mm and {np.degrees(e.orientation_error):.3g}°"
        raise ctx.error(f"{path.where(e.index)} is not reachable: the IK stopped {left} from the pose"
                        f"{limits}{singular}{few}", path.field) from None


def warn_about(ctx: TrajectoryContext, section: CartesianSection, path: SampledPath, solved: JointPath,
               reference: PiecewisePolynomialReference) -> None:
    """Warn of a near-singular sample and of a path longer than the run (positions, velocities and torques
    beyond the URDF's limits are ``fjdsc.experiment.feasibility``'s warnings, as for every reference)."""
    i = int(np.argmin(solved.smallest_singular_value))
    if solved.smallest_singular_value[i] < section.singular_threshold:
        ctx.warn(f"{path.where(i)}: the arm is near a singularity: the smallest singular value of the Jacobian "
                 f"of {section.frame!r} is {solved.smallest_singular_value[i]:.3g} (< singular_threshold "
                 f"{section.singular_threshold:g}); joint velocities grow large there")
    if reference.duration > ctx.duration + 1e-9:
        ctx.warn(f"the path lasts {reference.duration:g} s, longer than simulation.duration {ctx.duration:g} s")


def build(ctx: TrajectoryContext, section: CartesianSection) -> CartesianReference:
    """Sample the section's path, solve it by IK from the seed and interpolate the joint samples."""
    check_frame(ctx, section.frame)
    seed = seed_posture(ctx, section)
    model, data = ctx.rigid.model, ctx.rigid.model.createData()
    pin.framesForwardKinematics(model, data, seed)
    path = section_path(ctx, section, data.oMf[model.getFrameId(section.frame)].copy())
    solved = solve(ctx, section, path, seed)
    pieces = joint_spline(path.samples.times, solved.q)
    warn_about(ctx, section, path, solved, pieces)
    return CartesianReference(pieces.breaks, pieces.coefficients, tuple(ctx.rigid.joint_names), section.frame,
                              path.samples, solved.q)


TYPE = ReferenceType("cartesian", CartesianSection, build)
