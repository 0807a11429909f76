"""From a checked ``Experiment`` to objects (arm, plant, controller, reference) and a run."""

from __future__ import annotations

import warnings
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from fjdsc.config import Experiment
from fjdsc.config.schema import InitialStateSection
from fjdsc.controllers import Controller, ThetaHat
from fjdsc.controllers.plugin import BuildContext, controller_type
from fjdsc.errors import ConfigError, FjdscWarning, RobotModelError
from fjdsc.experiment.feasibility import Feasibility, check_reference, warn_infeasible
from fjdsc.experiment.loop_effects import loop_parts
from fjdsc.experiment.sizing import vector_for_joints
from fjdsc.loop_effects import LoopEffects
from fjdsc.model.base_parameters import BaseParameters, compute_base_parameters
from fjdsc.model.rigid import RigidModel, load_robot
from fjdsc.plant import FlexibleJointPlant
from fjdsc.reference import Reference
from fjdsc.reference.plugin import TrajectoryContext, disturbance_types, reference_types
from fjdsc.runs.loop_metrics import loop_metrics
from fjdsc.runs.metrics import LoopMetrics, Metrics, compute_metrics
from fjdsc.simulation import Progress, interrupts, simulate
from fjdsc.simulation.result import Result


@dataclass
class Setup:
    """Everything an experiment builds.

    Attributes:
        experiment: the checked config.
        rigid: the rigid arm.
        base: its base parameters (β = the true θ1).
        plant: the flexible-joint arm with the true K, J.
        controller: the controller (``Controller``; today the adaptive DSC).
        reference: the desired trajectory.
        disturbance: the link-side torque, or None.
        x0: initial plant state (q, q̇, q_m, q̇_m).
        nominal: the nominal θ1..θ4 (β, K⁻¹, K, J): the true ones unless ``mismatch`` makes the plant differ.
        gains_section: the ``controller.gains`` values used (the suggested ones when asked for).
        nominal_plant: the plant the controller was sized from (``plant`` itself without ``mismatch``).
        effects: the loop effects between law and plant (``fjdsc.loop_effects``), all off by default.
        feasibility: the reference's positions, velocities and torque against the URDF's limits
            (``fjdsc.experiment.feasibility``), on the true plant's J.
    """

    experiment: Experiment
    rigid: RigidModel
    base: BaseParameters
    plant: FlexibleJointPlant
    controller: Controller
    reference: Reference
    disturbance: Callable | None
    x0: np.ndarray
    nominal: ThetaHat
    gains_section: dict
    nominal_plant: FlexibleJointPlant | None = None
    effects: LoopEffects | None = None
    feasibility: Feasibility | None = None




def build(exp: Experiment) -> Setup:
    """Load the arm and build plant, reference and controller, checking every size against it once.

    What a user should know but that does not stop the run (a reference beyond the URDF's
    position, velocity or effort limits: ``fjdsc.experiment.feasibility``; the gain procedure's
    notes) is issued as ``FjdscWarning``.

    Raises:
        ConfigError: a vector whose length does not match the arm, naming the key.
        RobotModelError: the arm cannot be loaded (a locked joint that does not exist is a
            ConfigError naming ``robot.locked_joints``).
    """
    cfg = exp.config
    src = exp.source_of
    rigid = _load_arm(exp)
    n = rigid.n
    base = compute_base_parameters(rigid)
    K = vector_for_joints(cfg.joints.stiffness, n, src("joints.stiffness"), "joints.stiffness")
    J = vector_for_joints(cfg.joints.motor_inertia, n, src("joints.motor_inertia"), "joints.motor_inertia")
    plant = FlexibleJointPlant(rigid, K, J)

    given_q = getattr(cfg.initial_state, "q", None)
    context = TrajectoryContext(exp.name, rigid, exp.options.duration, src,
                                None if given_q is None else vector_for_joints(given_q, n, src("initial_state.q"),
                                                                               "initial_state.q"))
    reference = reference_types()[cfg.reference.type].build(context, cfg.reference)
    disturbance = None
    if (d := cfg.disturbance) is not None:
        disturbance = disturbance_types()[d.type].build(replace(context, section="disturbance"), d)

    true_plant, effects = loop_parts(exp, plant)  # loop effects: the true plant (mismatch, friction), the loop's
    feasibility = check_reference(rigid, reference, exp.options.duration, true_plant.motor_inertia)
    warn_infeasible(feasibility, f"{exp.name}: reference")
    x0 = initial_state(cfg.initial_state, true_plant, reference, src)
    _warn_initial_outside_limits(rigid, true_plant.split(x0)[0], exp)

    nominal = ThetaHat(base.nominal, *plant.nominal_theta())
    section = cfg.controller
    sampled = exp.options.mode == "sampled"
    ctx = BuildContext(exp.name, rigid, base, plant, nominal, reference, exp.options.sample_rate if sampled else None,
                       src, exp.raw["controller"])
    controller, gains_section = controller_type(section.type).build(ctx, section)
    return Setup(exp, rigid, base, true_plant, controller, reference, disturbance, x0, nominal, gains_section,
                 nominal_plant=plant, effects=effects, feasibility=feasibility)


def _load_arm(exp: Experiment) -> RigidModel:
    """The experiment's arm; a URDF error about a config key (``locked_joints``) names the key."""
    try:
        return load_robot(exp.robot)
    except RobotModelError as e:
        key = getattr(e, "key", None)
        if key:
            raise ConfigError(str(e), source=exp.source_of(f"robot.{key}"), key=f"robot.{key}") from e
        raise


def _warn_initial_outside_limits(rigid: RigidModel, q0: np.ndarray, exp: Experiment) -> None:
    """Warn when the initial link position is outside a joint's URDF range."""
    lower, upper = rigid.stated_position_limits()
    for j in np.flatnonzero((q0 < lower - 1e-9) | (q0 > upper + 1e-9)):
        warnings.warn(f"{exp.name}: initial_state: joint '{rigid.joint_names[j]}' starts at {q0[j]:.4g}, outside its "
                      f"URDF limits [{lower[j]:.4g}, {upper[j]:.4g}]", FjdscWarning, stacklevel=3)


def initial_state(init: InitialStateSection | dict | None, plant: FlexibleJointPlant, reference: Reference,
                  source: str | Callable[[str], str] | None = None) -> np.ndarray:
    """x0 = (q, q̇, q_m, q̇_m) from the ``initial_state`` section; what it leaves out starts on the reference.

    Defaults: q = q_d(0), q̇ = q̇_d(0), q_m = q + K⁻¹G(q) (the springs hold the arm
    still against gravity), q̇_m = q̇. ``source`` is the file named in errors (or
    ``key -> file``, as ``Experiment.source_of``).
    """
    n = plant.n
    source_of = source if callable(source) else (lambda key: source)
    if isinstance(init, dict):
        init = InitialStateSection.model_validate(init)

    def given(name: str) -> np.ndarray | None:
        value = getattr(init, name) if init is not None else None
        key = f"initial_state.{name}"
        return None if value is None else vector_for_joints(value, n, source_of(key), key)

    q_d0, dq_d0, _ = reference.sample(0.0)
    q = given("q")
    q = q_d0 if q is None else q
    dq = given("dq")
    dq = dq_d0 if dq is None else dq
    q_m = given("q_m")
    q_m = q + plant.rigid.gravity(q) / plant.stiffness if q_m is None else q_m
    dq_m = given("dq_m")
    dq_m = dq if dq_m is None else dq_m
    return np.concatenate([q, dq, q_m, dq_m])


@interrupts.kept()  # an interrupt inside CasADi (the run, its diagnostics) stays an interrupt
def run(setup: Setup, progress: Progress | None = None, diagnostics: bool = True) -> tuple[Result, Metrics]:
    """Simulate the experiment and compute its metrics (and the Lyapunov function V(t)).

    Args:
        setup: what ``build`` made.
        progress: called with the fraction of the run done.
        diagnostics: also compute the controller's diagnostics (V(t) of the DSC); a study,
            which keeps metrics only, leaves them out (they cost more than the run's integration).

    Returns:
        The run and its metrics (``diverged`` set when it stopped early).
    """
    result = simulate(
        setup.plant, setup.controller, setup.reference, setup.x0,
        setup.experiment.options, setup.disturbance, progress, setup.effects,
    )
    y = np.hstack([result.q, result.dq, result.q_m, result.dq_m])
    if diagnostics:
        result.diagnostics = setup.controller.diagnostics(setup.plant, setup.reference, result.t, y,
                                                          result.controller_state)
    metrics = compute_metrics(
        result, setup.reference.amplitude_per_joint(), experiment=setup.experiment.name,
        base_parameter_count=setup.base.count, nominal_theta=setup.nominal.stacked(),
        initial_theta_hat=setup.controller.initial_estimates(),
        effort_limit=setup.rigid.effort_limits(),  # NaN where the URDF states none
    )
    metrics.loop = LoopMetrics.from_values(loop_metrics(setup, result))  # none when every effect is off
    return result, metrics
