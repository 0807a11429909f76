"""Feasibility before a run: q_d, q̇_d and the torque the reference needs against the UR5's URDF limits."""

from __future__ import annotations

import warnings

import numpy as np
import pinocchio as pin
import pytest

from fjdsc.config import load_experiment, parse_assignment
from fjdsc.errors import FjdscWarning
from fjdsc.experiment.build import build
from fjdsc.experiment.feasibility import check_reference, sample_times
from fjdsc.model.rigid import load_robot
from fjdsc.reference import Reference
from fjdsc.reference.piecewise import quintic_hermite
from fjdsc.reference.sinusoid import SinusoidReference

CONFIG = "arms/ur5_fj"
POSTURE = np.array([0.0, -1.2, 1.5, -1.9, -1.57, 0.0])  # configs/arms/ur5_fj.yaml's offset [rad]


@pytest.fixture(scope="module")
def ur5():
    return load_robot(load_experiment(CONFIG).robot)


def reference_warnings(*assignments: str) -> tuple[list[str], object]:
    """The reference's FjdscWarning lines of building the UR5 config with the assignments, and the setup."""
    overrides = parse_assignment(*assignments) if assignments else {}
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        setup = build(load_experiment(CONFIG, overrides))
    return [str(w.message) for w in caught if issubclass(w.category, FjdscWarning) and ": reference: " in
            str(w.message)], setup


def sinusoid(amplitude: float, frequency: float, offset=POSTURE) -> SinusoidReference:
    n = len(offset)
    return SinusoidReference(np.full(n, amplitude), np.full(n, frequency), np.full(n, -np.pi / 2), np.asarray(offset))


def test_the_bundled_config_is_within_every_limit():
    """The UR5's bundled config (0.3 rad at 0.5 Hz) warns nothing, and its margins are all positive."""
    lines, setup = reference_warnings()
    f = setup.feasibility
    assert lines == [] and f.feasible
    assert np.all(f.position_margin() > 0) and np.all(f.velocity_margin() > 0) and np.all(f.torque_margin() > 0)
    np.testing.assert_allclose(f.speed, 0.3 * np.pi, rtol=1e-5)  # a ω at the sinusoid's zero crossings


def test_position_beyond_a_limit_warns_the_range_and_the_limit():
    """The elbow (URDF ±π) moved about 3 rad by 0.3 leaves its range: one line with the range, limits and time."""
    offset = POSTURE.copy()
    offset[2] = 3.0
    lines, _ = reference_warnings(f"reference.offset={[float(x) for x in offset]}")
    elbow = [line for line in lines if "'elbow_joint'" in line]
    assert len(elbow) == 1
    assert ("joint 'elbow_joint' moves over [2.7, 3.3], outside its URDF limits [-3.142, 3.142] (first at t = "
            in elbow[0])


def test_a_fast_heavy_sinusoid_breaks_velocity_and_effort_limits():
    """0.3 rad at 2 Hz: 3.77 rad/s on every joint (limits 3.15 and 3.2), and the shoulder lift needs more than
    its 150 N.m; one line per joint and kind."""
    lines, setup = reference_warnings("reference.frequency=2.0")
    speed = [line for line in lines if "velocity limit" in line]
    assert len(speed) == 6
    assert "joint 'shoulder_pan_joint' moves at 3.77 rad/s at t = 0.124 s, above its URDF velocity limit 3.15 rad/s" \
        in speed[0]
    effort = [line for line in lines if "effort limit" in line]
    assert any(line.split(": reference: ")[1].startswith("joint 'shoulder_lift_joint' needs 188.5 N.m at t = 0.25 s")
               and line.endswith("above its URDF effort limit 150 N.m") for line in effort), effort
    assert len(effort) == len({line.split("'")[1] for line in effort})  # one line per joint
    f = setup.feasibility
    assert not f.feasible and f.torque_margin()[1] < 0 and f.velocity_margin()[0] < 0


def test_the_torque_is_rnea_plus_j_ddq_at_its_peak(ur5):
    """The peak torque and its time are those of |RNEA(q_d, q̇_d, q̈_d) + J q̈_d| computed here with Pinocchio."""
    J = np.array([0.2, 0.2, 0.2, 0.05, 0.05, 0.05])
    reference = sinusoid(0.3, 2.0)
    f = check_reference(ur5, reference, 1.0, J)
    t = sample_times(reference, 1.0)
    q, dq, ddq = reference.on_grid(t)
    data = ur5.model.createData()
    u = np.array([pin.rnea(ur5.model, data, *row) for row in zip(q, dq, ddq)]) + J * ddq
    np.testing.assert_allclose(f.torque, np.abs(u).max(axis=0), rtol=1e-12)
    np.testing.assert_allclose(f.rigid_torque, np.abs(u - J * ddq).max(axis=0), rtol=1e-12)
    j = 1
    k = int(np.searchsorted(t, f.torque_time[j]))
    assert abs(u[k, j]) == pytest.approx(f.torque[j], rel=1e-9)
    assert np.all(f.torque >= f.rigid_torque - np.abs(J * ddq).max(axis=0))


class ConstantSpeed(Reference):
    """q_d = q0 + v t on every joint: a reference type that implements nothing but ``sample``."""

    def __init__(self, q0: np.ndarray, speed: float) -> None:
        self.q0, self.speed, self.n = q0, speed, len(q0)

    def sample(self, t, ops=None):
        return self.q0 + self.speed * t, np.full(self.n, self.speed), np.zeros(self.n)


def test_any_reference_subclass_is_checked(ur5):
    """A Reference subclass with only ``sample`` is checked like a bundled type: 4 rad/s breaks every velocity
    limit, and over 1.5 s the elbow (±π) leaves its range at t = (π − 1.5) / 4 s, the others (±2π) stay."""
    f = check_reference(ur5, ConstantSpeed(POSTURE, 4.0), 1.5)
    np.testing.assert_allclose(f.speed, 4.0)
    lines = f.violations()
    assert sum("velocity limit" in line for line in lines) == 6
    assert [line.split("'")[1] for line in lines if "outside its URDF limits" in line] == ["elbow_joint"]
    assert f.exit_time[2] == pytest.approx((np.pi - 1.5) / 4.0, abs=1.5 / 2000)
    assert np.isnan(f.exit_time[0]) and np.isclose(f.high[0] - f.low[0], 6.0)
    assert f.position_margin()[2] < 0 < f.position_margin()[0]


def test_the_breaks_of_pieces_are_sampled(ur5):
    """A piecewise reference's breaks are among the times checked, so a peak at a join is not missed."""
    t = np.array([0.0, 0.3337, 1.0])
    q = np.vstack([POSTURE, POSTURE + 0.2, POSTURE])
    reference = quintic_hermite(t, q, np.zeros_like(q), np.zeros_like(q))
    times = sample_times(reference, 1.0)
    assert 0.3337 in times and np.all(np.diff(times) > 0)
    f = check_reference(ur5, reference, 1.0)
    np.testing.assert_allclose(f.high, POSTURE + 0.2, atol=1e-12)
