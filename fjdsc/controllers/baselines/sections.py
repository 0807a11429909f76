"""The ``controller`` sections of the baselines: link-side error gains (a rule's bandwidth, or Kp, Kd, Kv)."""

from __future__ import annotations

from typing import Any, Literal

from fjdsc.schema_types.section import Section
from fjdsc.schema_types.values import PositiveNumber, PositiveVector


class LinkGains(Section):
    """Gains of a link-side error law: explicit Kp [1/s^2], Kd [1/s], or the rule's bandwidth [rad/s] and damping.

    Left out, Kp = ω², Kd = 2 ζ ω per joint (ω = ``bandwidth``, default 20 rad/s, pd_gravity's capped by its
    springs; ζ = ``damping``, default 1).
    """

    bandwidth: PositiveNumber | None = None
    damping: PositiveNumber | None = None
    Kp: PositiveVector | None = None
    Kd: PositiveVector | None = None

    def given(self) -> dict[str, Any]:
        """The keys that were set, as keyword arguments of the controller's ``for_arm``."""
        return {k: v for k, v in self.model_dump().items() if v is not None}


class CompositeGains(LinkGains):
    """``singular_perturbation`` gains: those of the rigid law plus the fast damping Kv [N.m.s/rad].

    Left out, Kv = 2 ζ_f √(K J) per joint (ζ_f = ``fast_damping``, default 0.7).
    """

    fast_damping: PositiveNumber | None = None
    Kv: PositiveVector | None = None


class ComputedTorqueSection(Section):
    """``controller`` of type ``computed_torque_rigid``: the rigid-model computed torque."""

    type: Literal["computed_torque_rigid"]
    gains: LinkGains = LinkGains()


class PDGravitySection(Section):
    """``controller`` of type ``pd_gravity``: motor-side PD with gravity compensation (Tomei 1991).

    Here Kp [N.m/rad] and Kd [N.m.s/rad] are motor-side torque gains; left out, they follow the
    rule in ``fjdsc.controllers.baselines.pd_gravity``.
    """

    type: Literal["pd_gravity"]
    gains: LinkGains = LinkGains()


class SingularPerturbationSection(Section):
    """``controller`` of type ``singular_perturbation``: Spong's composite control (1987)."""

    type: Literal["singular_perturbation"]
    gains: CompositeGains = CompositeGains()
