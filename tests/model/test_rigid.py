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


ONE_LINK = """<?xml version="1.0"?><robot name="one"><link name="base"/>
<link name="l1"><inertial><origin xyz="0.2 0.05 0"/><mass value="1.5"/>
<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
<joint name="j1" type="{jtype}"><parent link="base"/><child link="l1"/><axis xyz="{axis}"/>
<limit lower="-1" upper="1" effort="20" velocity="2"/></joint></robot>"""


@pytest.fixture(params=[("revolute", "0 0 1"), ("prismatic", "1 0 0"), ("continuous", "0 1 0")], ids=str)
def one_link(request, tmp_path):
    """A 1-DoF arm (revolute, prismatic or continuous joint) under gravity along -y."""
    from fjdsc.model.rigid import RobotSpec, load_robot

    path = tmp_path / "one.urdf"
    path.write_text(ONE_LINK.format(jtype=request.param[0], axis=request.param[1]))
    return load_robot(RobotSpec(urdf=str(path), gravity=(0.0, -9.81, 0.0)))


def test_one_dof_shapes(one_link, rng):
    """For n = 1 every method returns (n,) vectors and (n, m) matrices, and the regressor identity holds."""
    arm = one_link
    q, dq, v, a = (rng.uniform(-1, 1, 1) for _ in range(4))
    assert arm.inertia(q).shape == (1, 1) and arm.coriolis(q, dq).shape == (1, 1)
    for vector in (arm.gravity(q), arm.forward_dynamics(q, dq, a), arm.inverse_dynamics(q, dq, a),
                   arm.effort_limits(), *arm.position_limits(), *arm.excitation_ranges()):
        assert vector.shape == (1,)
    Y = arm.regressor(q, dq, v, a)
    assert Y.shape == (1, 10) and arm.regressor_halves(q, dq, v, a).shape == (1, 10)
    expected = arm.inertia(q) @ a + arm.coriolis(q, dq) @ v + arm.gravity(q)
    np.testing.assert_allclose(Y @ arm.standard_parameters(), expected, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(arm.forward_dynamics(q, dq, arm.inverse_dynamics(q, dq, a)), a, atol=1e-12)


def test_joint_kinds_and_units(one_link, arms):
    """Revolute (and continuous) joints are in rad and N.m, prismatic joints in m and N."""
    kind = "prismatic" if one_link.model.joints[1].shortname().startswith("JointModelP") else "revolute"
    assert one_link.joint_kinds() == (kind,)
    assert one_link.joint_units() == ((("m", "N"),) if kind == "prismatic" else (("rad", "N.m"),))
    assert arms["ur5"].joint_units() == (("rad", "N.m"),) * 6


def test_prismatic_excitation_covers_limits_and_arm_size(tmp_path):
    """A prismatic joint is sampled over at least ±(the arm's size) and over its stated range, widened."""
    from fjdsc.model.rigid import RobotSpec, load_robot

    path = tmp_path / "slide.urdf"
    path.write_text(ONE_LINK.format(jtype="prismatic", axis="1 0 0").replace('lower="-1" upper="1"',
                                                                             'lower="0" upper="3"'))
    lower, upper = load_robot(RobotSpec(urdf=str(path))).excitation_ranges()
    assert lower[0] <= -0.1 and upper[0] >= 3.0


def test_native_output_silenced_restores_descriptors(capfd):
    """C-level writes to fds 1 and 2 vanish inside the silencer; the fds work again after, even after an error."""
    import ctypes

    from fjdsc.model.rigid import native_output_silenced

    libc = ctypes.CDLL(None)
    with native_output_silenced():
        os.write(1, b"hidden-out\n")
        os.write(2, b"hidden-err\n")
        libc.printf(b"hidden-printf\n")  # C stdio, buffered: flushed before the fds come back
    with pytest.raises(ZeroDivisionError):
        with native_output_silenced():
            os.write(2, b"hidden-too\n")
            _ = 1 / 0
    os.write(1, b"shown-out\n")
    os.write(2, b"shown-err\n")
    out, err = capfd.readouterr()
    assert "hidden" not in out + err
    assert "shown-out" in out and "shown-err" in err


def test_pinocchio_failure_prints_nothing(tmp_path, capfd, monkeypatch):
    """When Pinocchio's parser fails, only fjdsc's one-line error is left: nothing on stdout or stderr."""
    import pinocchio

    from fjdsc.errors import RobotModelError
    from fjdsc.model import rigid

    def noisy_failure(xml):
        os.write(1, b"pinocchio noise\n")
        os.write(2, b"pinocchio error noise\n")
        raise ValueError("parse\nfailed")

    monkeypatch.setattr(pinocchio, "buildModelFromXML", noisy_failure)
    path = tmp_path / "one.urdf"
    path.write_text(ONE_LINK.format(jtype="revolute", axis="0 0 1"))
    with pytest.raises(RobotModelError, match="Pinocchio could not build the model: parse failed$"):
        rigid.load_robot(rigid.RobotSpec(urdf=str(path)))
    out, err = capfd.readouterr()
    assert out == "" and err == ""


@pytest.mark.parametrize("content", [b"", b"solid x\n", bytes(range(256)) * 8], ids=["empty", "truncated", "garbage"])
def test_corrupt_mesh_is_one_viewer_error(tmp_path, content, capfd):
    """A corrupt mesh file loads the dynamics (meshes are only drawn) but the visual model is one ViewerError line."""
    from fjdsc.errors import ViewerError
    from fjdsc.model.rigid import RobotSpec, load_robot

    (tmp_path / "l1.stl").write_bytes(content)
    path = tmp_path / "one.urdf"
    path.write_text(ONE_LINK.format(jtype="revolute", axis="0 0 1").replace(
        "</inertial>", '</inertial><visual><geometry><mesh filename="l1.stl"/></geometry></visual>'))
    arm = load_robot(RobotSpec(urdf=str(path)))
    with pytest.raises(ViewerError, match="one.urdf: a visual mesh cannot be loaded") as info:
        arm.visual_model()
    assert "\n" not in str(info.value)
    assert capfd.readouterr() == ("", "")
