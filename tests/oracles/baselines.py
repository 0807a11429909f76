"""The baselines written plainly from their sources, with the matrices D(q), C(q, q̇) and G(q): their oracles."""

from __future__ import annotations

import numpy as np

from fjdsc.controllers.base import Controller, LawOutput, Measurement, ReferenceSample


def baseline_torque(kind: str, arm, plant, ctrl, y, ref) -> np.ndarray:
    """u [N.m] of the baseline ``kind`` as its source writes it, with the matrices D(q), C(q, q̇) and G(q)."""
    D, C, G = arm.inertia(y.q), arm.coriolis(y.q, y.dq), arm.gravity(y.q)
    e, de = y.q - ref.q_d, y.dq - ref.dq_d
    if kind == "computed_torque_rigid":  # u = D (q̈_d − Kd ė − Kp e) + C q̇ + G
        return D @ (ref.ddq_d - np.diag(ctrl.Kd) @ de - np.diag(ctrl.Kp) @ e) + C @ y.dq + G
    if kind == "pd_gravity":  # Tomei 1991: q_md = q_d + K⁻¹ G(q_d), u = Kp (q_md − q_m) + Kd (q̇_d − q̇_m) + G(q_d)
        G_d = arm.gravity(ref.q_d)
        q_md = ref.q_d + np.linalg.solve(np.diag(plant.stiffness), G_d)
        return np.diag(ctrl.Kp) @ (q_md - y.q_m) + np.diag(ctrl.Kd) @ (ref.dq_d - y.dq_m) + G_d
    # Spong 1987: u = (D + J)(q̈_d − Kd ė − Kp e) + C q̇ + G + Kv (q̇ − q̇_m)
    a = ref.ddq_d - np.diag(ctrl.Kd) @ de - np.diag(ctrl.Kp) @ e
    return (D + np.diag(plant.motor_inertia)) @ a + C @ y.dq + G + np.diag(ctrl.Kv) @ (y.dq - y.dq_m)


class PlainBaseline(Controller):
    """The baseline ``kind`` with the gains of ``ctrl``, its torque from ``baseline_torque``; no internal state."""

    state_size = 0

    def __init__(self, kind: str, arm, plant, ctrl, reference=None) -> None:
        self.kind, self.arm, self.plant, self.ctrl, self.n = kind, arm, plant, ctrl, arm.n
        super().__init__(reference)

    def law(self, t: float, x: np.ndarray, y: Measurement, ref: ReferenceSample) -> LawOutput:
        return LawOutput(baseline_torque(self.kind, self.arm, self.plant, self.ctrl, y, ref), np.zeros(0))

    def initial_state(self, t: float, y: Measurement, ref: ReferenceSample) -> np.ndarray:
        return np.zeros(0)

    def advance(self, x: np.ndarray, out: LawOutput, h: float) -> np.ndarray:
        return x
