"""The ``reference`` section of ``type: cartesian`` and the path it gives, sampled for the IK.

``CartesianSection`` (its docstring is the user's documentation of the keys) and ``CircleSection``; ``section_path``
checks that the section gives exactly one path (waypoints, a file, a circle) with orientations that fit it,
and samples it (``fjdsc.reference.cartesian_path``), keeping what names a sample in messages
(``SampledPath.where``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated, Any, Literal

import numpy as np
import pinocchio as pin
from pydantic import BeforeValidator, PositiveInt
from pydantic_core import PydanticCustomError

from fjdsc.errors import ConfigError, quoted
from fjdsc.reference.cartesian_file import read_waypoints
from fjdsc.reference.cartesian_path import Circle, PoseSamples, plane_direction, rotation_matrix, waypoint_path
from fjdsc.reference.plugin import TrajectoryContext
from fjdsc.reference.table_file import named_by
from fjdsc.schema_types.section import Section
from fjdsc.schema_types.values import NonNegativeNumber, NumberList, PositiveNumber, Text, Vector, vector

#: Most samples of a path: each is an IK solve and a polynomial piece of the reference.
MAX_SAMPLES = 20_000


def _point(value: Any) -> tuple[float, float, float]:
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        raise PydanticCustomError("fjdsc", "expected [x, y, z] [m], got {got}", {"got": quoted(value)})
    return tuple(vector(list(value)))


def _points(value: Any) -> tuple[tuple[float, float, float], ...]:
    if not isinstance(value, (list, tuple)) or not value:
        raise PydanticCustomError("fjdsc", "expected a list of [x, y, z] [m], got {got}", {"got": quoted(value)})
    return tuple(_point(p) for p in value)


def _orientations(value: Any) -> str | tuple:
    """'hold', 'free', one orientation (3 or 4 numbers) or a list of them (one per waypoint)."""
    if value in ("hold", "free"):
        return value
    if isinstance(value, (list, tuple)) and value and not isinstance(value[0], (list, tuple)):
        value = [value]
        single = True
    else:
        single = False
    if not isinstance(value, (list, tuple)) or not value:
        raise PydanticCustomError("fjdsc", "expected hold, free, [roll, pitch, yaw], [x, y, z, w] or a list of "
                                  "them (one per waypoint), got {got}", {"got": quoted(value)})
    out = []
    for entry in value:
        if not isinstance(entry, (list, tuple)) or len(entry) not in (3, 4):
            raise PydanticCustomError("fjdsc", "expected [roll, pitch, yaw] [rad] or a quaternion [x, y, z, w], "
                                      "got {got}", {"got": quoted(entry)})
        out.append(tuple(vector(list(entry))))
    return out[0] if single else tuple(out)


Point = Annotated[tuple[float, float, float], BeforeValidator(_point)]


class CircleSection(Section):
    """``reference.circle``: the frame goes ``turns`` times round a circle at one turn per ``period`` between
    a smooth start and stop of ``ramp`` seconds each (the path lasts turns·period + ramp).

    ``center`` [m] (default: the circle passes through the frame's position at the seed posture, which it
    starts from), ``radius`` [m], ``normal`` of its plane (turning right-handed about it; default [0, 0, 1]:
    horizontal, counterclockwise seen from above), ``period`` [s], ``turns``, ``ramp`` [s] (default half a
    period; at most turns·period).
    """

    radius: PositiveNumber
    period: PositiveNumber
    turns: PositiveNumber = 1.0
    center: Point | None = None
    normal: Point = (0.0, 0.0, 1.0)
    ramp: NonNegativeNumber | None = None


class CartesianSection(Section):
    """``reference`` (``type: cartesian``): a frame of the URDF follows a pose path, solved into joint positions
    by inverse kinematics (pink) before the run.

    The path is exactly one of
      ``times`` [s] with ``positions`` [[x, y, z], ...] [m] in the base frame (one per time, at least two;
      a quintic spline through them, at rest at the first and last),
      ``file``: a CSV file with a header ``t,x,y,z`` and optionally ``roll,pitch,yaw`` [rad] or
      ``qx,qy,qz,qw`` (one waypoint a row; relative to the config file),
      ``circle``: see ``CircleSection``.
    ``orientations``: ``hold`` (default: the frame keeps its orientation at the seed posture), ``free`` (only
    the position is followed: arms of fewer than 6 joints), one orientation for the whole path, or one per
    waypoint; an orientation is [roll, pitch, yaw] [rad] (R = Rz(yaw) Ry(pitch) Rx(roll)) or a quaternion
    [x, y, z, w]; interpolated by the log map, each the short way from the waypoint before (yaw 0° then 200°
    turns −160°; 0°, 120°, 240° turns +240°; 180° from the one before is refused as ambiguous).
    ``seed``: the joint posture [rad] the IK starts from and its posture task pulls toward (default
    ``initial_state.q``; one of them is required). Without ``initial_state.q`` the arm starts on the path.
    ``sample_rate`` [Hz]: the path's samples solved into joint positions (default 100), one polynomial piece
    each; a run's post-processing evaluates the whole table at every output sample, so a smooth path is
    cheaper at a lower rate (a 10 cm circle in 3.5 s per turn: 25 Hz keeps the frame within 3 µm of it).
    ``position_tolerance`` [m], ``orientation_tolerance`` [rad]: the IK iterates a sample until the frame is
    this close, at most ``max_iterations`` steps (the first sample 20 times as many), else the waypoint is
    refused as unreachable. ``posture_cost``: weight of the posture task (redundancy) [1/rad].
    ``singular_threshold``: warn when the smallest singular value of the frame's Jacobian drops below it.
    ``velocity_limits``: bound the IK's steps by the URDF's velocity limits (default true).
    """

    type: Literal["cartesian"]
    frame: Text
    times: NumberList | None = None
    positions: Annotated[tuple[tuple[float, float, float], ...] | None, BeforeValidator(_points)] = None
    file: Text | None = None
    circle: CircleSection | None = None
    orientations: Annotated[Any, BeforeValidator(_orientations)] = "hold"
    seed: Vector | None = None
    sample_rate: PositiveNumber = 100.0  # [Hz]
    position_tolerance: PositiveNumber = 1e-5  # [m]
    orientation_tolerance: PositiveNumber = 1e-4  # [rad]
    max_iterations: PositiveInt = 100
    posture_cost: PositiveNumber = 1e-3  # [1/rad]
    singular_threshold: NonNegativeNumber = 0.01
    velocity_limits: bool = True


@dataclass(frozen=True)
class SampledPath:
    """The sampled path with what names its samples in messages.

    Attributes:
        samples: the target poses.
        field: the section's key that gave the path (``positions``, ``file``, ``circle``).
        waypoint_times: the given waypoints' times [s] (empty for a circle).
    """

    samples: PoseSamples
    field: str
    waypoint_times: np.ndarray

    def where(self, i: int) -> str:
        """The sample i in words: its waypoint, or the two waypoints it lies between, and its time."""
        t, w = float(self.samples.times[i]), self.waypoint_times
        if not len(w):
            return f"the circle at t = {t:.4g} s"
        k = int(np.argmin(np.abs(w - t)))
        if abs(w[k] - t) <= 1e-9 * max(1.0, abs(t)):
            return f"waypoint {k + 1} of {len(w)} (t = {t:.4g} s)"
        k = int(np.searchsorted(w, t)) - 1
        return f"the path at t = {t:.4g} s, between waypoints {k + 1} and {k + 2}"


def section_path(ctx: TrajectoryContext, section: CartesianSection, start: pin.SE3) -> SampledPath:
    """The path the section gives, sampled; ``start`` is the frame's pose at the seed posture.

    Raises:
        ConfigError: not exactly one of positions, file and circle; sizes that do not agree; times not
            increasing; orientations that do not fit the path.
    """
    given = [k for k in ("positions", "file", "circle") if getattr(section, k) is not None]
    if len(given) != 1:
        raise ctx.error(f"give exactly one of positions (with times), file and circle, got {given or 'none'}",
                        given[1] if len(given) > 1 else "positions")
    field, orientations = given[0], section.orientations
    if section.circle is not None:
        if section.times is not None:
            raise ctx.error("a circle takes no times (its period, turns and ramp make them)", "times")
        drawn = circle(ctx, section.circle, start)
        _check_count(ctx, drawn.duration, section.sample_rate)
        rotation = _single_rotation(ctx, orientations, start)
        return SampledPath(drawn.sample(rotation, section.sample_rate), field, np.empty(0))
    if section.file is not None:
        if section.times is not None:
            raise ctx.error("a file gives the times of its waypoints: leave times out", "times")
        try:
            times, positions, from_file = read_waypoints(ctx.path(section.file, "file"))
        except ConfigError as e:
            raise named_by(e, ctx, "file") from None
        if from_file is not None and "orientations" in section.model_fields_set:
            raise ctx.error("the file gives the orientations (its roll,pitch,yaw or qx,qy,qz,qw columns): leave "
                            "orientations out", "orientations")
        orientations = from_file if from_file is not None else orientations
    else:
        assert section.positions is not None  # one of the three is given
        if section.times is None or len(section.times) != len(section.positions):
            count = "none" if section.times is None else len(section.times)
            raise ctx.error(f"expected one time per position ({len(section.positions)}), got {count}", "times")
        times, positions = np.asarray(section.times, dtype=float), np.asarray(section.positions, dtype=float)
        if len(times) < 2 or np.any(np.diff(times) <= 0.0) or times[0] < 0.0:
            raise ctx.error("expected at least 2 strictly increasing times >= 0 [s]", "times")
    if isinstance(orientations, tuple) and isinstance(orientations[0], tuple):
        if len(orientations) != len(times):
            raise ctx.error(f"expected one orientation per waypoint ({len(times)}), got {len(orientations)}",
                            "orientations")
        rotations = np.array([rotation_matrix(o) for o in orientations])
    else:
        rotations = np.repeat(_single_rotation(ctx, orientations, start)[None], len(times), axis=0)
    _check_count(ctx, float(times[-1] - times[0]), section.sample_rate)
    try:
        samples = waypoint_path(times, positions, rotations, section.sample_rate)
    except ValueError as e:
        raise ctx.error(f"waypoint {e}", "file" if section.file is not None else "orientations") from None
    return SampledPath(samples, field, times)


def _check_count(ctx: TrajectoryContext, seconds: float, rate: float) -> None:
    """Refuse a path of more than ``MAX_SAMPLES`` samples (each one IK solve and one polynomial piece)."""
    if seconds * rate > MAX_SAMPLES:
        raise ctx.error(f"a path of {seconds:g} s at {rate:g} Hz has {seconds * rate:.3g} samples, more than "
                        f"{MAX_SAMPLES:,}: lower sample_rate", "sample_rate")


def _single_rotation(ctx: TrajectoryContext, orientations: Any, start: pin.SE3) -> np.ndarray:
    """One orientation for the whole path: the start's (``hold``, ``free``) or the one given."""
    if isinstance(orientations, str):
        return np.asarray(start.rotation)
    if isinstance(orientations[0], tuple):
        raise ctx.error("a circle takes one orientation (hold, free, or [roll, pitch, yaw] / [x, y, z, w])",
                        "orientations")
    return rotation_matrix(orientations)


def circle(ctx: TrajectoryContext, section: CircleSection, start: pin.SE3) -> Circle:
    """The circle of ``section``, starting at (or nearest to) the frame's start position."""
    normal = np.asarray(section.normal, dtype=float)
    if np.linalg.norm(normal) < 1e-9:
        raise ctx.error("expected a nonzero normal", "circle.normal")
    normal = normal / np.linalg.norm(normal)
    p0 = np.asarray(start.translation, dtype=float)
    ramp = 0.5 * section.period if section.ramp is None else section.ramp
    if ramp > section.turns * section.period:
        raise ctx.error(f"expected a ramp of at most turns·period = {section.turns * section.period:g} s, "
                        f"got {ramp:g}", "circle.ramp")
    if section.center is None:
        u = plane_direction(normal)
        center = p0 - section.radius * u
    else:
        center = np.asarray(section.center, dtype=float)
        u = plane_direction(normal, p0 - center)
    return Circle(center, section.radius, normal, u, section.period, section.turns, ramp)
