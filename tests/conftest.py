"""Shared fixtures: the real URDF arms, loaded once per test session."""

from __future__ import annotations

import numpy as np
import pytest

from fjdsc.model.base_parameters import compute_base_parameters
from fjdsc.model.rigid import RobotSpec, load_robot

PAPER_GRAVITY = (0.0, -9.8, 0.0)
PANDA_FINGERS = ("panda_finger_joint1", "panda_finger_joint2")

ARM_SPECS = {
    "paper": RobotSpec(name="two_link_fj", gravity=PAPER_GRAVITY),
    "ur5": RobotSpec(name="ur5"),
    "panda": RobotSpec(name="panda", locked_joints=PANDA_FINGERS),
}


@pytest.fixture(scope="session")
def arms():
    """The paper's arm, UR5 and Panda (fingers locked) as rigid models, by short name."""
    return {name: load_robot(spec) for name, spec in ARM_SPECS.items()}


@pytest.fixture(scope="session")
def base_sets(arms):
    """Base-parameter sets of the three arms."""
    return {name: compute_base_parameters(model) for name, model in arms.items()}


@pytest.fixture(scope="session")
def paper_arm(arms):
    """The two-link arm of the paper's section 4."""
    return arms["paper"]


@pytest.fixture
def rng():
    """A seeded random generator."""
    return np.random.default_rng(1234)
