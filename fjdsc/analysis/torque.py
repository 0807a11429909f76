"""Peak motor torque of a run against the arm's effort limits, and the torque its reference needs."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fjdsc.config import load_experiment
from fjdsc.experiment.build import build, run

#: A realistic drive for an arm whose URDF states a placeholder limit: this factor times the peak torque
#: its reference needs (``needed_torque``), a sizing rule of thumb (peak rating ~2x the duty's peak), not a datasheet.
DRIVE_SIZING_FACTOR = 2.0


@dataclass(frozen=True)
class TorqueRow:
    """One run's peak torque and error.

    Attributes:
        name: the experiment.
        rate: control rate [Hz] (None: continuous).
        ramp: the reference's start ramp T [s].
        bandwidth: the gain procedure's link bandwidth [rad/s] (None: the config's own gains).
        joints: joint names.
        peak: peak |u| per joint over the run [N.m].
        limit: the effort limit per joint [N.m] (URDF, or the stated drive).
        steady_error: worst final-second |e| over the amplitude, over joints.
        diverged: the run left its bounds.
    """

    name: str
    rate: float | None
    ramp: float
    bandwidth: float | None
    joints: tuple[str, ...]
    peak: np.ndarray
    limit: np.ndarray
    steady_error: float
    diverged: bool

    @property
    def worst(self) -> tuple[str, float]:
        """(joint, peak/limit) of the joint nearest or furthest past its limit."""
        ratio = self.peak / self.limit
        j = int(np.nanargmax(ratio))
        return self.joints[j], float(ratio[j])

    @property
    def within(self) -> bool:
        """Never past the limit, from the first sample on."""
        return not self.diverged and bool(np.all(self.peak <= self.limit))


def torque_row(config, ramp: float = 0.0, bandwidth: float | None = None, limit: np.ndarray | None = None,
               overrides: dict | None = None) -> TorqueRow:
    """Run ``config`` with ``reference.start_ramp = ramp`` (and ``suggest.bandwidth`` when given); its peak |u|.

    ``limit`` defaults to the URDF's effort limits.
    """
    layer: dict = {"reference": {"start_ramp": float(ramp)}}
    if bandwidth is not None:
        layer["controller"] = {"gains": {"suggest": {"bandwidth": float(bandwidth)}}}
    exp = load_experiment(config, layer)
    if overrides:
        exp = load_experiment(config, _merged(layer, overrides))
    setup = build(exp)
    m = run(setup)[1]
    lim = setup.rigid.effort_limits() if limit is None else np.asarray(limit, dtype=float)
    ratios = [v for v in m.steady_max_abs_error_ratio if v is not None]
    opts = exp.options
    return TorqueRow(exp.name, opts.sample_rate if opts.mode == "sampled" else None, float(ramp), bandwidth,
                     tuple(m.joint_names), np.asarray(m.max_abs_torque), lim,
                     float(max(ratios)) if ratios else float("nan"), bool(m.diverged))


def _merged(a: dict, b: dict) -> dict:
    out = dict(a)
    for k, v in b.items():
        out[k] = _merged(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def needed_torque(config, samples: int = 2001) -> np.ndarray:
    """Peak over the reference of the motor torque a perfect tracker needs, per joint [N.m].

    u ≈ D(q_d)q̈_d + C(q_d, q̇_d)q̇_d + G(q_d) + J q̈_d: the rigid inverse dynamics (the spring carries
    it, eq. 1) plus the motor's own inertia (eq. 2), the spring's term J K⁻¹ τ̈ neglected.
    """
    setup = build(load_experiment(config))
    rigid, J, ref = setup.rigid, setup.plant.motor_inertia, setup.reference
    peak = np.zeros(rigid.n)
    for t in np.linspace(0.0, setup.experiment.options.duration, samples):
        q, dq, ddq = ref.sample(t)
        peak = np.maximum(peak, np.abs(rigid.inverse_dynamics(q, dq, ddq) + J * ddq))
    return peak
