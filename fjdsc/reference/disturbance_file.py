"""A link-side torque τ_ext(t) [N.m] from a file: ``disturbance.type: file``.

The file (CSV, NPZ or Parquet, read by ``fjdsc.reference.table_file``) has a column ``t`` [s] and one
column per controlled joint by the arm's joint name [N.m]. Between samples the torque is linearly
interpolated (a recorded torque is known at its samples only; a line between them adds no overshoot);
before the first sample and after the last it is zero (the disturbance lasts as long as its recording),
so a recording that does not start or end at 0 N.m steps there. Other columns are ignored with a warning.

The samples are degree-1 polynomial pieces: on CasADi symbols one call of the lookup of
``PiecewisePolynomialReference`` (``fjdsc.reference.piecewise.lookup`` with 2 coefficients per piece), so
the compiled engines run it; ``breaks`` and ``coefficients`` are inputs of the compiled loop. YAML::

    disturbance:
      type: file
      path: data/torque.csv     # columns t, joint1, joint2 [s, N.m]; relative to this config file
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

from fjdsc.errors import ConfigError
from fjdsc.reference.piecewise import lookup
from fjdsc.reference.plugin import DisturbanceType, TrajectoryContext
from fjdsc.reference.table_file import joint_columns, named_by, read_table, unused_note
from fjdsc.schema_types.section import Section
from fjdsc.schema_types.values import Text


@dataclass(frozen=True, eq=False)
class SampledDisturbance:
    """τ_ext linear between samples, zero outside them [N.m].

    Attributes:
        breaks: (S+1,) the sample times [s], strictly increasing.
        coefficients: (2S, n): rows 2k and 2k+1 hold τ(t_k) [N.m] and the slope of piece k [N.m/s].
    """

    breaks: np.ndarray
    coefficients: np.ndarray

    #: The numbers that are inputs of a compiled loop (the number of samples is its structure).
    __parameters__ = ("breaks", "coefficients")
    #: On symbols one call of ``lookup``: the compiled loop composes it in MX (as ``Reference.tabled``).
    tabled = True

    @classmethod
    def from_samples(cls, t: np.ndarray, torque: np.ndarray) -> SampledDisturbance:
        """The torque through ``torque`` (m, n) [N.m] at the times ``t`` (m,) [s] (strictly increasing, m >= 2)."""
        t, torque = np.asarray(t, dtype=float), np.asarray(torque, dtype=float).reshape(len(t), -1)
        h = np.diff(t)
        if len(t) < 2 or np.any(h <= 0.0) or not np.all(np.isfinite(torque)):
            raise ConfigError("expected at least 2 finite samples at strictly increasing times", key="disturbance")
        slopes = np.diff(torque, axis=0) / h[:, None]
        coefficients = np.stack([torque[:-1], slopes], axis=1).reshape(-1, torque.shape[1])
        return cls(np.ascontiguousarray(t), np.asfortranarray(coefficients))

    @property
    def n(self) -> int:
        """The number of joints."""
        return self.coefficients.shape[1]

    def __call__(self, t: Any, ops: Any = None) -> Any:
        """τ_ext(t) [N.m]; numbers, or in the namespace ``ops`` (as ``Reference.sample``)."""
        b, pieces = self.breaks, len(self.breaks) - 1
        if ops is not None:
            breaks = ops.const(b)
            value = lookup(pieces, 2, self.n)(t, breaks, ops.const(self.coefficients))[: self.n]
            return value * (t >= breaks[0]) * (t <= breaks[pieces])
        t = float(t)
        if not b[0] <= t <= b[-1]:
            return np.zeros(self.n)
        k = min(int(np.searchsorted(b, t, side="right")) - 1, pieces - 1)
        return self.coefficients[2 * k] + (t - b[k]) * self.coefficients[2 * k + 1]


class FileDisturbanceSection(Section):
    """``disturbance`` (``type: file``): τ_ext from the samples of a CSV, NPZ or Parquet file (``path``, relative
    to the config file): columns ``t`` [s] and one per joint by name [N.m]; linear between samples, 0 outside."""

    type: Literal["file"]
    path: Text


def read_disturbance(path: str | Path, joints: tuple[str, ...] | list[str],
                     warn: Callable[[str], None] | None = None) -> SampledDisturbance:
    """The torque of the file ``path`` for the joints ``joints`` (``warn`` is told of the columns it ignores)."""
    table = read_table(Path(path))
    names = joint_columns(table, joints)
    assert names is not None
    note = unused_note(table, {"t", *names}, joints)
    if note and warn is not None:
        warn(note)
    return SampledDisturbance.from_samples(table.t, table.stack(names))


def build(ctx: TrajectoryContext, section: FileDisturbanceSection) -> SampledDisturbance:
    """The sampled torque of ``section.path``; warns when it ignores columns or ends before the run.

    Raises:
        ConfigError: naming ``disturbance.path``, then the file, the column and the row.
    """
    path = ctx.path(section.path, "path")
    try:
        disturbance = read_disturbance(path, ctx.rigid.joint_names, ctx.warn)
    except ConfigError as e:
        raise named_by(e, ctx, "path") from None
    if disturbance.breaks[-1] < ctx.duration:
        ctx.warn(f"{path.name} ends at t = {disturbance.breaks[-1]:g} s, before the run "
                 f"({ctx.duration:g} s): τ_ext is 0 after it")
    return disturbance


TYPE = DisturbanceType("file", FileDisturbanceSection, build)
