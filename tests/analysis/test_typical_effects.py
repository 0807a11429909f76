"""fjdsc.analysis.typical_effects: the typical values follow their stated sources and are valid config sections."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from fjdsc._resources import configs_dir
from fjdsc.analysis.torque import DRIVE_SIZING_FACTOR, needed_torque
from fjdsc.analysis.typical_effects import (
    ALL,
    ALL_MEASURED,
    FRICTION_FRACTION,
    PAPER_ARM_DRIVE,
    torque_limit,
    typical_effects,
)
from fjdsc.config import load_experiment
from fjdsc.experiment.build import build

CONFIGS = configs_dir() / "real_loop"


def _setup(arm: str):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return build(load_experiment(CONFIGS / f"{arm}_1khz.yaml"))


def test_paper_arm_drive_is_the_documents_sizing():
    """The paper arm's stated drive is DRIVE_SIZING_FACTOR x the torque its reference needs, rounded up to 5 N.m."""
    need = needed_torque(CONFIGS / "paper_arm_1khz.yaml")
    assert np.array_equal(np.ceil(DRIVE_SIZING_FACTOR * need / 5.0) * 5.0, PAPER_ARM_DRIVE)


@pytest.mark.parametrize("arm", ["paper_arm", "ur5", "panda"])
def test_sections_are_valid_and_follow_the_limit(arm):
    """Every effect's sections load; the limit is the URDF's (or the stated drive); friction is its stated fraction."""
    setup = _setup(arm)
    limit = torque_limit(setup)
    urdf = setup.rigid.effort_limits()
    assert np.array_equal(limit, PAPER_ARM_DRIVE if arm == "paper_arm" else urdf)
    effects = typical_effects(setup)
    assert effects["ideal"] == {} and ALL in effects
    assert np.allclose(effects[ALL]["friction"]["motor_coulomb"], FRICTION_FRACTION * limit)
    alone = [s for name, s in effects.items() if name not in ("ideal", ALL, ALL_MEASURED)]
    assert {k for s in alone for k in s} == set(effects[ALL])  # "all" switches on every section used alone
    for sections in effects.values():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            build(load_experiment(CONFIGS / f"{arm}_1khz.yaml", sections))
