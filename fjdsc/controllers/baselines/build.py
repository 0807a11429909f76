"""A baseline from its checked section: its rule's gains (``for_arm``), overridden by the section's keys."""

from __future__ import annotations

from typing import Any

from fjdsc.controllers.base import Controller
from fjdsc.controllers.plugin import BuildContext
from fjdsc.errors import ConfigError, FjdscError


def for_arm(cls: Any, ctx: BuildContext, section) -> tuple[Controller, dict]:
    """``cls.for_arm(rigid, plant, reference, **given gains)`` and the gains it applied (``gains_used``).

    Raises:
        ConfigError: a gain the rule refuses, naming its key (``controller.gains.<name>``) and source.
    """
    try:
        controller = cls.for_arm(ctx.rigid, ctx.plant, ctx.reference, **section.gains.given())
    except FjdscError as e:
        key = getattr(e, "key", None) or "controller.gains"
        raise ConfigError(getattr(e, "message", str(e)), source=ctx.source_of(key), key=key) from e
    return controller, controller.gains_used()
