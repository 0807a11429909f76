"""A frame's Cartesian path in time: waypoints or a circle, turned into poses at the IK's sample times.

Both paths are C² in time and start and end at rest (zero linear and angular velocity and acceleration):

- waypoints (times t_k, positions p_k, rotations R_k): one quintic spline (``scipy make_interp_spline``,
  k = 5) through [p_k, ρ_k] with zero first and second derivatives at both ends, where
  ρ_k is a rotation vector of R_k relative to the first orientation (exp ρ_k = R_0ᵀ R_k), and
  R(t) = R_0 exp(ρ(t)) (ρ_k unwrapped so that each waypoint's orientation is reached the short way from the
  one before it; one within 0.06° of 180° from the one before, whose short way is ambiguous, is refused);
- a circle (center c, radius r, unit normal n, period T, turns k, ramp T_r):
  p(t) = c + r (cos φ(t) u + sin φ(t) v), v = n × u, with the angle φ(t) at the constant rate
  ω = 2π/T between a smooth start and stop: φ̇ rises from 0 to ω over [0, T_r] by the quintic smoothstep
  w(t/T_r), holds, and falls back to 0 over the last T_r, so that the path lasts k·T + T_r and turns k times.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

#: Largest rotation of a waypoint's orientation from the one before it [rad] (the short way is ambiguous at π).
MAX_ROTATION = np.pi - 1e-3


def rotation_matrix(entry: tuple[float, ...]) -> np.ndarray:
    """An orientation: [roll, pitch, yaw] [rad] (R = Rz(yaw) Ry(pitch) Rx(roll), ROS's convention) or a
    quaternion [x, y, z, w] (normalised).

    Raises:
        ValueError: not 3 or 4 numbers, or a quaternion of norm near 0.
    """
    values = np.asarray(entry, dtype=float)
    if values.shape == (3,):
        return pin.rpy.rpyToMatrix(*values)
    if values.shape == (4,):
        norm = float(np.linalg.norm(values))
        if norm < 1e-6:
            raise ValueError("a quaternion [x, y, z, w] of norm 0")
        x, y, z, w = values / norm
        return pin.Quaternion(w, x, y, z).toRotationMatrix()
    raise ValueError(f"expected [roll, pitch, yaw] [rad] or a quaternion [x, y, z, w], got {len(values)} numbers")


@dataclass(frozen=True)
class PoseSamples:
    """The target poses at the IK's sample times.

    Attributes:
        times: (N,) [s], increasing.
        positions: (N, 3) [m] in the base frame.
        rotations: (N, 3, 3), frame to base.
    """

    times: np.ndarray
    positions: np.ndarray
    rotations: np.ndarray

    def pose(self, i: int) -> pin.SE3:
        """The i-th target pose, frame to base."""
        return pin.SE3(self.rotations[i], self.positions[i])

    def quaternions(self) -> np.ndarray:
        """(N, 4) the orientations as quaternions [x, y, z, w]."""
        return np.array([pin.Quaternion(R).coeffs() for R in self.rotations])


def sample_times(start: float, end: float, rate: float) -> np.ndarray:
    """At least ``rate`` samples per second over [start, end] [s], both ends included, evenly spaced."""
    count = max(2, int(np.ceil((end - start) * rate - 1e-9)) + 1)
    return np.linspace(start, end, count)


def waypoint_rotation_vectors(rotations: np.ndarray) -> np.ndarray:
    """(m, 3) ρ_k with R_0 exp(ρ_k) = R_k [rad], unwrapped: of the vectors a(θ + 2πj) that give R_k (a, θ the
    axis and angle of log(R_0ᵀ R_k)), the one nearest ρ_{k−1}, so that the path turns from each waypoint to the
    next the short way and a turn about one axis may go past 180° over several waypoints.

    Raises:
        ValueError: naming the waypoint (from 1) turned by more than ``MAX_ROTATION`` from the one before it
            (the short way is ambiguous).
    """
    rho = np.zeros((len(rotations), 3))
    for k in range(1, len(rotations)):
        step = float(np.linalg.norm(pin.log3(rotations[k - 1].T @ rotations[k])))
        if step > MAX_ROTATION:
            raise ValueError(f"{k + 1} of {len(rotations)}: its orientation is {np.degrees(step):.1f}° from the one "
                             "before it: the short way is ambiguous (add a waypoint between them)")
        principal = pin.log3(rotations[0].T @ rotations[k])
        angle = float(np.linalg.norm(principal))
        axis = principal / angle if angle > 1e-12 else np.zeros(3)
        candidates = [axis * (angle + 2.0 * np.pi * j) for j in range(-3, 4)] if angle > 1e-12 else [principal]
        rho[k] = min(candidates, key=lambda c: float(np.linalg.norm(c - rho[k - 1])))
    return rho


def waypoint_path(times: np.ndarray, positions: np.ndarray, rotations: np.ndarray, rate: float) -> PoseSamples:
    """The quintic spline through the waypoints, at rest at both ends, sampled at ``rate`` [Hz].

    Args:
        times: (m,) strictly increasing [s], m >= 2.
        positions: (m, 3) [m].
        rotations: (m, 3, 3).
        rate: samples per second [Hz].

    Raises:
        ValueError: as ``waypoint_rotation_vectors``.
    """
    from scipy.interpolate import make_interp_spline

    rho = waypoint_rotation_vectors(rotations)
    rest = [(1, np.zeros(6)), (2, np.zeros(6))]
    spline = make_interp_spline(times, np.hstack([positions, rho]), k=5, bc_type=(rest, rest))
    t = with_waypoints(sample_times(float(times[0]), float(times[-1]), rate), times)
    values = spline(t)
    values[np.searchsorted(t, times)] = np.hstack([positions, rho])  # exactly at the waypoints
    R = np.array([rotations[0] @ pin.exp3(r) for r in values[:, 3:]])
    return PoseSamples(t, values[:, :3], R)


def with_waypoints(grid: np.ndarray, times: np.ndarray) -> np.ndarray:
    """The grid with every waypoint time in it, the grid's times nearer than half a spacing to one left out
    (so that samples stay between half and 1.5 times the spacing apart)."""
    spacing = (grid[-1] - grid[0]) / max(len(grid) - 1, 1)
    near = np.min(np.abs(grid[:, None] - times[None, :]), axis=1) < 0.5 * spacing
    return np.union1d(grid[~near], times)


@dataclass(frozen=True)
class Circle:
    """A circle drawn k times at a constant rate between a smooth start and stop (see the module).

    Attributes:
        center: [m] in the base frame.
        radius: r [m].
        normal: unit normal of the circle's plane (the sense of turning: right-handed about it).
        start_direction: unit vector u in the plane from the center to the first point.
        period: T [s] of one turn at the constant rate.
        turns: k.
        ramp: T_r [s] of the start and of the stop, <= k·T.
    """

    center: np.ndarray
    radius: float
    normal: np.ndarray
    start_direction: np.ndarray
    period: float
    turns: float
    ramp: float

    @property
    def duration(self) -> float:
        """k·T + T_r [s]: the time the path takes, start and stop included."""
        return self.turns * self.period + self.ramp

    def angle(self, t: np.ndarray) -> np.ndarray:
        """φ(t) [rad]: ω T_r W(t/T_r) on the ramp up, ω (t − T_r/2) between, mirrored at the end, with
        W(x) = ∫₀ˣ w = 5x⁴/2 − 3x⁵ + x⁶ the integral of the quintic smoothstep (W(1) = 1/2)."""
        omega, ramp, total = 2.0 * np.pi / self.period, self.ramp, self.duration
        t = np.clip(np.asarray(t, dtype=float), 0.0, total)
        if ramp <= 0.0:
            return omega * t

        def integral(x: np.ndarray) -> np.ndarray:
            x = np.clip(x, 0.0, 1.0)
            return x**4 * (2.5 + x * (-3.0 + x))

        up = omega * ramp * integral(t / ramp)
        end = omega * (total - ramp) - omega * ramp * integral((total - t) / ramp)
        middle = omega * (t - 0.5 * ramp)
        return np.where(t < ramp, up, np.where(t > total - ramp, end, middle))

    def sample(self, rotation: np.ndarray, rate: float) -> PoseSamples:
        """The circle's poses at ``rate`` [Hz], the frame held at ``rotation``."""
        t = sample_times(0.0, self.duration, rate)
        phi = self.angle(t)[:, None]
        v = np.cross(self.normal, self.start_direction)
        p = self.center + self.radius * (np.cos(phi) * self.start_direction + np.sin(phi) * v)
        return PoseSamples(t, p, np.repeat(rotation[None], len(t), axis=0))


def plane_direction(normal: np.ndarray, toward: np.ndarray | None = None) -> np.ndarray:
    """A unit vector of the plane normal to ``normal``: ``toward`` projected onto it when that is not ~0,
    else the base x axis projected (the y axis when the normal is along x)."""
    for candidate in ([] if toward is None else [toward]) + [np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])]:
        u = candidate - normal * float(normal @ candidate)
        if np.linalg.norm(u) > 1e-6 * max(1.0, float(np.linalg.norm(candidate))):
            return u / np.linalg.norm(u)
    raise ValueError("no direction in the plane")  # unreachable: x and y are not both along a unit normal
