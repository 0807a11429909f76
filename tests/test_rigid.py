"""The rigid model: Slotine-Li regressor, inertia, Coriolis and gravity from Pinocchio."""

from __future__ import annotations

import os

import numpy as np
import pytest

ARMS = ["paper", "ur5", "panda"]


@pytest.mark.parametrize("name", ARMS)
def test_regressor_equals_crba_coriolis_gravity(arms, rng, name):
    """Y(q, q̇, v, a) θ equals D(q) a + C(q, q̇) v + G(q) on random states."""
    arm = arms[name]
    theta = arm.standard_parameters()
    for _ in range(20):
        q, dq, v, a = (rng.uniform(-2, 2, arm.n) for _ in range(4))
        expected = arm.inertia(q) @ a + arm.coriolis(q, dq) @ v + arm.gravity(q)
        np.testing.assert_allclose(arm.regressor(q, dq, v, a) @ theta, expected, rtol=1e-10, atol=1e-10)


@pytest.mark.parametrize("name", ARMS)
def test_regressor_with_v_equal_dq_is_rnea(arms, rng, name):
    """With v = q̇ and a = q̈ the regressor gives inverse dynamics (RNEA)."""
    arm = arms[name]
    q, dq, ddq = (rng.uniform(-2, 2, arm.n) for _ in range(3))
    tau = arm.regressor(q, dq, dq, ddq) @ arm.standard_parameters()
    np.testing.assert_allclose(tau, arm.inverse_dynamics(q, dq, ddq), rtol=1e-10, atol=1e-10)


@pytest.mark.parametrize("name", ARMS)
def test_inertia_symmetric_positive_and_skew_property(arms, rng, name):
    """D(q) is symmetric positive definite and Ḋ − 2C is skew-symmetric (P1, P3)."""
    arm = arms[name]
    q, dq = rng.uniform(-2, 2, arm.n), rng.uniform(-2, 2, arm.n)
    D = arm.inertia(q)
    np.testing.assert_allclose(D, D.T)
    assert np.all(np.linalg.eigvalsh(D) > 0)
    h = 1e-6
    D_dot = (arm.inertia(q + h * dq) - arm.inertia(q - h * dq)) / (2 * h)
    N = D_dot - 2 * arm.coriolis(q, dq)
    np.testing.assert_allclose(N + N.T, 0.0, atol=1e-6)


def test_forward_dynamics_inverts_inverse_dynamics(paper_arm, rng):
    """ABA and RNEA are inverse maps: aba(q, q̇, rnea(q, q̇, q̈)) = q̈."""
    q, dq, ddq = (rng.uniform(-2, 2, 2) for _ in range(3))
    tau = paper_arm.inverse_dynamics(q, dq, ddq)
    np.testing.assert_allclose(paper_arm.forward_dynamics(q, dq, tau), ddq, atol=1e-10)


def test_paper_arm_matches_its_link_data(paper_arm):
    """The bundled URDF carries the paper's masses, centres of mass and inertias."""
    m = paper_arm.model
    assert m.inertias[1].mass == pytest.approx(6.07)
    assert m.inertias[2].mass == pytest.approx(5.76)
    np.testing.assert_allclose(m.inertias[1].lever, [0.169, 0, 0.0026])
    np.testing.assert_allclose(m.inertias[2].lever, [0.162, 0, 0])
    np.testing.assert_allclose(m.inertias[1].inertia, [[0.0074, 0, -0.002], [0, 0.0718, 0], [-0.002, 0, 0.0742]])
    np.testing.assert_allclose(m.inertias[2].inertia, np.diag([0.0065, 0.0654, 0.0685]))
    np.testing.assert_allclose(m.jointPlacements[1].translation, [0, 0, 0.055])
    np.testing.assert_allclose(m.jointPlacements[2].translation, [0.3, 0, 0.06])
    np.testing.assert_allclose(m.gravity.linear, [0, -9.8, 0])
    for j in (1, 2):
        assert m.joints[j].shortname() == "JointModelRZ"


def test_locked_fingers_leave_seven_joints(arms):
    """Locking Panda's fingers leaves its seven arm joints, in order."""
    assert arms["panda"].joint_names == tuple(f"panda_joint{i}" for i in range(1, 8))
    assert arms["ur5"].n == 6


def test_armature_is_zero(arms):
    """Motor inertia lives in the plant's J: the rigid model has no armature."""
    for arm in arms.values():
        assert np.all(np.asarray(arm.model.armature) == 0)


def test_visual_model_of_mesh_arm_resolves_meshes(arms):
    """UR5's visual geometry loads with its package:// meshes resolved to files."""
    geom = arms["ur5"].visual_model()
    files = [g.meshPath for g in geom.geometryObjects if g.meshPath]
    assert files and all(os.path.isfile(f) for f in files)


def test_paper_arm_dynamics_match_closed_form(paper_arm, rng):
    """D(q) and G(q) of the bundled arm equal the planar two-link formulas from the paper's data."""
    m1, m2, r1, r2, l1, g = 6.07, 5.76, 0.169, 0.162, 0.3, 9.8
    I1, I2 = 0.0742 + m1 * r1**2, 0.0685 + m2 * r2**2  # about the joint axes
    for _ in range(10):
        q = rng.uniform(-np.pi, np.pi, 2)
        c2 = np.cos(q[1])
        D = np.array([[I1 + I2 + m2 * l1**2 + 2 * m2 * l1 * r2 * c2, I2 + m2 * l1 * r2 * c2],
                      [I2 + m2 * l1 * r2 * c2, I2]])
        G = g * np.array([m1 * r1 * np.cos(q[0]) + m2 * (l1 * np.cos(q[0]) + r2 * np.cos(q[0] + q[1])),
                          m2 * r2 * np.cos(q[0] + q[1])])
        np.testing.assert_allclose(paper_arm.inertia(q), D, rtol=1e-12)
        np.testing.assert_allclose(paper_arm.gravity(q), G, rtol=1e-12, atol=1e-12)
