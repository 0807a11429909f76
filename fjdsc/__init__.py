"""fjdsc: adaptive dynamic surface control (DSC) of flexible-joint robot arms on any URDF.

The data flow, left to right::

    URDF + YAML -> model (rigid dynamics, regressor, base parameters)
                -> plant (flexible joints: K, J, motor states)
                -> controllers (adaptive DSC)
                -> simulation (continuous co-simulation or sampled Controller.step)
                -> experiment (config -> objects -> run) -> results (metrics, plots)

The names below are imported on first use (PEP 562), so that ``import fjdsc``
and the ``fjdsc`` command start without loading Pinocchio, SciPy or pydantic.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

#: Where each public name lives.
_EXPORTS: dict[str, str] = {
    "build_gains": ".config",
    "load_experiment": ".config",
    "Controller": ".controllers.base",
    "Measurement": ".controllers.base",
    "ReferenceSample": ".controllers.base",
    "StateBlock": ".controllers.base",
    "AdaptiveDSC": ".controllers",
    "DSCGains": ".controllers",
    "ThetaHat": ".controllers",
    "ConfigError": ".errors",
    "FjdscError": ".errors",
    "FjdscWarning": ".errors",
    "GainError": ".errors",
    "MeasurementError": ".errors",
    "ReproduceError": ".errors",
    "RobotModelError": ".errors",
    "RunFolderError": ".errors",
    "SimulationError": ".errors",
    "ViewerError": ".errors",
    "build": ".experiment",
    "run": ".experiment",
    "BaseParameters": ".model.base_parameters",
    "compute_base_parameters": ".model.base_parameters",
    "RigidModel": ".model.rigid",
    "RobotSpec": ".model.rigid",
    "load_robot": ".model.rigid",
    "FlexibleJointPlant": ".plant",
    "Reference": ".reference",
    "SinusoidDisturbance": ".reference",
    "SinusoidReference": ".reference",
    "Result": ".result",
    "Metrics": ".metrics",
    "compute_metrics": ".metrics",
    "Constant": ".schedule",
    "Sinusoidal": ".schedule",
    "SimulationOptions": ".simulation",
    "simulate": ".simulation",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        value = getattr(importlib.import_module(_EXPORTS[name], __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'fjdsc' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(list(globals()) + __all__)


if TYPE_CHECKING:  # for type checkers and IDEs: the same names, imported eagerly
    from .config import build_gains, load_experiment
    from .controllers import AdaptiveDSC, DSCGains, ThetaHat
    from .controllers.base import Controller, Measurement, ReferenceSample, StateBlock
    from .errors import ConfigError, FjdscError, FjdscWarning, GainError, MeasurementError, ReproduceError, RobotModelError, RunFolderError, SimulationError, ViewerError
    from .experiment import build, run
    from .model.base_parameters import BaseParameters, compute_base_parameters
    from .model.rigid import RigidModel, RobotSpec, load_robot
    from .plant import FlexibleJointPlant
    from .reference import Reference, SinusoidDisturbance, SinusoidReference
    from .metrics import Metrics, compute_metrics
    from .result import Result
    from .schedule import Constant, Sinusoidal
    from .simulation import SimulationOptions, simulate
