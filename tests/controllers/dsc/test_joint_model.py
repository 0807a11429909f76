"""The tuning's one-joint linear model against the law itself: CasADi's Jacobian of the DSC and the plant."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from fjdsc.controllers.base import Measurement, ReferenceSample
from fjdsc.controllers.dsc.controller import AdaptiveDSC
from fjdsc.controllers.dsc.gains import ThetaHat
from fjdsc.controllers.dsc.tuning.joint_model import joint_closed_loop
from fjdsc.model.base_parameters import compute_base_parameters
from fjdsc.model.rigid import RobotSpec, load_robot
from fjdsc.model.symbolic import SymbolicRigidModel
from tests.controllers.dsc.test_one_dof import ONE_LINK
from tests.oracles.paper_dsc import random_gains


@pytest.fixture(scope="module")
def one_joint(tmp_path_factory):
    """The one-link arm without gravity: D = d constant, C = G = 0, and its base parameters."""
    path = tmp_path_factory.mktemp("one_joint") / "one_link.urdf"
    path.write_text(ONE_LINK)
    rigid = load_robot(RobotSpec(urdf=str(path), gravity=(0.0, 0.0, 0.0)))
    return rigid, compute_base_parameters(rigid)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_joint_closed_loop_is_the_jacobian_of_the_law_and_plant(one_joint, seed):
    """A and B of ``joint_closed_loop`` equal the Jacobian of ``symbolic_signals`` plus eqs. (1)-(2), θ̂ = θ."""
    rigid, base = one_joint
    rng = np.random.default_rng(seed)
    gains = random_gains(1, base.count, rng)
    k, j = rng.uniform(50.0, 500.0), rng.uniform(0.005, 0.05)
    d = float(rigid.inertia(np.zeros(1))[0, 0])
    truth = ThetaHat(base.nominal, np.array([1.0 / k]), np.array([k]), np.array([j]))
    ctrl = AdaptiveDSC(rigid, base, gains, truth)

    x = ca.SX.sym("x", 6)  # (q, q̇, q_m, q̇_m, α1, α2)
    r = ca.SX.sym("r", 3)  # (q_d, q̇_d, q̈_d)
    q, dq, qm, dqm = (x[i] for i in range(4))
    xc = ca.vertcat(x[4], x[5], ca.DM(truth.stacked()))
    s = ctrl.symbolic_signals(0.0, xc, Measurement(q, dq, qm, dqm), ReferenceSample(r[0], r[1], r[2]),
                              SymbolicRigidModel(rigid.model))
    ddq = k * (qm - q) / d  # eq. (1), C = G = 0
    ddqm = (s.u - k * (qm - q)) / j  # eq. (2)
    rhs = ca.vertcat(dq, ddq, dqm, ddqm, s.dx[0], s.dx[1])
    A, B = (ca.Function("linearised", [x, r], [ca.jacobian(rhs, v)])(rng.uniform(-1, 1, 6), rng.uniform(-1, 1, 3))
            for v in (x, r))

    g = gains.at(0.0)
    A_model, B_model = joint_closed_loop(d, k, j, *(float(g[name][0]) for name in
                                                    ("Lambda1", "Lambda2", "Lambda3", "Lambda4", "tau1", "tau2")))
    np.testing.assert_allclose(np.array(A), A_model, rtol=1e-9, atol=1e-9 * np.abs(A_model).max())
    np.testing.assert_allclose(np.array(B), B_model, rtol=1e-9, atol=1e-9 * np.abs(B_model).max())
