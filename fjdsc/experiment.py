"""From a checked ``Experiment`` to objects (arm, plant, controller, reference) and a run."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .config import Experiment, build_gains, vector_for_joints
from .controllers.dsc import AdaptiveDSC
from .controllers.dsc_gains import ThetaHat
from .errors import ConfigError, FjdscError
from .lyapunov import lyapunov_terms
from .model.base_parameters import BaseParameters, compute_base_parameters
from .model.rigid import RigidModel, load_robot
from .plant import FlexibleJointPlant
from .reference import SinusoidDisturbance, SinusoidReference
from .result import Result, compute_metrics
from .simulation import Progress, simulate


@dataclass
class Setup:
    """Everything an experiment builds.

    Attributes:
        experiment: the checked config.
        rigid: the rigid arm.
        base: its base parameters (β = the true θ1).
        plant: the flexible-joint arm with the true K, J.
        controller: the adaptive DSC.
        reference: the desired trajectory.
        disturbance: the link-side torque, or None.
        x0: initial plant state (q, q̇, q_m, q̇_m).
        nominal: the true θ1..θ4 (β, K⁻¹, K, J).
    """

    experiment: Experiment
    rigid: RigidModel
    base: BaseParameters
    plant: FlexibleJointPlant
    controller: AdaptiveDSC
    reference: SinusoidReference
    disturbance: SinusoidDisturbance | None
    x0: np.ndarray
    nominal: ThetaHat


def build(exp: Experiment) -> Setup:
    """Load the arm and build plant, reference and controller, checking every size against it.

    Raises:
        ConfigError: a vector whose length does not match the arm, naming the key.
        RobotModelError: the arm cannot be loaded.
    """
    src = str(exp.source) if exp.source else "<config>"
    rigid = load_robot(exp.robot)
    n = rigid.n
    base = compute_base_parameters(rigid)
    K = vector_for_joints(exp.stiffness, n, src, "joints.stiffness")
    J = vector_for_joints(exp.motor_inertia, n, src, "joints.motor_inertia")
    plant = FlexibleJointPlant(rigid, K, J)

    r = exp.reference
    reference = SinusoidReference(
        amplitude=vector_for_joints(r["amplitude"], n, src, "reference.amplitude"),
        frequency=vector_for_joints(r["frequency"], n, src, "reference.frequency"),
        phase=vector_for_joints(r.get("phase", 0.0), n, src, "reference.phase"),
        offset=vector_for_joints(r.get("offset", 0.0), n, src, "reference.offset"),
    )
    disturbance = None
    if exp.disturbance is not None:
        d = exp.disturbance
        disturbance = SinusoidDisturbance(
            amplitude=vector_for_joints(d["amplitude"], n, src, "disturbance.amplitude"),
            frequency=vector_for_joints(d["frequency"], n, src, "disturbance.frequency"),
            phase=vector_for_joints(d.get("phase", 0.0), n, src, "disturbance.phase"),
        )

    init = exp.initial_state
    q0 = vector_for_joints(init.get("q", 0.0), n, src, "initial_state.q")
    x0 = np.concatenate([
        q0,
        vector_for_joints(init.get("dq", 0.0), n, src, "initial_state.dq"),
        vector_for_joints(init["q_m"], n, src, "initial_state.q_m") if "q_m" in init else q0,
        vector_for_joints(init.get("dq_m", 0.0), n, src, "initial_state.dq_m"),
    ])

    gains = build_gains(exp.gains, n, base.count, src)
    nominal = ThetaHat(base.nominal, *plant.nominal_theta())
    est = exp.theta_hat0
    if est.fraction is not None:
        theta_hat0 = ThetaHat.fraction_of(nominal, est.fraction)
    else:
        key = "controller.theta_hat0"
        theta_hat0 = ThetaHat(
            _exact(est.theta1, base.count, src, f"{key}.theta1", "base parameters"),
            vector_for_joints(est.theta2, n, src, f"{key}.theta2"),
            vector_for_joints(est.theta3, n, src, f"{key}.theta3"),
            vector_for_joints(est.theta4, n, src, f"{key}.theta4"),
        )
    try:
        controller = AdaptiveDSC(rigid, base, gains, theta_hat0, reference)
    except FjdscError as e:
        raise ConfigError(str(e), source=src, key="controller.gains") from e
    return Setup(exp, rigid, base, plant, controller, reference, disturbance, x0, nominal)


def _exact(value, size: int, src: str, key: str, what: str) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.shape != (size,):
        raise ConfigError(f"expected {size} entries (one per {what}), got {arr.size}", source=src, key=key)
    return arr


def run(setup: Setup, progress: Progress | None = None) -> tuple[Result, dict]:
    """Simulate the experiment and compute its metrics (and the Lyapunov function V(t)).

    Returns:
        The run and its metrics (``diverged`` set when it stopped early).
    """
    result = simulate(
        setup.plant, setup.controller, setup.reference, setup.x0,
        setup.experiment.options, setup.disturbance, progress,
    )
    result.lyapunov = lyapunov_terms(setup, result)
    metrics = compute_metrics(result, setup.reference.amplitude_per_joint())
    metrics["experiment"] = setup.experiment.name
    metrics["base_parameter_count"] = setup.base.count
    metrics["nominal_theta"] = setup.nominal.stacked().tolist()
    metrics["initial_theta_hat"] = setup.controller.theta_hat0.stacked().tolist()
    return result, metrics
