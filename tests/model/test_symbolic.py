"""The symbolic rigid dynamics (CasADi SX from the Pinocchio model) against Pinocchio itself."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pinocchio as pin
import pytest

from fjdsc.model.base_parameters import compute_base_parameters
from fjdsc.model.rigid import RobotSpec, load_robot
from fjdsc.model.symbolic import SymbolicRigidModel

_LINK = """  <link name="{name}"><inertial><origin xyz="{c}" rpy="0.1 -0.2 0.3"/><mass value="{m}"/>
    <inertia ixx="{i}" ixy="0.001" ixz="-0.002" iyy="{i2}" iyz="0.0015" izz="{i3}"/></inertial></link>
"""
_JOINT = """  <joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>
    <origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>{limit}</joint>
"""
_LIMIT = '<limit lower="-1" upper="1" effort="10" velocity="1"/>'


def _tree_urdf() -> str:
    """A branching arm: a revolute base, then a prismatic and a revolute branch (skewed axis), and a continuous tip."""
    links = [("base", "0 0 0", 1.0), ("l1", "0.1 0.02 0.05", 2.0), ("l2", "0.2 -0.05 0.0", 1.5),
             ("l3", "0.0 0.1 0.03", 0.8), ("l4", "0.05 0.05 -0.1", 0.5)]
    joints = [("j1", "revolute", "base", "l1", "0 0 0.1", "0 0 0", "0 0 1"),
              ("j2", "prismatic", "l1", "l2", "0.3 0 0", "0.2 0 0.1", "1 0 0"),
              ("j3", "revolute", "l1", "l3", "0 0.2 0.1", "0 0.4 0", "0 0.6 0.8"),
              ("j4", "continuous", "l3", "l4", "0.25 0 0", "0.3 0.1 -0.2", "0 1 0")]
    body = "".join(_LINK.format(name=n, c=c, m=m, i=0.02 * m, i2=0.03 * m, i3=0.025 * m) for n, c, m in links)
    body += "".join(_JOINT.format(name=n, kind=k, parent=p, child=c, xyz=x, rpy=r, axis=a,
                                  limit="" if k == "continuous" else _LIMIT) for n, k, p, c, x, r, a in joints)
    return f'<?xml version="1.0"?>\n<robot name="tree">\n{body}</robot>\n'


@pytest.fixture(scope="module")
def all_arms(arms, tmp_path_factory):
    """The three arms of conftest and the tree-shaped arm with a prismatic joint."""
    path = tmp_path_factory.mktemp("tree") / "tree.urdf"
    path.write_text(_tree_urdf())
    tree = load_robot(RobotSpec(urdf=str(path), gravity=(0.3, -1.0, -9.81)))
    return {**arms, "tree": tree}


def _functions(arm):
    sym = SymbolicRigidModel(arm.model)
    q, dq, v, a, tau = (ca.SX.sym(k, arm.n) for k in ("q", "dq", "v", "a", "tau"))
    return (ca.Function("rnea", [q, dq, a], [sym.rnea(q, dq, a)]),
            ca.Function("Y", [q, dq, v, a], [sym.regressor(q, dq, v, a)]),
            ca.Function("fd", [q, dq, tau], [sym.forward_dynamics(q, dq, tau)]), sym)


def _close(got, want):
    got = np.array(got).reshape(np.shape(want))
    assert np.max(np.abs(got - want)) <= 1e-10 * max(1.0, np.max(np.abs(want)))


NAMES = ["paper", "ur5", "panda", "tree"]


def test_tree_arm_has_a_branch_and_a_prismatic_joint(all_arms):
    """The test URDF really is a tree (two children of one link) with a prismatic joint."""
    model = all_arms["tree"].model
    assert list(model.parents).count(1) == 2
    assert any(j.shortname().startswith("JointModelP") for j in model.joints[1:])


@pytest.mark.parametrize("name", NAMES)
def test_rnea_equals_pinocchio(all_arms, rng, name):
    """The graph's RNEA equals pin.rnea at random states, to 1e-10 relative."""
    arm = all_arms[name]
    rnea, *_ = _functions(arm)
    for _ in range(10):
        q, dq, ddq = (rng.uniform(-1.5, 1.5, arm.n) for _ in range(3))
        _close(rnea(q, dq, ddq), pin.rnea(arm.model, arm.model.createData(), q, dq, ddq))


@pytest.mark.parametrize("name", NAMES)
def test_regressor_equals_pinocchio_regressor(all_arms, rng, name):
    """The graph's ∂τ/∂θ equals the regressor from computeJointTorqueRegressor (RigidModel.regressor)."""
    arm = all_arms[name]
    _, Y, _, _ = _functions(arm)
    for _ in range(10):
        x = [rng.uniform(-1.5, 1.5, arm.n) for _ in range(4)]
        _close(Y(*x), arm.regressor(*x))


@pytest.mark.parametrize("name", NAMES)
def test_base_regressor_times_beta_is_the_dynamics(all_arms, rng, name):
    """The base regressor (BaseParameters' columns of the graph's Y) times β gives D a + C v + G."""
    arm = all_arms[name]
    base = compute_base_parameters(arm)
    sym = SymbolicRigidModel(arm.model)
    q, dq, v, a = (ca.SX.sym(k, arm.n) for k in ("q", "dq", "v", "a"))
    Yb = ca.Function("Yb", [q, dq, v, a], [sym.base_regressor(q, dq, v, a, base.columns)])
    for _ in range(5):
        x = [rng.uniform(-1.5, 1.5, arm.n) for _ in range(4)]
        want = arm.inertia(x[0]) @ x[3] + arm.coriolis(x[0], x[1]) @ x[2] + arm.gravity(x[0])
        _close(np.array(Yb(*x)) @ base.nominal, want)


@pytest.mark.parametrize("name", NAMES)
def test_forward_dynamics_equals_aba(all_arms, rng, name):
    """The graph's D⁻¹(τ − h) equals pin.aba at random states."""
    arm = all_arms[name]
    *_, fd, _ = _functions(arm)
    for _ in range(10):
        q, dq, tau = (rng.uniform(-1.5, 1.5, arm.n) for _ in range(3))
        _close(fd(q, dq, tau), pin.aba(arm.model, arm.model.createData(), q, dq, tau))


def test_symbolic_parameters_move_the_torque(all_arms, rng):
    """With θ symbolic, changing θ changes τ as Y θ does (the graph does not freeze the model's inertias)."""
    arm = all_arms["tree"]
    sym = SymbolicRigidModel(arm.model)
    theta = rng.uniform(0.1, 1.0, 10 * arm.n)
    q, dq, ddq = (rng.uniform(-1, 1, arm.n) for _ in range(3))
    got = ca.Function("f", [], [sym.rnea(ca.DM(q), ca.DM(dq), ca.DM(ddq), ca.DM(theta))])()["o0"]
    _close(got, arm.regressor(q, dq, dq, ddq) @ theta)
