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
        gains_section: the ``controller.gains`` values used (the suggested ones when asked for).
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
    gains_section: dict


#: Link bandwidth [rad/s] of ``gains: {suggest: {}}`` when none is given (as ``fjdsc gains``).
DEFAULT_BANDWIDTH = 10.0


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

    x0 = initial_state(exp.initial_state, plant, reference, src)

    if "suggest" in exp.gains:
        from .tuning import suggest_gains

        options = dict(exp.gains["suggest"])
        bandwidth = options.pop("bandwidth", DEFAULT_BANDWIDTH)
        sampled = exp.options.mode == "sampled"
        suggestion = suggest_gains(rigid, K, J, reference, bandwidth, base=base,
                                   sample_rate=exp.options.sample_rate if sampled else None, **options)
        gains_section = suggestion.gains
    else:
        gains_section = exp.gains
    gains = build_gains(gains_section, n, base.count, src)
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
    return Setup(exp, rigid, base, plant, controller, reference, disturbance, x0, nominal, gains_section)


def initial_state(init: dict, plant: FlexibleJointPlant, reference: SinusoidReference, src: str) -> np.ndarray:
    """x0 = (q, q̇, q_m, q̇_m) from the ``initial_state`` section; what it leaves out starts on the reference.

    Defaults: q = q_d(0), q̇ = q̇_d(0), q_m = q + K⁻¹G(q) (the springs hold the arm
    still against gravity), q̇_m = q̇.
    """
    n = plant.n
    q_d0, dq_d0, _ = reference.sample(0.0)
    q = vector_for_joints(init["q"], n, src, "initial_state.q") if "q" in init else q_d0
    dq = vector_for_joints(init["dq"], n, src, "initial_state.dq") if "dq" in init else dq_d0
    if "q_m" in init:
        q_m = vector_for_joints(init["q_m"], n, src, "initial_state.q_m")
    else:
        q_m = q + plant.rigid.gravity(q) / plant.stiffness
    dq_m = vector_for_joints(init["dq_m"], n, src, "initial_state.dq_m") if "dq_m" in init else dq
    return np.concatenate([q, dq, q_m, dq_m])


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
    limits = setup.rigid.effort_limits()  # NaN where the URDF states none
    stated = np.isfinite(limits)
    metrics["effort_limit"] = [float(v) if ok else None for v, ok in zip(limits, stated)]
    metrics["max_abs_torque_to_limit"] = [
        float(u / v) if ok else None for u, v, ok in zip(result.peak_abs_torque, limits, stated)
    ]
    return result, metrics
