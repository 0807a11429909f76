"""fjdsc: adaptive dynamic surface control (DSC) of flexible-joint robot arms on any URDF.

The data flow, left to right::

    URDF + YAML -> model (rigid dynamics, regressor, base parameters)
                -> plant (flexible joints: K, J, motor states)
                -> controllers (adaptive DSC)
                -> simulation (continuous co-simulation or sampled Controller.step)
                -> experiment (config -> objects -> run) -> results (metrics, plots)
"""

from .config import build_gains, load_experiment
from .controllers.base import Controller, Measurement, ReferenceSample
from .controllers.dsc import AdaptiveDSC
from .controllers.dsc_gains import DSCGains, ThetaHat
from .errors import (
    ConfigError,
    FjdscError,
    FjdscWarning,
    GainError,
    MeasurementError,
    ReproduceError,
    RobotModelError,
    RunFolderError,
    SimulationError,
    ViewerError,
)
from .experiment import build, run
from .model.base_parameters import BaseParameters, compute_base_parameters
from .model.rigid import RigidModel, RobotSpec, load_robot
from .plant import FlexibleJointPlant
from .reference import Reference, SinusoidDisturbance, SinusoidReference
from .result import Result, compute_metrics
from .schedule import Constant, Sinusoidal
from .simulation import SimulationOptions, simulate

__version__ = "0.1.0"

__all__ = [
    "AdaptiveDSC", "BaseParameters", "ConfigError", "Constant", "Controller", "DSCGains", "FjdscError", "FjdscWarning", "GainError",
    "FlexibleJointPlant", "Measurement", "MeasurementError", "Reference", "ReferenceSample", "Result",
    "ReproduceError", "RigidModel", "RobotModelError", "RunFolderError", "SimulationError", "RobotSpec", "SimulationOptions", "Sinusoidal",
    "SinusoidDisturbance", "SinusoidReference", "ThetaHat", "ViewerError", "build", "build_gains",
    "compute_base_parameters", "compute_metrics", "load_experiment", "load_robot", "run", "simulate",
]
