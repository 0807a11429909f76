"""fjdsc: adaptive dynamic surface control (DSC) of flexible-joint robot arms on any URDF.

The data flow, left to right, one package per stage::

    URDF + YAML -> model (rigid dynamics, regressor, base parameters)
                -> plant (flexible joints: K, J, motor states), reference, loop_effects
                -> controllers (the adaptive DSC in controllers/dsc, rbf_nn, baselines)
                -> simulation (continuous co-simulation or the sampled loop; compiled engines)
                -> config, experiment (a file -> its objects -> a run) -> runs (metrics, files, plots)
                -> compare, analysis, study, viewer; paper (the paper's section 4); cli

The names below are imported on first use (PEP 562), so that ``import fjdsc``
and the ``fjdsc`` command start without loading Pinocchio, SciPy or pydantic.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

#: Where each public name lives.
_EXPORTS: dict[str, str] = {
    "build_gains": "fjdsc.experiment.sizing",
    "load_experiment": "fjdsc.config",
    "Controller": "fjdsc.controllers.base",
    "Measurement": "fjdsc.controllers.base",
    "ReferenceSample": "fjdsc.controllers.base",
    "StateBlock": "fjdsc.controllers.base",
    "AdaptiveDSC": "fjdsc.controllers",
    "DSCGains": "fjdsc.controllers",
    "ThetaHat": "fjdsc.controllers",
    "ConfigError": "fjdsc.errors",
    "FjdscError": "fjdsc.errors",
    "FjdscWarning": "fjdsc.errors",
    "GainError": "fjdsc.errors",
    "MeasurementError": "fjdsc.errors",
    "ReproduceError": "fjdsc.errors",
    "RobotModelError": "fjdsc.errors",
    "RunFolderError": "fjdsc.errors",
    "SimulationError": "fjdsc.errors",
    "ViewerError": "fjdsc.errors",
    "build": "fjdsc.experiment.build",
    "run": "fjdsc.experiment.build",
    "BaseParameters": "fjdsc.model.base_parameters",
    "compute_base_parameters": "fjdsc.model.base_parameters",
    "RigidModel": "fjdsc.model.rigid",
    "RobotSpec": "fjdsc.model.rigid",
    "load_robot": "fjdsc.model.rigid",
    "FlexibleJointPlant": "fjdsc.plant",
    "Reference": "fjdsc.reference",
    "SinusoidDisturbance": "fjdsc.reference",
    "SinusoidReference": "fjdsc.reference",
    "Result": "fjdsc.simulation.result",
    "Metrics": "fjdsc.runs.metrics",
    "compute_metrics": "fjdsc.runs.metrics",
    "Constant": "fjdsc.controllers.dsc.schedule",
    "Sinusoidal": "fjdsc.controllers.dsc.schedule",
    "SimulationOptions": "fjdsc.simulation",
    "simulate": "fjdsc.simulation",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        value = getattr(importlib.import_module(_EXPORTS[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'fjdsc' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(list(globals()) + __all__)


if TYPE_CHECKING:  # for type checkers and IDEs: the same names, imported eagerly (`as` marks a re-export)
    from fjdsc.config import load_experiment as load_experiment
    from fjdsc.controllers import AdaptiveDSC as AdaptiveDSC
    from fjdsc.controllers import DSCGains as DSCGains
    from fjdsc.controllers import ThetaHat as ThetaHat
    from fjdsc.controllers.base import Controller as Controller
    from fjdsc.controllers.base import Measurement as Measurement
    from fjdsc.controllers.base import ReferenceSample as ReferenceSample
    from fjdsc.controllers.base import StateBlock as StateBlock
    from fjdsc.controllers.dsc.schedule import Constant as Constant
    from fjdsc.controllers.dsc.schedule import Sinusoidal as Sinusoidal
    from fjdsc.errors import ConfigError as ConfigError
    from fjdsc.errors import FjdscError as FjdscError
    from fjdsc.errors import FjdscWarning as FjdscWarning
    from fjdsc.errors import GainError as GainError
    from fjdsc.errors import MeasurementError as MeasurementError
    from fjdsc.errors import ReproduceError as ReproduceError
    from fjdsc.errors import RobotModelError as RobotModelError
    from fjdsc.errors import RunFolderError as RunFolderError
    from fjdsc.errors import SimulationError as SimulationError
    from fjdsc.errors import ViewerError as ViewerError
    from fjdsc.experiment.build import build as build
    from fjdsc.experiment.build import run as run
    from fjdsc.experiment.sizing import build_gains as build_gains
    from fjdsc.model.base_parameters import BaseParameters as BaseParameters
    from fjdsc.model.base_parameters import compute_base_parameters as compute_base_parameters
    from fjdsc.model.rigid import RigidModel as RigidModel
    from fjdsc.model.rigid import RobotSpec as RobotSpec
    from fjdsc.model.rigid import load_robot as load_robot
    from fjdsc.plant import FlexibleJointPlant as FlexibleJointPlant
    from fjdsc.reference import Reference as Reference
    from fjdsc.reference import SinusoidDisturbance as SinusoidDisturbance
    from fjdsc.reference import SinusoidReference as SinusoidReference
    from fjdsc.runs.metrics import Metrics as Metrics
    from fjdsc.runs.metrics import compute_metrics as compute_metrics
    from fjdsc.simulation import SimulationOptions as SimulationOptions
    from fjdsc.simulation import simulate as simulate
    from fjdsc.simulation.result import Result as Result
