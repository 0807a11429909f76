"""Base (minimal) parameters by Gautier's QR method."""

from __future__ import annotations

import numpy as np
import pytest

from fjdsc.model.base_parameters import compute_base_parameters


@pytest.mark.parametrize("name, count", [("paper", 6), ("ur5", 36), ("panda", 43)])
def test_base_parameter_count(base_sets, name, count):
    """The base set has 6 (paper arm), 36 (UR5) and 43 (Panda, fingers locked) parameters."""
    assert base_sets[name].count == count


@pytest.mark.parametrize("name", ["paper", "ur5", "panda"])
def test_base_regressor_reproduces_full_regressor(arms, base_sets, rng, name):
    """Y_b β equals Y θ on random states never used to find the base set."""
    arm, base = arms[name], base_sets[name]
    theta = arm.standard_parameters()
    for _ in range(10):
        q, dq, v, a = (rng.uniform(-3, 3, arm.n) for _ in range(4))
        Y = arm.regressor(q, dq, v, a)
        np.testing.assert_allclose(base.base_regressor(Y) @ base.nominal, Y @ theta, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("name", ["paper", "ur5", "panda"])
def test_base_columns_identifiable(arms, base_sets, rng, name):
    """The base regressor stacked over random states has full column rank (β is identifiable)."""
    arm, base = arms[name], base_sets[name]
    rows = [base.base_regressor(arm.regressor(*(rng.uniform(-3, 3, arm.n) for _ in range(4))))
            for _ in range(40 * arm.n)]
    assert np.linalg.matrix_rank(np.vstack(rows)) == base.count


@pytest.mark.parametrize("name", ["paper", "ur5"])
def test_beta_is_linear_in_standard_parameters(arms, base_sets, rng, name):
    """β(θ) = θ_b + K_d θ_d reproduces Y θ for any θ, not just the URDF's."""
    arm, base = arms[name], base_sets[name]
    theta = rng.standard_normal(arm.n_standard_parameters)
    q, dq, v, a = (rng.uniform(-3, 3, arm.n) for _ in range(4))
    Y = arm.regressor(q, dq, v, a)
    np.testing.assert_allclose(base.base_regressor(Y) @ base.from_standard(theta), Y @ theta, rtol=1e-9, atol=1e-9)


def test_paper_arm_base_set_is_the_papers(base_sets):
    """The paper arm's base set is (mx1 + 0.3 m2, my1, Izz1 + 0.09 m2, mx2, my2, Izz2), in the paper's order."""
    assert base_sets["paper"].expressions() == ["mx1 + 0.3*m2", "my1", "Izz1 + 0.09*m2", "mx2", "my2", "Izz2"]


def test_paper_arm_beta_matches_paper_theta1(base_sets):
    """β matches the paper's θ1 = (2.84, 0, 0.766, 0.9331, 0, 0.2197) where the paper's link data agree."""
    beta = base_sets["paper"].nominal
    np.testing.assert_allclose(beta[1:], [0.0, 0.766, 0.9331, 0.0, 0.2197], atol=6e-4)
    # The paper prints 2.84 for the first entry; its own data give m1 p_c1x + 0.3 m2.
    assert beta[0] == pytest.approx(6.07 * 0.169 + 0.3 * 5.76, rel=1e-12)


def test_base_set_does_not_depend_on_seed(paper_arm):
    """Two seeds give the same base columns and β (to round-off)."""
    a, b = compute_base_parameters(paper_arm, seed=1), compute_base_parameters(paper_arm, seed=2)
    np.testing.assert_array_equal(a.columns, b.columns)
    np.testing.assert_allclose(a.nominal, b.nominal, atol=1e-10)


def _double_pendulum():
    from fjdsc.model.rigid import RobotSpec, load_robot

    return load_robot(RobotSpec(name="double_pendulum"))


def test_joint_without_range_warns_naming_file_and_joint():
    """double_pendulum's joints have the range [0, 0]: one FjdscWarning per joint names the file and the joint."""
    from fjdsc.errors import FjdscWarning

    with pytest.warns(FjdscWarning) as record:
        _double_pendulum()
    messages = [str(w.message) for w in record if issubclass(w.category, FjdscWarning)]
    assert len(messages) == 2
    for joint, message in zip(("joint1", "joint2"), messages):
        assert "double_pendulum.urdf" in message and f"joint '{joint}'" in message and "\n" not in message


def test_joint_without_limit_element_warns(tmp_path):
    """A revolute joint with no <limit> at all is warned about and taken as unbounded."""
    from fjdsc.errors import FjdscWarning
    from fjdsc.model.rigid import RobotSpec, load_robot

    path = tmp_path / "nolimit.urdf"
    path.write_text('<robot name="a"><link name="b"/><link name="l"><inertial><origin xyz="0.1 0 0"/>'
                    '<mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>'
                    '</inertial></link><joint name="hinge" type="revolute"><parent link="b"/><child link="l"/>'
                    '<axis xyz="0 0 1"/></joint></robot>')
    with pytest.warns(FjdscWarning, match=r"nolimit.urdf: joint 'hinge' \(revolute\) has no <limit>"):
        arm = load_robot(RobotSpec(urdf=str(path)))
    lower, upper = arm.position_limits()
    assert lower[0] < -1e3 and upper[0] > 1e3


def test_double_pendulum_has_six_base_parameters_and_right_gravity(rng):
    """Whatever its [0, 0] limits say, double_pendulum gets its 6 base parameters and Y_b β = G(q) everywhere."""
    with pytest.warns():
        arm = _double_pendulum()
    base = compute_base_parameters(arm)
    assert base.count == 6
    zero = np.zeros(2)
    for _ in range(20):
        q = rng.uniform(-np.pi, np.pi, 2)
        G_base = base.base_regressor(arm.regressor(q, zero, zero, zero)) @ base.nominal
        np.testing.assert_allclose(G_base, arm.gravity(q), rtol=1e-10, atol=1e-12)


def test_narrow_limits_do_not_change_the_base_set(tmp_path, paper_arm):
    """The paper arm with joint ranges of 1e-3 rad has the same base set: identification ignores the limits."""
    from fjdsc.model.rigid import RobotSpec, load_robot

    text = paper_arm.urdf.path.read_text().replace('lower="-6.2832" upper="6.2832"', 'lower="0.3" upper="0.301"')
    assert 'upper="0.301"' in text
    path = tmp_path / "narrow.urdf"
    path.write_text(text)
    narrow = compute_base_parameters(load_robot(RobotSpec(urdf=str(path), gravity=(0.0, -9.8, 0.0))))
    wide = compute_base_parameters(paper_arm)
    np.testing.assert_array_equal(narrow.columns, wide.columns)
    np.testing.assert_allclose(narrow.nominal, wide.nominal, rtol=1e-9)


def test_one_dof_and_prismatic_base_sets(tmp_path, rng):
    """A 1-DoF revolute arm across gravity has 3 base parameters (Izz about the joint, mx, my), a slide along
    gravity 1 (its mass); both reproduce inverse dynamics."""
    from fjdsc.model.rigid import RobotSpec, load_robot

    link = ('<link name="l"><inertial><origin xyz="0.2 0.05 0"/><mass value="2"/><inertia ixx="0.01" ixy="0" '
            'ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>')
    for jtype, axis, count in (("revolute", "0 0 1", 3), ("prismatic", "0 1 0", 1)):
        path = tmp_path / f"{jtype}.urdf"
        path.write_text(f'<robot name="a"><link name="b"/>{link}<joint name="j" type="{jtype}"><parent link="b"/>'
                        f'<child link="l"/><axis xyz="{axis}"/><limit lower="-1" upper="1" effort="1" velocity="1"/>'
                        '</joint></robot>')
        arm = load_robot(RobotSpec(urdf=str(path), gravity=(0.0, -9.81, 0.0)))
        base = compute_base_parameters(arm)
        assert base.count == count, base.expressions()
        for _ in range(5):
            q, dq, ddq = (rng.uniform(-1, 1, 1) for _ in range(3))
            np.testing.assert_allclose(base.base_regressor(arm.regressor(q, dq, dq, ddq)) @ base.nominal,
                                       arm.inverse_dynamics(q, dq, ddq), rtol=1e-10, atol=1e-12)
