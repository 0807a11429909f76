"""Sizes checked once against the loaded arm: n joints, p base parameters.

Every per-joint value of an experiment (one number for all joints, or one per
joint) becomes an array of length n here (``vector_for_joints``), and a gains
section becomes ``DSCGains`` (``build_gains``); a wrong length is a
``ConfigError`` naming the dotted key and the expected size. The controller's
own sections are sized where the controller is built (its ``TYPE.build``).
"""

from __future__ import annotations

from collections.abc import Callable

from pydantic import ValidationError

from fjdsc.config.loading import schema_error
from fjdsc.controllers import DSCGains
from fjdsc.controllers.dsc.build import dsc_gains
from fjdsc.controllers.dsc.section import ExplicitGains
from fjdsc.validation.sizes import vector_for_joints

__all__ = ["build_gains", "vector_for_joints"]


def build_gains(gains: dict | ExplicitGains, n: int, p: int, src: str | None = "<config>",
                source_of: Callable[[str], str] | None = None) -> DSCGains:
    """The gains section as ``DSCGains``, scalars broadcast to n joints (p base parameters for Γ1).

    Args:
        gains: the ``controller.gains`` values (a dict as in a YAML file, or the checked section).
        n: number of joints.
        p: number of base parameters.
        src: the file named in errors.
        source_of: optional ``key -> source`` (errors about ``--set`` values name ``--set``).

    Raises:
        ConfigError: a missing or unknown gain, a non-positive value, a schedule on a Λ or a wrong size, naming
            the key.
    """
    if not isinstance(gains, ExplicitGains):
        try:
            gains = ExplicitGains.model_validate(gains)
        except ValidationError as e:
            raise schema_error(e, src or "<config>", prefix=("controller", "gains")) from None
    return dsc_gains(gains, n, p, source_of or (lambda key: src))
