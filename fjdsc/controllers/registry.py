"""The controller types a config names in ``controller.type``, and where each one lives.

``adaptive_dsc`` (the paper's law) is the default. Each type's class is imported
on first use; its ``controller`` section is typed in ``fjdsc.config.schema``
(``CONTROLLER_SECTIONS``, held equal to this table by a test).
"""

from __future__ import annotations

from importlib import import_module

from fjdsc.errors import ConfigError, quoted
from fjdsc.controllers.base import Controller

#: type name -> (module under fjdsc.controllers, class), in the order they are listed
CONTROLLER_TYPES: dict[str, tuple[str, str]] = {
    "adaptive_dsc": ("fjdsc.controllers.dsc.controller", "AdaptiveDSC"),
    "dsc_known": ("fjdsc.controllers.dsc.known", "DSCKnown"),
    "computed_torque_rigid": ("fjdsc.controllers.baselines.computed_torque_rigid", "ComputedTorqueRigid"),
    "pd_gravity": ("fjdsc.controllers.baselines.pd_gravity", "PDGravity"),
    "singular_perturbation": ("fjdsc.controllers.baselines.singular_perturbation", "SingularPerturbation"),
    "rbf_nn_backstepping": ("fjdsc.controllers.rbf_nn.controller", "RBFNNBackstepping"),
}
#: the type of a config that names none
DEFAULT_TYPE = "adaptive_dsc"


def controller_class(name: str) -> type[Controller]:
    """The class of controller type ``name``.

    Raises:
        ConfigError: an unknown type, naming ``controller.type`` and listing the known ones.
    """
    if name not in CONTROLLER_TYPES:
        raise ConfigError(f"unknown controller type {quoted(name)}; known types: {', '.join(CONTROLLER_TYPES)}",
                          key="controller.type")
    module, cls = CONTROLLER_TYPES[name]
    return getattr(import_module(module), cls)
