"""``rbf_nn_backstepping`` from its checked section: the DSC's Λ, τ, Γ2, η2 (given or suggested) and its networks."""

from __future__ import annotations

from typing import TYPE_CHECKING

from fjdsc.controllers.dsc.build import suggested_gains
from fjdsc.controllers.dsc.section import SuggestedGains
from fjdsc.controllers.plugin import BuildContext
from fjdsc.errors import ConfigError, FjdscError

if TYPE_CHECKING:
    from fjdsc.controllers.rbf_nn.controller import RBFNNBackstepping


def rbf_nn(cls: type[RBFNNBackstepping], ctx: BuildContext, section) -> tuple[RBFNNBackstepping, dict]:
    """The RBF-NN baseline of ``controller`` (``RBFNNSection``) and the gains and networks it used."""
    gains_cfg = section.gains
    if isinstance(gains_cfg, SuggestedGains):  # the DSC's suggestion; η2 by the baseline's own rule
        gains = {**suggested_gains(ctx, gains_cfg), "eta2": None}
    else:
        gains = gains_cfg.model_dump()
    network = section.network.model_dump(exclude_none=True)
    try:
        controller = cls.for_arm(ctx.rigid, ctx.plant, ctx.reference, gains, network, section.theta_hat0.fraction)
    except FjdscError as e:
        key = getattr(e, "key", None) or "controller.gains"
        raise ConfigError(str(e), source=ctx.source_of(key), key=key) from e
    return controller, controller.gains_used()
