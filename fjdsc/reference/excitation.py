"""``reference.type: excitation``: the periodic Fourier-series excitation trajectory of robot identification.

Swevers, Ganseman, Tükel, De Schutter, Van Brussel (1997), "Optimal robot excitation and identification",
IEEE Trans. Robotics and Automation 13(5), eq. (13): per joint i, with ω_f = 2π f_f,

    q_i(t)  = q_i0 + Σ_{l=1..N} [ a_il/(ω_f l) sin(ω_f l t) − b_il/(ω_f l) cos(ω_f l t) ]
    q̇_i(t) =        Σ_{l=1..N} [ a_il cos(ω_f l t) + b_il sin(ω_f l t) ]
    q̈_i(t) =        Σ_{l=1..N} ω_f l [ −a_il sin(ω_f l t) + b_il cos(ω_f l t) ]

periodic with period 1/f_f [s]; a_il, b_il [rad/s] are velocity amplitudes. The form is the classic one:
``offset`` q_i0 is the trajectory's mean over a period (its centre in time), so q_d(0) = q_i0 − Σ_l b_il/(ω_f l)
is not q_i0; the run starts on q_d(0), q̇_d(0) anyway unless ``initial_state`` says otherwise.

YAML::

    reference:
      type: excitation
      base_frequency: 0.1       # f_f [Hz]: period 10 s
      harmonics: 5              # N
      offset: 0.0               # q_i0 [rad], scalar or per joint (default: the middle of the URDF's range, else 0)
      draw: {seed: 1, amplitude: 1.0, margin: 0.05}
      # or the coefficients themselves, one row per joint, N entries each [rad/s]:
      # a: [[...], [...]]
      # b: [[...], [...]]

``draw``: a_il, b_il uniform in [−1, 1] from ``numpy.random.default_rng(seed)`` (a first, then b), then per
joint scaled by one factor s_i = min(A_i / P_i, s_limits) so that (1) the peak deviation P_i = max_t |q_i − q_i0|
becomes ``amplitude`` A_i [rad], and (2) no more than what keeps q_i within the URDF's position range shrunk by
``margin`` x the range at each end, and |q̇_i| within (1 − margin) x the URDF's velocity limit, where the URDF
states them (a joint without limits is scaled by (1) alone). The peaks are taken on a grid of 512 points per
period of the highest harmonic (relative error below 2e-5, inside any margin > 0).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field

from fjdsc.errors import ConfigError
from fjdsc.reference.base import Reference, functions
from fjdsc.reference.plugin import ReferenceType, TrajectoryContext
from fjdsc.schema_types.rows import Rows
from fjdsc.schema_types.section import Section
from fjdsc.schema_types.values import PositiveNumber, PositiveVector, Vector

#: Grid points per period of the highest harmonic on which peaks and ranges are taken.
POINTS_PER_PERIOD = 512


@dataclass(frozen=True, eq=False)
class ExcitationReference(Reference):
    """The Fourier-series excitation q_d(t) of Swevers et al. (1997), eq. (13) (module docstring).

    Attributes:
        a, b: (n, N) the coefficients a_il, b_il [rad/s] of harmonic l + 1 of joint i.
        offset: (n,) q_i0, the mean of q_d over a period [rad].
        base_frequency: f_f [Hz]; the period is 1/f_f.
    """

    a: np.ndarray
    b: np.ndarray
    offset: np.ndarray
    base_frequency: float

    #: The numbers that are inputs of a compiled loop (N and f_f are its structure).
    __parameters__ = ("a", "b", "offset")

    def __post_init__(self) -> None:
        a, b = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (self.a, self.b))
        offset = np.asarray(self.offset, dtype=float).ravel()
        if a.shape != b.shape or a.shape[0] != len(offset) or a.shape[1] < 1:
            raise ConfigError(f"expected a and b of shape (n, N) and offset of n, got {a.shape}, {b.shape} and "
                              f"{offset.shape}", key="reference")
        if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b)) and np.all(np.isfinite(offset))):
            raise ConfigError("expected finite coefficients and offset", key="reference")
        if not (np.isfinite(self.base_frequency) and self.base_frequency > 0.0):
            raise ConfigError("expected a positive base frequency [Hz]", key="reference.base_frequency")
        object.__setattr__(self, "a", a)
        object.__setattr__(self, "b", b)
        object.__setattr__(self, "offset", offset)
        object.__setattr__(self, "base_frequency", float(self.base_frequency))

    @property
    def n(self) -> int:  # type: ignore[override]
        return self.a.shape[0]

    @property
    def harmonics(self) -> int:
        """N, the number of harmonics."""
        return self.a.shape[1]

    @property
    def period(self) -> float:
        """1/f_f [s]."""
        return 1.0 / self.base_frequency

    def sample(self, t: Any, ops: Any = None) -> tuple[Any, Any, Any]:
        const, sin, cos = functions(ops)
        a, b = const(self.a), const(self.b)
        q, dq, ddq = const(self.offset), 0.0, 0.0
        for l in range(self.harmonics):  # noqa: E741 (the paper's index)
            w = 2.0 * np.pi * self.base_frequency * (l + 1)  # ω_f l
            s, c = sin(w * t), cos(w * t)
            q = q + (a[:, l] * s - b[:, l] * c) / w
            dq = dq + a[:, l] * c + b[:, l] * s
            ddq = ddq + w * (b[:, l] * c - a[:, l] * s)
        return q, dq, ddq

    def on_grid(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """q_d, q̇_d, q̈_d at every time of ``t`` [s], each (len(t), n): the sums as matrix products."""
        w = 2.0 * np.pi * self.base_frequency * np.arange(1, self.harmonics + 1)  # (N,)
        arg = np.outer(np.asarray(t, dtype=float), w)
        s, c = np.sin(arg), np.cos(arg)
        q = self.offset + s @ (self.a / w).T - c @ (self.b / w).T
        return q, c @ self.a.T + s @ self.b.T, (c * w) @ self.b.T - (s * w) @ self.a.T

    def one_period(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """q_d, q̇_d, q̈_d on the grid of one period (``POINTS_PER_PERIOD`` per period of the highest harmonic)."""
        return self.on_grid(np.linspace(0.0, self.period, POINTS_PER_PERIOD * self.harmonics + 1))

    def position_range(self, duration: float = 10.0) -> tuple[np.ndarray, np.ndarray]:
        """The lowest and highest q_d per joint [rad] over [0, min(duration, period)] (periodic: no more)."""
        if duration >= self.period:
            q = self.one_period()[0]
        else:
            q = self.on_grid(np.linspace(0.0, duration, POINTS_PER_PERIOD * self.harmonics + 1))[0]
        return q.min(axis=0), q.max(axis=0)

    def amplitude_per_joint(self) -> np.ndarray:
        """Half the peak-to-peak range of q_d per joint over one period [rad], the scale of relative errors."""
        low, high = self.position_range(self.period)
        return 0.5 * (high - low)


def draw_excitation(offset: np.ndarray, harmonics: int, base_frequency: float, amplitude: np.ndarray,
                    seed: int = 0, lower: np.ndarray | None = None, upper: np.ndarray | None = None,
                    max_velocity: np.ndarray | None = None, margin: float = 0.05) -> ExcitationReference:
    """Coefficients drawn uniform in [−1, 1] (seed), scaled per joint to the peak deviation ``amplitude`` [rad],
    then down to stay inside [lower, upper] shrunk by ``margin`` x the range at each end and |q̇| ≤
    (1 − margin) ``max_velocity`` (NaN or None: no limit). The scaling rule is the module docstring's.

    Raises:
        ConfigError: ``offset`` not strictly inside the shrunk range of a joint.
    """
    offset = np.asarray(offset, dtype=float)
    n = len(offset)
    nan = np.full(n, np.nan)
    lower, upper, max_velocity = (nan if x is None else np.asarray(x, dtype=float)
                                  for x in (lower, upper, max_velocity))
    rng = np.random.default_rng(seed)
    a, b = rng.uniform(-1.0, 1.0, (n, harmonics)), rng.uniform(-1.0, 1.0, (n, harmonics))
    unit = ExcitationReference(a, b, np.zeros(n), base_frequency)
    q, dq, _ = unit.one_period()
    up, down, speed = q.max(axis=0), -q.min(axis=0), np.abs(dq).max(axis=0)
    span = upper - lower
    room_up, room_down = upper - margin * span - offset, offset - (lower + margin * span)
    if np.any((room_up <= 0.0) | (room_down <= 0.0)):
        j = int(np.flatnonzero((room_up <= 0.0) | (room_down <= 0.0))[0])
        raise ConfigError(f"joint {j + 1}: offset {offset[j]:.4g} is not inside its range [{lower[j]:.4g}, "
                          f"{upper[j]:.4g}] less the margin {margin:g} of it at each end", key="reference.offset")
    scale = np.asarray(amplitude, dtype=float) / np.maximum(up, down)
    for bound in (room_up / up, room_down / down, (1.0 - margin) * max_velocity / speed):
        scale = np.fmin(scale, bound)  # fmin: a NaN bound (no limit) leaves the scale
    return ExcitationReference(a * scale[:, None], b * scale[:, None], offset, base_frequency)


class DrawSection(Section):
    """``reference.draw``: coefficients drawn reproducibly, then scaled (the module docstring's rule)."""

    seed: Annotated[int, Field(strict=True, ge=0)] = 0
    amplitude: PositiveVector  # [rad] peak |q_i - q_i0| before the limits scale it down
    margin: Annotated[float, Field(ge=0.0, lt=0.5)] = 0.05  # of each joint's range (and 1 - margin of v_max)


class ExcitationSection(Section):
    """``reference`` (``type: excitation``): the Fourier series of Swevers et al. (1997), given (``a``, ``b``)
    or drawn (``draw``)."""

    type: Literal["excitation"]
    base_frequency: PositiveNumber  # f_f [Hz]
    harmonics: Annotated[int, Field(strict=True, ge=1, le=1000)]  # N
    offset: Vector | None = None  # q_i0 [rad]; default: the middle of the URDF range, else 0
    a: Rows | None = None  # (n, N) [rad/s]
    b: Rows | None = None  # (n, N) [rad/s]
    draw: DrawSection | None = None


def build(ctx: TrajectoryContext, section: ExcitationSection) -> ExcitationReference:
    """The excitation of ``section``: its coefficients, or drawn within the arm's limits."""
    lower, upper = ctx.rigid.stated_position_limits()
    offset = (np.where(np.isnan(lower), 0.0, 0.5 * (lower + upper)) if section.offset is None
              else ctx.vector(section.offset, "offset"))
    given = section.a is not None or section.b is not None
    if given == (section.draw is not None):
        raise ctx.error("give either the coefficients a and b, or draw (not both, not neither)",
                        "draw" if given else "a")
    if section.draw is not None:
        draw = section.draw
        amplitude = ctx.vector(draw.amplitude, "draw.amplitude")
        try:
            return draw_excitation(offset, section.harmonics, section.base_frequency, amplitude, draw.seed, lower,
                                   upper, ctx.rigid.velocity_limits(), draw.margin)
        except ConfigError as e:
            raise ctx.error(e.message, "offset") from e
    coefficients = []
    for name in ("a", "b"):
        rows = getattr(section, name)
        if rows is None:
            raise ctx.error("expected both a and b", name)
        table = np.array(rows, dtype=float)
        if table.shape != (ctx.n, section.harmonics):
            raise ctx.error(f"expected {ctx.n} rows (one per joint) of {section.harmonics} entries (harmonics), "
                            f"got {table.shape[0]} of {table.shape[1]}", name)
        coefficients.append(table)
    return ExcitationReference(coefficients[0], coefficients[1], offset, section.base_frequency)


TYPE = ReferenceType("excitation", ExcitationSection, build)
