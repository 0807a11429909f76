"""A recorded or planned joint trajectory from a file: ``reference.type: file``.

The file (CSV, NPZ or Parquet by suffix, read by ``fjdsc.reference.table_file``) has a column ``t`` [s]
and one column per controlled joint, named as the arm names it (``rigid.joint_names``: ``joint1``,
``shoulder_pan_joint``, ...) [rad]; optionally ``<joint>.dq`` [rad/s] and ``<joint>.ddq`` [rad/s²] for
every joint. An NPZ file may instead hold ``t``, ``q`` (m, n), optional ``dq``/``ddq`` and
``joint_names``. Other columns (a recording's torques, say) are ignored with a warning: a misspelt
joint column is still caught, since every joint must have its column (the message lists those there are).

The samples become polynomial pieces (``PiecewisePolynomialReference``), so every engine runs them:

- with velocities and accelerations: the quintic pieces through the given (q, q̇, q̈) (``quintic_hermite``,
  C²); with velocities alone, q̈ at the samples is their second-order central difference (``numpy.gradient``);
- positions only: a C² cubic spline (scipy ``CubicSpline``) with scipy's ``not-a-knot`` ends. Not
  clamped at rest: a recording does not always start or end at rest, and forcing q̇ = 0 there bends the
  first and last interval (a spurious q̈ spike) where the arm really moved; not-a-knot keeps the recorded
  motion's own end velocity. The run never leaves the samples (the file must cover
  [0, simulation.duration]), so the hold at rest after the last sample is not reached.

A file that ends before ``simulation.duration`` is refused, naming both; one that starts after t = 0
is held at its first sample until then (a warning). YAML::

    reference:
      type: file
      path: data/paper_arm_recorded.csv   # relative to this config file
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Literal

import numpy as np

from fjdsc.errors import ConfigError
from fjdsc.reference.piecewise import PiecewisePolynomialReference, quintic_hermite
from fjdsc.reference.plugin import ReferenceType, TrajectoryContext
from fjdsc.reference.table_file import Table, joint_columns, named_by, read_table, unused_note
from fjdsc.schema_types.section import Section
from fjdsc.schema_types.values import Text

#: Suffixes of the optional derivative columns: ``<joint>.dq`` [rad/s], ``<joint>.ddq`` [rad/s²].
VELOCITY, ACCELERATION = ".dq", ".ddq"


class FileSection(Section):
    """``reference`` (``type: file``): q_d from the samples of a CSV, NPZ or Parquet file (``path``, relative to
    the config file): columns ``t`` [s] and one per joint by name [rad], optional ``<joint>.dq``, ``<joint>.ddq``."""

    type: Literal["file"]
    path: Text


def trajectory_from_table(table: Table, joints: tuple[str, ...] | list[str],
                          warn: Callable[[str], None] | None = None) -> PiecewisePolynomialReference:
    """The C² trajectory through the samples of ``table`` for the joints ``joints`` (in the arm's order).

    Raises:
        ConfigError: a joint without its column, derivative columns for some joints only, or ``.ddq``
            without ``.dq`` (source: the file).
    """
    from scipy.interpolate import CubicSpline

    q_names = joint_columns(table, joints)
    dq_names, ddq_names = joint_columns(table, joints, VELOCITY), joint_columns(table, joints, ACCELERATION)
    assert q_names is not None
    if ddq_names is not None and dq_names is None:
        raise table.error(f"columns {ddq_names[0]}, ... without {joints[0]}{VELOCITY}, ...: give the velocities too")
    note = unused_note(table, {"t", *q_names, *(dq_names or ()), *(ddq_names or ())}, joints)
    if note and warn is not None:
        warn(note)
    t, q = table.t, table.stack(q_names)
    if dq_names is None:
        return PiecewisePolynomialReference.from_ppoly(CubicSpline(t, q, bc_type="not-a-knot"))
    dq = table.stack(dq_names)
    ddq = (table.stack(ddq_names) if ddq_names is not None
           else np.gradient(dq, t, axis=0, edge_order=2 if len(t) > 2 else 1))
    return quintic_hermite(t, q, dq, ddq)


def read_trajectory(path: str | Path, joints: tuple[str, ...] | list[str],
                    warn: Callable[[str], None] | None = None) -> PiecewisePolynomialReference:
    """The trajectory of the file ``path`` (see the module) for the joints ``joints``: the Python API of
    ``reference.type: file`` (without the config's coverage check)."""
    return trajectory_from_table(read_table(Path(path)), joints, warn)


def check_covers(table: Table, duration: float, ctx: TrajectoryContext, what: str) -> None:
    """Refuse samples that end before the run (or start after it ends); warn when they start after t = 0."""
    t0, t_end = float(table.t[0]), float(table.t[-1])
    if t_end < duration or t0 >= duration:
        raise table.error(f"{what} spans t = {t0:g} .. {t_end:g} s, which does not cover the run "
                          f"(simulation.duration = {duration:g} s): the samples must cover [0, {duration:g}] s")
    if t0 > 0.0:
        ctx.warn(f"{table.path.name} starts at t = {t0:g} s: q_d holds its first sample until then")


def build(ctx: TrajectoryContext, section: FileSection) -> PiecewisePolynomialReference:
    """The trajectory of the file ``section.path`` for the arm of ``ctx``, which must cover the run.

    Raises:
        ConfigError: naming ``reference.path``, then the file, the column and the row.
    """
    path = ctx.path(section.path, "path")
    try:
        table = read_table(path)
        check_covers(table, ctx.duration, ctx, "the file")
        return trajectory_from_table(table, ctx.rigid.joint_names, ctx.warn)
    except ConfigError as e:
        raise named_by(e, ctx, "path") from None


TYPE = ReferenceType("file", FileSection, build)
