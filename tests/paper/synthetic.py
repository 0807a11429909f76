"""Synthetic paper runs and burst runs for the tests of the checks: signals built to pass or fail a criterion."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fjdsc.paper.claims import CLAIMS, Claim
from fjdsc.paper.runs import RunRecord
from fjdsc.runs.metrics import compute_metrics
from fjdsc.simulation.result import Result, SolverStats


def record(setup, name: str, error_of_t, duration: float = 3.0) -> RunRecord:
    """A run record whose tracking error is error_of_t(t) [rad], shape (N, n); every other signal 0."""
    t = np.arange(round(duration * 1000) + 1) / 1000.0
    n, p = setup.rigid.n, setup.base.count
    q_d = np.sin(2 * np.pi * t)[:, None] * np.ones(n)
    zeros = np.zeros((len(t), n))
    e = error_of_t(t)
    result = Result(
        joint_names=setup.rigid.joint_names,
        t=t,
        q_d=q_d,
        dq_d=zeros,
        q=q_d + e,
        dq=zeros,
        q_m=q_d + e,
        dq_m=zeros,
        u=zeros,
        spring_torque=zeros,
        tau_ext=zeros,
        controller_state=np.zeros((len(t), 2 * n + p + 3 * n)),
        theta_hat=np.zeros((len(t), p + 3 * n)),
        peak_abs_torque=np.zeros(n),
        stats=SolverStats("BDF"),
        estimate_blocks=setup.controller.estimate_blocks(),
        diagnostic_names=setup.controller.diagnostic_names,
        diagnostics=np.ones((len(t), 3)),
    )
    metrics = compute_metrics(result, np.ones(n))
    return RunRecord(name, Path("synthetic.yaml"), setup, result, metrics)


def pulse(peak: float, steady: float):
    """An error with |e| = peak at t = 0.03 s, decaying to a steady sinusoid of amplitude ``steady``."""
    return lambda t: (peak * np.exp(-(((t - 0.03) / 0.01) ** 2)) + steady * np.sin(2 * np.pi * t))[:, None] * np.ones(2)


def claim(key: str) -> Claim:
    """The claim of ``key``."""
    return next(cl for cl in CLAIMS if cl.key == key)


def burst_run(name: str, onsets: list[float], growth_of_t, diverged: bool = False):
    """A 20 s burst-analysis run whose linearised growth is growth_of_t(t) [1/s]."""
    from fjdsc.analysis.linearised import ModeTrack
    from fjdsc.paper.bursts import BurstRun

    t = np.arange(0, 20.0 + 1e-9, 0.01)
    names = ["q_1", "q_2", "dq_1", "dq_2"]
    part = np.tile([0.1, 0.5, 0.1, 0.3], (len(t), 1))
    track = ModeTrack(t, np.zeros((len(t), 4), complex), growth_of_t(t), np.full(len(t), 120.0), part, names,
                      (30.0, 300.0))
    starts = np.arange(0, 20.0, 0.1)
    ones = np.ones((len(t), 2))
    return BurstRun(name, t, starts, np.full(len(starts), 80.0), onsets, diverged, 20.0, "", ones, ones, track)
