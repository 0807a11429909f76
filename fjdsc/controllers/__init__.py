"""Controllers of flexible-joint arms behind one interface (``Controller``).

The public names: ``Controller`` and its data types (``base.py``), the
adaptive DSC of the paper (``AdaptiveDSC``, its gains ``DSCGains`` and
estimates ``ThetaHat``), and the controller types a config names
(``CONTROLLER_TYPES``: name -> ``plugin.ControllerType``, ``DEFAULT_TYPE``,
``controller_class``; the baselines are reached through them). Code outside
this package imports these names from here (or the interface from ``base``,
the records from ``plugin``, the DSC's sections from ``dsc.section``), never a
controller's own modules (``tests/test_layers.py`` holds it). The names are
imported on first use (PEP 562): the interface alone does not load Pinocchio.
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Any

from fjdsc.controllers.base import Controller, LawOutput, Measurement, ReferenceSample, StateBlock

_LAZY = {"AdaptiveDSC": "fjdsc.controllers.dsc.controller", "DSCGains": "fjdsc.controllers.dsc.gains",
         "ThetaHat": "fjdsc.controllers.dsc.gains"}

__all__ = ["AdaptiveDSC", "CONTROLLER_TYPES", "Controller", "DEFAULT_TYPE", "DSCGains", "LawOutput", "Measurement",
           "ReferenceSample", "StateBlock", "ThetaHat", "controller_class"]


def controller_class(name: str) -> type[Controller]:
    """The class of controller type ``name``.

    Raises:
        ConfigError: an unknown type, naming ``controller.type`` and listing the known ones.
    """
    from fjdsc.controllers.plugin import controller_type

    return controller_type(name).controller


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        value = getattr(import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    if name in ("CONTROLLER_TYPES", "DEFAULT_TYPE"):  # read from the records at each use (``plugin.MODULES``)
        from fjdsc.controllers import plugin

        return plugin.controller_types() if name == "CONTROLLER_TYPES" else plugin.default_type()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


if TYPE_CHECKING:  # pragma: no cover
    from fjdsc.controllers.dsc.controller import AdaptiveDSC
    from fjdsc.controllers.dsc.gains import DSCGains, ThetaHat
    from fjdsc.controllers.plugin import ControllerType

    CONTROLLER_TYPES: dict[str, ControllerType]
    DEFAULT_TYPE: str
