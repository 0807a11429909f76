"""Controllers of flexible-joint arms behind one interface (``Controller``).

The public names: ``Controller`` and its data types (``base.py``), and the
adaptive DSC of the paper (``AdaptiveDSC``, its gains ``DSCGains`` and
estimates ``ThetaHat``), and the registry of controller types a config names
(``CONTROLLER_TYPES``, ``controller_class``; the baselines are reached through it). Code outside this package imports these names from
here (or the interface from ``base``), never a controller's own modules
(``tests/test_layers.py`` holds it). The names are imported on first use
(PEP 562): the interface alone does not load Pinocchio.
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING

from fjdsc.controllers.base import Controller, LawOutput, Measurement, ReferenceSample, StateBlock

_LAZY = {"AdaptiveDSC": "fjdsc.controllers.dsc.controller", "DSCGains": "fjdsc.controllers.dsc.gains", "ThetaHat": "fjdsc.controllers.dsc.gains",
         "CONTROLLER_TYPES": "fjdsc.controllers.registry", "DEFAULT_TYPE": "fjdsc.controllers.registry", "controller_class": "fjdsc.controllers.registry"}

__all__ = ["AdaptiveDSC", "CONTROLLER_TYPES", "Controller", "DEFAULT_TYPE", "DSCGains", "LawOutput", "Measurement",
           "ReferenceSample", "StateBlock", "ThetaHat", "controller_class"]


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


if TYPE_CHECKING:  # pragma: no cover
    from fjdsc.controllers.dsc.controller import AdaptiveDSC
    from fjdsc.controllers.dsc.gains import DSCGains, ThetaHat
    from fjdsc.controllers.registry import CONTROLLER_TYPES, DEFAULT_TYPE, controller_class
