"""``reference.type: move``: time-optimal, jerk-limited moves through targets, planned by ruckig.

Each move from rest to rest is ruckig's time-optimal trajectory under per-joint limits on |q̇|, |q̈| and
|q⃛| (Berscheid & Kröger 2021, "Jerk-limited real-time trajectory generation with arbitrary target states"),
the joints synchronised to arrive together. Several targets are a chain of such moves, each ending at rest
on its target (and resting ``dwell`` s there before the next): time-optimal per segment, not through the
targets (passing a target in motion needs ruckig Pro's ``intermediate_positions``).

Within a phase of ruckig's profile the jerk is constant, so q is a cubic. The phases of every joint of
every segment are merged into one set of breaks, and the trajectory becomes a
``PiecewisePolynomialReference`` of cubic pieces (d = 4, coefficients p, v, a/2, j/6 at each break): exact
(it equals ruckig's ``Trajectory.at_time`` to rounding) and C² (q̈ is continuous, q⃛ jumps).

YAML::

    reference:
      type: move
      positions:                 # [rad] the targets, in order; one row per target, one entry per joint
        - [0.3, -1.0, 1.2, -1.8, -1.57, 0.0]
        - [-0.3, -1.4, 1.8, -2.0, -1.2, 0.5]
      start_time: 0.5            # [s] at rest on the start before it (default 0)
      dwell: 0.5                 # [s] at rest on each target before leaving for the next (default 0)
      velocity_scale: 0.3        # of the URDF's <limit velocity> (default 1)
      # max_velocity: 1.0        # [rad/s] scalar or per joint, instead of the URDF's (then no velocity_scale)
      # max_acceleration: 2.0    # [rad/s^2] default 2/s x the velocity limit
      # max_jerk: 20.0           # [rad/s^3] default 10/s x the acceleration limit

The move starts at ``initial_state.q`` when the config gives one (every row is then a target), else at the
first row (the rows after it are the targets). Before ``start_time`` and after the last target it holds at rest.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from fjdsc._extras import require
from fjdsc.errors import ConfigError
from fjdsc.reference.piecewise import PiecewisePolynomialReference
from fjdsc.reference.plugin import ReferenceType, TrajectoryContext
from fjdsc.schema_types.rows import Rows
from fjdsc.schema_types.section import Section
from fjdsc.schema_types.values import NonNegativeNumber, PositiveNumber, PositiveVector

#: Default acceleration limit per unit of velocity limit [1/s]: full speed after 0.5 s of full acceleration.
ACCELERATION_PER_VELOCITY = 2.0
#: Default jerk limit per unit of acceleration limit [1/s]: full acceleration after 0.1 s of full jerk.
JERK_PER_ACCELERATION = 10.0
#: Breaks closer than this [s] are one break (phases of different joints that end together).
SAME_BREAK = 1e-12
KEY = "reference.positions"
#: Ruckig's result codes (``ruckig/result.hpp``), for those its Python enum does not name.
RESULT_NAMES = {-1: "Error", -100: "ErrorInvalidInput", -101: "ErrorTrajectoryDuration", -102: "ErrorPositionalLimits",
                -104: "ErrorZeroLimits", -110: "ErrorExecutionTimeCalculation", -111: "ErrorSynchronizationCalculation"}


@dataclass(frozen=True, eq=False)
class MoveReference(PiecewisePolynomialReference):
    """A chain of jerk-limited moves as cubic pieces.

    Attributes:
        breaks, coefficients: the pieces (``PiecewisePolynomialReference``), d = 4.
        targets: (m, n) the targets in order [rad].
        arrivals: (m,) the time each target is reached at rest [s] (its dwell follows).
    """

    targets: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    arrivals: np.ndarray = field(default_factory=lambda: np.zeros(0))

    #: What the compiled loop never reads (the pieces hold the motion): not part of the loop's key.
    graph_ignored = ("targets", "arrivals")

    @property
    def duration(self) -> float:
        """The time the last target is reached at rest [s] (held from then on)."""
        return float(self.arrivals[-1]) if len(self.arrivals) else super().duration


def plan_move(start: np.ndarray, targets: np.ndarray, max_velocity: np.ndarray, max_acceleration: np.ndarray,
              max_jerk: np.ndarray, start_time: float = 0.0, dwell: float = 0.0, first_row: int = 1) -> MoveReference:
    """The time-optimal jerk-limited moves from ``start`` through every row of ``targets``, each to rest.

    Args:
        start: (n,) the posture at rest at ``start_time`` [rad].
        targets: (m, n) the targets in order [rad]; a target equal to where the arm stands is a dwell only.
        max_velocity, max_acceleration, max_jerk: (n,) positive limits [rad/s, rad/s², rad/s³].
        start_time: when the first move begins [s].
        dwell: rest on each target before the next move [s] (none after the last: it holds).
        first_row: the number errors give the first target (its row in a config's ``positions``).

    Raises:
        MissingExtra: ruckig is not installed (``pip install 'fjdsc[trajectories]'``).
        ConfigError: ruckig refuses the input or fails, with its result code and the row.
    """
    ruckig = require("trajectories", "ruckig", "reference.type: move")
    start, targets = np.asarray(start, dtype=float), np.atleast_2d(np.asarray(targets, dtype=float))
    n = len(start)
    planner, trajectory = ruckig.Ruckig(n), ruckig.Trajectory(n)
    time, here = float(start_time), start
    breaks: list[float] = [time]
    pieces: list[np.ndarray] = []
    arrivals = []
    for row, target in enumerate(targets, start=first_row):
        if row > first_row and dwell > 0.0:
            pieces.append(_rest(here))
            time += dwell
            breaks.append(time)
        if not np.array_equal(target, here):
            _calculate(ruckig, planner, trajectory, here, target, (max_velocity, max_acceleration, max_jerk), row)
            local, coefficients = cubic_pieces(trajectory)
            breaks.extend(time + local[1:])
            pieces.extend(coefficients)
            time = breaks[-1]
        arrivals.append(time)
        here = target
    if not pieces:  # every target is the start: the posture held
        pieces.append(_rest(here))
        breaks.append(time + max(dwell, 1.0))
    return MoveReference(np.array(breaks), np.vstack(pieces), targets=targets.copy(), arrivals=np.array(arrivals))


def _rest(q: np.ndarray) -> np.ndarray:
    """The coefficients (4, n) of a piece at rest on q."""
    return np.vstack([q, np.zeros((3, len(q)))])


def _calculate(ruckig: Any, planner: Any, trajectory: Any, here: np.ndarray, target: np.ndarray,
               limits: tuple[np.ndarray, ...], row: int) -> None:
    """Ruckig's time-optimal move from rest on ``here`` to rest on ``target`` into ``trajectory``."""
    data = ruckig.InputParameter(len(here))
    data.current_position, data.target_position = here.tolist(), target.tolist()
    data.max_velocity, data.max_acceleration, data.max_jerk = (np.asarray(x, dtype=float).tolist() for x in limits)
    try:
        result = planner.calculate(data, trajectory)
    except ruckig.RuckigError as e:  # its message, without the dump of the whole input that follows it
        reason = " ".join(str(e).split()).split(" input:")[0].removeprefix("[ruckig] ")
        raise ConfigError(f"ruckig refused the move to row {row}: {reason}", key=KEY) from e
    except ValueError as e:  # a result code the binding's enum lacks: "-101 is not a valid Result"
        code = str(e).split()[0]
        name = RESULT_NAMES.get(int(code), "an unknown error") if code.lstrip("-").isdigit() else "an unknown error"
        too_long = name == "ErrorTrajectoryDuration"
        hint = ": the move would last too long for ruckig (a far target, or small limits)" if too_long else ""
        raise ConfigError(f"ruckig could not plan the move to row {row}: result {code} ({name}){hint}", key=KEY) from e
    if result not in (ruckig.Result.Working, ruckig.Result.Finished):
        raise ConfigError(f"ruckig could not plan the move to row {row}: result {int(result)} ({result.name})",
                          key=KEY)


def phases(profile: Any) -> tuple[np.ndarray, np.ndarray]:
    """The constant-jerk phases of one joint's ruckig ``Profile``: their start times (m,) [s] and (m, 4) rows
    (p, v, a, j) at each start; phases of zero length left out, a last phase at rest on the end appended.

    The brake phases ruckig puts first (when a move starts beyond a limit) are phases like the others.
    """
    starts, states = [], []
    brake = profile.brake
    clock = 0.0
    if brake.duration > 0.0:
        for k in range(2):
            if brake.t[k] > 0.0:
                starts.append(clock)
                states.append((brake.p[k], brake.v[k], brake.a[k], brake.j[k]))
                clock += brake.t[k]
    for k, length in enumerate(profile.t):
        if length > 0.0:
            starts.append(clock)
            states.append((profile.p[k], profile.v[k], profile.a[k], profile.j[k]))
            clock += length
    starts.append(clock)
    states.append((profile.p[-1], profile.v[-1], profile.a[-1], 0.0))
    return np.array(starts), np.array(states, dtype=float)


def cubic_pieces(trajectory: Any) -> tuple[np.ndarray, list[np.ndarray]]:
    """A ruckig ``Trajectory`` (one section) as cubic pieces on the union of every joint's phase starts.

    Returns:
        breaks: (S+1,) local times from 0 to the trajectory's duration [s].
        coefficients: S arrays (4, n): p, v, a/2, j/6 of each joint at the start of each piece.
    """
    per_joint = [phases(profile) for profile in trajectory.profiles[0]]
    duration = float(trajectory.duration)
    times = np.unique(np.clip(np.concatenate([s for s, _ in per_joint] + [[0.0, duration]]), 0.0, duration))
    times = times[np.concatenate([[True], np.diff(times) > SAME_BREAK])]
    times[-1] = duration
    middles = 0.5 * (times[:-1] + times[1:])
    columns = []
    for starts, states in per_joint:
        k = np.clip(np.searchsorted(starts, middles, side="right") - 1, 0, len(starts) - 1)
        tau = times[:-1] - starts[k]
        p, v, a, j = states[k].T
        columns.append(np.stack([p + tau * (v + tau * (a / 2 + tau * j / 6)),
                                 v + tau * (a + tau * j / 2), (a + tau * j) / 2, j / 6]))  # (4, S)
    table = np.stack(columns, axis=-1)  # (4, S, n)
    return times, [table[:, s] for s in range(table.shape[1])]


class MoveSection(Section):
    """``reference`` (``type: move``): jerk-limited time-optimal moves through ``positions`` [rad], by ruckig."""

    type: Literal["move"]
    positions: Rows
    start_time: NonNegativeNumber = 0.0  # [s]
    dwell: NonNegativeNumber = 0.0  # [s] at rest on each target
    max_velocity: PositiveVector | None = None  # [rad/s]; default: the URDF's, times velocity_scale
    velocity_scale: PositiveNumber | None = None  # of the URDF's velocity limits (default 1)
    max_acceleration: PositiveVector | None = None  # [rad/s^2]; default ACCELERATION_PER_VELOCITY x velocity
    max_jerk: PositiveVector | None = None  # [rad/s^3]; default JERK_PER_ACCELERATION x acceleration


def limits_of(ctx: TrajectoryContext, section: MoveSection) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(v_max, a_max, j_max) per joint from the section and the URDF's velocity limits.

    Raises:
        ConfigError: both ``max_velocity`` and ``velocity_scale``, or a joint without a URDF velocity limit
            and no ``max_velocity``.
    """
    if section.max_velocity is not None:
        if section.velocity_scale is not None:
            raise ctx.error("give max_velocity or velocity_scale (of the URDF's limits), not both", "velocity_scale")
        velocity = ctx.vector(section.max_velocity, "max_velocity")
    else:
        velocity = ctx.rigid.velocity_limits() * (1.0 if section.velocity_scale is None else section.velocity_scale)
        missing = [name for name, v in zip(ctx.rigid.joint_names, velocity) if np.isnan(v)]
        if missing:
            raise ctx.error(f"joint(s) {', '.join(repr(m) for m in missing)} have no URDF velocity limit: give "
                            "max_velocity [rad/s]", "max_velocity")
    acceleration = (ACCELERATION_PER_VELOCITY * velocity if section.max_acceleration is None
                    else ctx.vector(section.max_acceleration, "max_acceleration"))
    jerk = (JERK_PER_ACCELERATION * acceleration if section.max_jerk is None
            else ctx.vector(section.max_jerk, "max_jerk"))
    return velocity, acceleration, jerk


def build(ctx: TrajectoryContext, section: MoveSection) -> MoveReference:
    """The moves of ``section`` from ``initial_state.q`` (else the first row); a target outside the URDF's
    position limits is warned about, naming its row; a move that ends after the run is warned about."""
    rows = np.array(section.positions, dtype=float)
    if rows.shape[1] != ctx.n:
        raise ctx.error(f"expected rows of {ctx.n} entries (one per joint), got {rows.shape[1]}", "positions")
    if ctx.start is None and len(rows) < 2:
        raise ctx.error("expected at least 2 rows (the start and a target) without initial_state.q", "positions")
    start, targets, first = (rows[0], rows[1:], 2) if ctx.start is None else (np.asarray(ctx.start), rows, 1)
    lower, upper = ctx.rigid.stated_position_limits()
    for r, target in enumerate(targets, start=first):
        outside = (target < lower) | (target > upper)  # NaN limits compare False
        for j in np.flatnonzero(outside):
            ctx.warn(f"positions row {r}: joint {ctx.rigid.joint_names[j]!r} at {target[j]:.4g} is outside its "
                     f"URDF limits [{lower[j]:.4g}, {upper[j]:.4g}]")
    limits = limits_of(ctx, section)
    try:
        reference = plan_move(start, targets, *limits, section.start_time, section.dwell, first)
    except ConfigError as e:
        raise ctx.error(e.message, "positions") from e
    if reference.duration > ctx.duration:
        ctx.warn(f"the last target is reached at {reference.duration:.4g} s, after the run ends "
                 f"(simulation.duration {ctx.duration:.4g} s)")
    return reference


TYPE = ReferenceType("move", MoveSection, build)
