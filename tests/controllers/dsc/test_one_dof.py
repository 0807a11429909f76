"""A 1-DoF arm end to end: plant, gain suggestion, and closed loops with suggested and explicit gains."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

from fjdsc.cli.main import main
from fjdsc.model.rigid import RobotSpec, load_robot
from fjdsc.plant import FlexibleJointPlant

ONE_LINK = """<?xml version="1.0"?><robot name="one"><link name="base"/>
<link name="l1"><inertial><origin xyz="0.2 0 0"/><mass value="1"/>
<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
<limit lower="-3" upper="3" effort="50" velocity="5"/></joint></robot>"""

EXPLICIT_GAINS = dict(Lambda1=20.0, Lambda2=2.0, Lambda3=150.0, Lambda4=5.0, tau1=0.001, tau2=0.001,
                      Gamma1=0.5, Gamma2=1.0, Gamma3=1.0, Gamma4=0.1, eta1=0.01, eta2=0.005, eta3=1e-9, eta4=0.01)


@pytest.fixture
def one_link_urdf(tmp_path):
    """A one-link pendulum swinging in the vertical x-y plane."""
    path = tmp_path / "one_link.urdf"
    path.write_text(ONE_LINK)
    return path


def _config(urdf, name: str, gains: dict, mode: str = "continuous") -> dict:
    return {
        "name": name,
        "robot": {"urdf": str(urdf), "gravity": [0.0, -9.81, 0.0]},
        "joints": {"stiffness": 100.0, "motor_inertia": 0.01},
        "reference": {"type": "sinusoid", "amplitude": 0.5, "frequency": 0.5, "phase": -np.pi / 2, "offset": 0.0},
        "controller": {"type": "adaptive_dsc", "gains": gains, "theta_hat0": {"fraction": 0.5}},
        "simulation": {"duration": 1.0, "mode": mode, "output_rate": 200.0, "max_wall_time": 60.0},
    }


def test_one_dof_plant_derivative_has_state_shape(one_link_urdf):
    """The flexible-joint plant of a 1-DoF arm gives a derivative of length 4 and is static at equilibrium."""
    rigid = load_robot(RobotSpec(urdf=str(one_link_urdf), gravity=(0.0, -9.81, 0.0)))
    plant = FlexibleJointPlant(rigid, 100.0, 0.01)
    q = np.array([0.3])
    q_m = q + rigid.gravity(q) / plant.stiffness
    x = np.concatenate([q, [0.0], q_m, [0.0]])
    dx = plant.derivative(x, plant.spring_torque(q, q_m))
    assert dx.shape == (4,)
    np.testing.assert_allclose(dx, 0.0, atol=1e-12)


def test_gains_command_on_a_one_dof_urdf(one_link_urdf, capsys):
    """`fjdsc gains one_link.urdf --stiffness 100 --motor-inertia 0.01` prints gains (no IndexError)."""
    assert main(["gains", str(one_link_urdf), "--stiffness", "100", "--motor-inertia", "0.01"]) == 0
    assert "Lambda1" in capsys.readouterr().out


@pytest.mark.parametrize("gains", [{"suggest": {"bandwidth": 20.0}}, EXPLICIT_GAINS], ids=["suggested", "explicit"])
def test_one_dof_closed_loop_runs_and_tracks(tmp_path, one_link_urdf, gains):
    """`fjdsc run` of a 1-DoF arm finishes, does not diverge, and tracks within 0.1 rad of a 0.5 rad swing."""
    config = tmp_path / "one.yaml"
    config.write_text(yaml.safe_dump(_config(one_link_urdf, "one", gains)))
    out = tmp_path / "run"
    assert main(["run", str(config), "--out", str(out)]) == 0
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["diverged"] is False
    assert len(metrics["max_abs_error"]) == 1 and metrics["max_abs_error"][0] < 0.1
