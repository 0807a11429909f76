"""Can the arm follow a reference at all? q_d, q̇_d and the torque it needs, against the URDF's limits, before a run.

For any ``Reference`` (only ``on_grid`` is used, so every type is checked alike), q_d, q̇_d, q̈_d are sampled on
[0, duration] at ``SAMPLES`` evenly spaced times plus the type's own ``breaks`` (the joins of a piecewise
polynomial) inside that span, and three things are compared with the URDF:

- positions: the range [min q_d, max q_d] of each joint against ``<limit lower upper>`` (joints without
  limits skipped);
- velocities: the peak |q̇_d| against ``<limit velocity>``;
- torques: the motor torque the reference needs, estimated as

  .. math::  u \\approx \\tau_{rigid} + J \\ddot q_d, \\qquad \\tau_{rigid} = D(q_d) \\ddot q_d
             + C(q_d, \\dot q_d) \\dot q_d + G(q_d)  \\quad \\text{(RNEA, eq. (5))},

  against ``<limit effort>``. The exact motor torque of the flexible joint (eqs. (1)-(2)) is
  u = τ_rigid + J q̈_m with q_m = q_d + K⁻¹ τ_rigid, so the estimate leaves out J K⁻¹ d²τ_rigid/dt², which is
  small for stiff joints and slow references (it grows with the reference's jerk and snap).

The peaks are those of the samples: a peak between two samples can be missed by O(h²) of the curve
(h = duration / (SAMPLES − 1)). Each violated check is one ``FjdscWarning`` per joint and kind, with the
figures; ``Feasibility`` holds every peak, its time and its limit for programs (``fjdsc check`` prints it
as a table).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from fjdsc.errors import FjdscWarning
from fjdsc.model.rigid import RigidModel
from fjdsc.reference import Reference

#: Evenly spaced sample times over [0, duration] (a type's breaks are added).
SAMPLES = 2001
#: A peak above its limit by less than this relative amount is not a violation (rounding).
RTOL = 1e-9


def sample_times(reference: Reference, duration: float, samples: int = SAMPLES) -> np.ndarray:
    """``samples`` times evenly over [0, duration] [s], with the reference's ``breaks`` inside it, sorted."""
    t = np.linspace(0.0, float(duration), samples)
    breaks = np.asarray(getattr(reference, "breaks", ()), dtype=float).ravel()
    return np.union1d(t, breaks[(breaks >= 0.0) & (breaks <= duration)])


@dataclass(frozen=True)
class Feasibility:
    """The reference's peaks against the URDF's limits, per joint (arrays of n; NaN where the URDF states none).

    Attributes:
        joint_names: the arm's joints, in coordinate order.
        units: (coordinate unit, effort unit) per joint, e.g. ('rad', 'N.m').
        duration: the span checked, [0, duration] [s].
        samples: how many times were sampled.
        low, high: the lowest and highest q_d [rad or m].
        lower, upper: the URDF's position limits [rad or m].
        exit_time: the first time q_d is outside its limits [s] (NaN: never).
        speed: the peak |q̇_d| [rad/s or m/s], reached at ``speed_time`` [s].
        velocity_limit: the URDF's velocity limit [rad/s or m/s].
        rigid_torque: the peak |τ_rigid| of the rigid inverse dynamics along q_d [N.m or N], at
            ``rigid_torque_time`` [s].
        torque: the peak of the motor torque estimate |τ_rigid + J q̈_d| [N.m or N], at ``torque_time`` [s].
        effort_limit: the URDF's effort limit [N.m or N].
    """

    joint_names: tuple[str, ...]
    units: tuple[tuple[str, str], ...]
    duration: float
    samples: int
    low: np.ndarray
    high: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    exit_time: np.ndarray
    speed: np.ndarray
    speed_time: np.ndarray
    velocity_limit: np.ndarray
    rigid_torque: np.ndarray
    rigid_torque_time: np.ndarray
    torque: np.ndarray
    torque_time: np.ndarray
    effort_limit: np.ndarray

    def position_margin(self) -> np.ndarray:
        """Per joint, 100 (1 − the largest |q_d − c| / (half the limit span)) [%], c the middle of the limits:
        100 % at the middle all along, 0 % touching a limit, negative beyond; NaN without limits."""
        centre, half = 0.5 * (self.upper + self.lower), 0.5 * (self.upper - self.lower)
        reach = np.maximum(np.abs(self.low - centre), np.abs(self.high - centre))
        return 100.0 * (1.0 - reach / half)

    def velocity_margin(self) -> np.ndarray:
        """Per joint, 100 (1 − peak |q̇_d| / velocity limit) [%]; negative beyond the limit, NaN without one."""
        return 100.0 * (1.0 - self.speed / self.velocity_limit)

    def torque_margin(self) -> np.ndarray:
        """Per joint, 100 (1 − peak |τ_rigid + J q̈_d| / effort limit) [%]; negative beyond, NaN without a limit."""
        return 100.0 * (1.0 - self.torque / self.effort_limit)

    def violations(self) -> list[str]:
        """One line per joint and kind of limit the reference breaks, with the figures (no prefix)."""
        lines = []
        for j, name in enumerate(self.joint_names):
            unit, effort = self.units[j]
            if np.isfinite(self.exit_time[j]):
                lines.append(f"joint '{name}' moves over [{self.low[j]:.4g}, {self.high[j]:.4g}], outside its URDF "
                             f"limits [{self.lower[j]:.4g}, {self.upper[j]:.4g}] "
                             f"(first at t = {self.exit_time[j]:.3g} s)")
            if self.speed[j] > self.velocity_limit[j] * (1 + RTOL):
                lines.append(f"joint '{name}' moves at {self.speed[j]:.4g} {unit}/s at t = {self.speed_time[j]:.3g} s, "
                             f"above its URDF velocity limit {self.velocity_limit[j]:.4g} {unit}/s")
            if self.torque[j] > self.effort_limit[j] * (1 + RTOL):
                lines.append(f"joint '{name}' needs {self.torque[j]:.4g} {effort} at t = {self.torque_time[j]:.3g} s "
                             f"(rigid inverse dynamics along q_d plus J ddq_d), above its URDF effort limit "
                             f"{self.effort_limit[j]:.4g} {effort}")
        return lines

    @property
    def feasible(self) -> bool:
        """No limit is broken."""
        return not self.violations()


def check_reference(rigid: RigidModel, reference: Reference, duration: float,
                    motor_inertia: np.ndarray | None = None, samples: int = SAMPLES) -> Feasibility:
    """Sample ``reference`` over [0, duration] [s] and compare it with ``rigid``'s URDF limits.

    Args:
        rigid: the arm.
        reference: any desired trajectory (``on_grid`` is all that is used).
        duration: the span to check [s].
        motor_inertia: J per joint [kg.m^2] of the motor torque estimate τ_rigid + J q̈_d (None: 0).
        samples: evenly spaced times (the reference's ``breaks`` are added).
    """
    t = sample_times(reference, duration, samples)
    q, dq, ddq = (np.asarray(x, dtype=float).reshape(len(t), rigid.n) for x in reference.on_grid(t))
    tau = np.array([rigid.inverse_dynamics(*row) for row in zip(q, dq, ddq)]).reshape(len(t), rigid.n)
    J = np.zeros(rigid.n) if motor_inertia is None else np.asarray(motor_inertia, dtype=float)
    u = tau + J * ddq

    lower, upper = rigid.stated_position_limits()
    outside = (q < lower - 1e-9) | (q > upper + 1e-9)  # NaN limits compare False: never outside
    exit_time = np.where(outside.any(axis=0), t[np.argmax(outside, axis=0)], np.nan)

    def peak(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The peak |x| per joint and the first time it is reached (to rounding: a sinusoid repeats its peak)."""
        magnitude = np.abs(x)
        top = magnitude.max(axis=0)
        return top, t[np.argmax(magnitude >= top * (1 - RTOL), axis=0)]

    speed, speed_time = peak(dq)
    rigid_torque, rigid_torque_time = peak(tau)
    torque, torque_time = peak(u)
    return Feasibility(
        joint_names=tuple(rigid.joint_names), units=rigid.joint_units(), duration=float(duration), samples=len(t),
        low=q.min(axis=0), high=q.max(axis=0), lower=lower, upper=upper, exit_time=exit_time,
        speed=speed, speed_time=speed_time, velocity_limit=rigid.velocity_limits(),
        rigid_torque=rigid_torque, rigid_torque_time=rigid_torque_time, torque=torque, torque_time=torque_time,
        effort_limit=rigid.effort_limits(),
    )


def warn_infeasible(feasibility: Feasibility, prefix: str) -> None:
    """Issue each violation as one ``FjdscWarning``, ``prefix: line`` (e.g. ``"ur5_fj: reference"``)."""
    for line in feasibility.violations():
        warnings.warn(f"{prefix}: {line}", FjdscWarning, stacklevel=3)
