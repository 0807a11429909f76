"""The flexible-joint plant of eqs. (1)-(2)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from fjdsc.errors import FjdscError
from fjdsc.model.rigid import RobotSpec, load_robot
from fjdsc.plant import FlexibleJointPlant


@pytest.fixture(scope="module")
def weightless_plant():
    """The paper's arm without gravity, K = 100 N.m/rad, J = 0.0197 kg.m^2."""
    return FlexibleJointPlant(load_robot(RobotSpec(name="two_link_fj", gravity=(0, 0, 0))), 100.0, 0.0197)


def test_energy_conserved_without_input(weightless_plant):
    """With u = 0, no gravity and no disturbance the total energy stays constant."""
    plant = weightless_plant
    x0 = np.array([0.3, -0.5, 1.0, 2.0, 0.6, -0.2, -1.0, 3.0])
    sol = solve_ivp(lambda t, x: plant.derivative(x, np.zeros(2)), (0, 1.0), x0, method="DOP853",
                    rtol=1e-11, atol=1e-12)
    energies = [plant.energy(x) for x in sol.y.T]
    assert np.ptp(energies) < 1e-7 * energies[0]


def test_energy_rate_is_input_power(weightless_plant, rng):
    """dE/dt equals the motor power q̇_mᵀu plus the link power q̇ᵀτ_ext."""
    plant = weightless_plant
    x = rng.uniform(-1, 1, 8)
    u, tau = rng.uniform(-5, 5, 2), rng.uniform(-5, 5, 2)
    dx = plant.derivative(x, u, tau)
    h = 1e-6
    rate = (plant.energy(x + h * dx) - plant.energy(x - h * dx)) / (2 * h)
    _, dq, _, dq_m = plant.split(x)
    assert rate == pytest.approx(dq_m @ u + dq @ tau, rel=1e-6)


def test_static_equilibrium_under_gravity(paper_arm):
    """At q_m = q + K⁻¹ G(q) and u = K(q_m − q) the arm does not move."""
    plant = FlexibleJointPlant(paper_arm, [100.0, 80.0], [0.0197, 0.02])
    q = np.array([0.4, -0.7])
    q_m = q + paper_arm.gravity(q) / plant.stiffness
    x = np.concatenate([q, np.zeros(2), q_m, np.zeros(2)])
    dx = plant.derivative(x, plant.spring_torque(q, q_m))
    np.testing.assert_allclose(dx, 0.0, atol=1e-12)


def test_motor_equation(paper_arm, rng):
    """J q̈_m + K(q_m − q) = u (eq. 2)."""
    plant = FlexibleJointPlant(paper_arm, 100.0, 0.0197)
    x, u = rng.uniform(-1, 1, 8), rng.uniform(-3, 3, 2)
    q, _, q_m, _ = plant.split(x)
    ddq_m = plant.derivative(x, u)[6:]
    np.testing.assert_allclose(plant.motor_inertia * ddq_m + plant.stiffness * (q_m - q), u)


@pytest.mark.parametrize("K, J, match", [
    ([100.0, -1.0], 0.02, "stiffness K must be positive"),
    (100.0, 0.0, "motor inertia J must be positive"),
    ([100.0, 100.0, 100.0], 0.02, "stiffness K must be a scalar or have 2 entries"),
    (float("nan"), 0.02, "stiffness K must be positive and finite"),
])
def test_bad_stiffness_or_inertia(paper_arm, K, J, match):
    """Non-positive, non-finite or wrongly sized K or J is rejected by name."""
    with pytest.raises(FjdscError, match=match):
        FlexibleJointPlant(paper_arm, K, J)


@pytest.mark.parametrize("K", ["stiff", [[100.0, 100.0]], [100.0, "x"], {"a": 1}, [[1.0], [2.0]]])
def test_stiffness_of_the_wrong_kind(paper_arm, K):
    """A stiffness that is not numbers, or nested, is a ConfigError carrying what was expected, not a ValueError."""
    from fjdsc.errors import ConfigError

    with pytest.raises(ConfigError, match="stiffness K must be") as info:
        FlexibleJointPlant(paper_arm, K, 0.02)
    assert "one per joint" in info.value.expected and "\n" not in str(info.value)
