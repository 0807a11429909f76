"""Run one experiment's reference (and disturbance) on the compiled engines and the scipy engine, and compare."""

from __future__ import annotations

import numpy as np

from fjdsc.config import load_experiment
from fjdsc.experiment.build import build
from fjdsc.simulation import simulate

#: The paper's arm in continuous mode (CVODES) and sampled at 1 kHz (the compiled sampled C loop).
CONFIGS = ["paper/baseline", "configs/sampled/paper_arm_1khz.yaml"]


def assert_engines_agree(config: str, overrides: dict, duration: float = 0.3) -> None:
    """The run of ``config`` with ``overrides`` on ``cvodes`` (compiled) and ``scipy`` gives the same q and u."""
    runs = {}
    for engine in ("cvodes", "scipy"):
        layer = {**overrides, "simulation": dict(duration=duration, engine=engine, rtol=1e-9, atol=1e-11)}
        setup = build(load_experiment(config, layer))
        runs[engine] = simulate(setup.plant, setup.controller, setup.reference, setup.x0, setup.experiment.options,
                                setup.disturbance)
    a, b = runs["cvodes"], runs["scipy"]
    assert not a.diverged and not b.diverged
    np.testing.assert_allclose(a.q, b.q, atol=1e-7)
    np.testing.assert_allclose(a.u, b.u, atol=1e-5 * np.abs(b.u).max())
