"""Joint-space via points with times: ``reference.type: waypoints``.

The arm passes through ``positions[k]`` [rad] at ``times[k]`` [s]; between them the trajectory is built
into polynomial pieces (``PiecewisePolynomialReference``), so every engine runs it, compiled ones included.
Two blends (``blend``):

- ``stop``: a quintic piece per interval, at rest (q̇ = q̈ = 0) at every via point (``quintic_hermite``):
  the arm stops at each point; C², no overshoot between points of one joint's monotone sequence.
- ``spline`` (the default): one C² quintic spline through all points (scipy ``make_interp_spline(k=5)``),
  at rest at the first and last point (q̇ = q̈ = 0 at both ends: the four end conditions a quintic spline
  takes). Quintic rather than a clamped cubic because a cubic can only set q̇ = 0 at its ends: q̈ would
  jump there from 0 (the hold before and after) to the spline's, and the DSC law needs q̈_d (Assumption 3)
  continuous. Its knots are the via points, so each interval is one quintic, stored as the quintic
  Hermite piece of the spline's (q, q̇, q̈) at its ends (exactly the same polynomial).
  With ``velocities`` given, each interval is the quintic through the given (q, q̇) at its ends with
  q̈ = the central difference of the given velocities (zero at the first and last point): C², through
  the given velocities.

Before ``times[0]`` and after ``times[-1]`` the reference holds its end point at rest. YAML::

    reference:
      type: waypoints
      times: [0.0, 1.0, 2.5, 4.0]             # [s], strictly increasing, first >= 0
      positions: [[0, 0], [0.8, -0.5], [0.3, 0.6], [0, 0]]   # [rad], one row per time, one entry per joint
      blend: spline                           # or stop
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BeforeValidator
from pydantic_core import PydanticCustomError

from fjdsc.errors import ConfigError, quoted
from fjdsc.reference.piecewise import PiecewisePolynomialReference, quintic_hermite
from fjdsc.reference.plugin import ReferenceType, TrajectoryContext
from fjdsc.schema_types.section import Section
from fjdsc.schema_types.values import MAX_ENTRIES, NumberList, vector

#: The ways of joining the via points.
BLENDS = ("stop", "spline")


def _rows(value: Any) -> tuple[tuple[float, ...], ...]:
    """A non-empty list of rows, each a non-empty list of finite numbers (row k named from 1)."""
    if not isinstance(value, (list, tuple)) or not value or len(value) > MAX_ENTRIES:
        raise PydanticCustomError("fjdsc", "expected a list of rows (one list of numbers per time), got {got}",
                                  {"got": quoted(value)})
    rows = []
    for k, row in enumerate(value, start=1):
        if not isinstance(row, (list, tuple)):
            raise PydanticCustomError("fjdsc", "row {k} of {m}: expected a list of numbers (one per joint), got {got}",
                                      {"k": k, "m": len(value), "got": quoted(row)})
        try:
            rows.append(tuple(vector(list(row))))
        except PydanticCustomError as e:
            raise PydanticCustomError("fjdsc", "row {k} of {m}: {message}",
                                      {"k": k, "m": len(value), "message": e.message()}) from None
    return tuple(rows)


#: Rows of numbers: ``positions`` and ``velocities``, one row per via point.
Rows = Annotated[tuple[tuple[float, ...], ...], BeforeValidator(_rows)]


class WaypointsSection(Section):
    """``reference`` (``type: waypoints``): via points ``positions`` [rad] at ``times`` [s], joined by ``blend``
    (``spline``: one C² quintic spline at rest at both ends; ``stop``: at rest at every point)."""

    type: Literal["waypoints"]
    times: NumberList  # [s], strictly increasing, first >= 0
    positions: Rows  # [rad], one row per time, one entry per joint
    blend: Literal["stop", "spline"] = "spline"
    velocities: Rows | None = None  # [rad/s] at the via points (spline only; stop is at rest at each)


def waypoints(times: Any, positions: Any, blend: str = "spline", velocities: Any = None
              ) -> PiecewisePolynomialReference:
    """The trajectory through ``positions`` (m, n) [rad] at ``times`` (m,) [s], joined by ``blend``.

    Args:
        times: (m,) strictly increasing times [s], m >= 2.
        positions: (m, n) the via points [rad].
        blend: ``"spline"`` (one C² quintic spline at rest at both ends) or ``"stop"`` (at rest at every point).
        velocities: (m, n) the velocities at the via points [rad/s] (``spline`` only), or None.

    Raises:
        ConfigError: fewer than 2 points, times not strictly increasing, shapes that do not agree, non-finite
            values, an unknown blend (naming ``reference.<key>`` and the row).
    """
    t, q = np.asarray(times, dtype=float), np.asarray(positions, dtype=float)
    dq = None if velocities is None or blend == "stop" else np.asarray(velocities, dtype=float)
    check_points(t, q, dq, blend)
    if blend == "stop":
        zero = np.zeros_like(q)
        return quintic_hermite(t, q, zero, zero)
    if dq is not None:
        ddq = np.zeros_like(dq)
        ddq[1:-1] = (dq[2:] - dq[:-2]) / (t[2:] - t[:-2])[:, None]
        return quintic_hermite(t, q, dq, ddq)
    from scipy.interpolate import make_interp_spline

    rest = [(1, np.zeros(q.shape[1])), (2, np.zeros(q.shape[1]))]
    spline = make_interp_spline(t, q, k=5, bc_type=(rest, rest))
    dq, ddq = spline(t, 1), spline(t, 2)
    dq[[0, -1]] = ddq[[0, -1]] = 0.0  # at rest exactly (the spline's are ~1e-15)
    return quintic_hermite(t, q, dq, ddq)


def check_points(t: np.ndarray, q: np.ndarray, dq: np.ndarray | None, blend: str) -> None:
    """Refuse what ``waypoints`` cannot join, in one line naming the key and the row (rows from 1)."""
    def fail(message: str, key: str) -> ConfigError:
        return ConfigError(message, key=f"reference.{key}")

    if blend not in BLENDS:
        raise fail(f"unknown blend {quoted(blend)}, expected one of {', '.join(BLENDS)}", "blend")
    if t.ndim != 1 or len(t) < 2:
        raise fail(f"expected at least 2 via points (times), got {t.size}", "times")
    for key, rows in (("positions", q), ("velocities", dq)):
        if rows is None:
            continue
        if rows.ndim != 2 or rows.shape[0] != len(t):
            raise fail(f"expected {len(t)} rows (one per time) of one entry per joint, got shape {rows.shape}", key)
        bad = np.argwhere(~np.isfinite(rows))
        if len(bad):
            raise fail(f"row {bad[0][0] + 1}: entry {bad[0][1] + 1} is not a finite number", key)
    bad_t = np.flatnonzero(~np.isfinite(t))
    if len(bad_t):
        raise fail(f"row {bad_t[0] + 1}: not a finite time", "times")
    if t[0] < 0.0:
        raise fail(f"row 1: the first time must be >= 0 s, got {t[0]:g}", "times")
    steps = np.flatnonzero(np.diff(t) <= 0.0)
    if len(steps):
        k = steps[0] + 1
        raise fail(f"row {k + 1}: times must increase strictly, got {t[k]:g} s after {t[k - 1]:g} s", "times")


def build(ctx: TrajectoryContext, section: WaypointsSection) -> PiecewisePolynomialReference:
    """The via-point trajectory of ``section`` for the arm of ``ctx``; warns when ``initial_state.q`` is not the
    first point (the arm starts off the path)."""
    n = ctx.n
    for field in ("positions", "velocities"):
        rows = getattr(section, field)
        for k, row in enumerate(rows or (), start=1):
            if len(row) != n:
                raise ctx.error(f"row {k} of {len(rows)} has {len(row)} entries, expected {n} (one per joint: "
                                f"{', '.join(ctx.rigid.joint_names)})", field)
        if rows is not None and len(rows) != len(section.times):
            raise ctx.error(f"{len(rows)} rows for {len(section.times)} times: expected one row per time", field)
    if section.blend == "stop" and section.velocities is not None:
        ctx.warn("velocities are ignored with blend: stop (the arm is at rest at every via point)")
    elif section.velocities is not None and (any(section.velocities[0]) or any(section.velocities[-1])):
        ctx.warn("velocities at the first or last via point are not 0: q̇_d jumps there to the hold at rest")
    try:
        reference = waypoints(section.times, section.positions, section.blend, section.velocities)
    except ConfigError as e:
        raise ctx.error(e.message, e.key.rpartition(".")[2] if e.key else "times") from None
    if ctx.start is not None and not np.allclose(ctx.start, section.positions[0], rtol=0.0, atol=1e-9):
        ctx.warn(f"initial_state.q {np.round(ctx.start, 6).tolist()} is not the first via point "
                 f"{list(section.positions[0])}: the arm starts off the path")
    return reference


TYPE = ReferenceType("waypoints", WaypointsSection, build)
