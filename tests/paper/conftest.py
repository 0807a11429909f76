"""Fixtures of the paper's tests."""

from __future__ import annotations

import pytest

from fjdsc.config import load_experiment
from fjdsc.experiment.build import build


@pytest.fixture(scope="module")
def baseline_setup():
    """The baseline's objects (no run)."""
    return build(load_experiment("paper/baseline"))
