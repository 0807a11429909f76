"""The ``controller`` section of ``rbf_nn_backstepping``: the DSC's gains it keeps, its two networks, θ̂2(0)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Any, Literal

from pydantic import BeforeValidator, Discriminator, Tag, create_model
from pydantic_core import PydanticCustomError

from fjdsc.controllers.dsc.section import SuggestedGains, SuggestOptions, gains_form
from fjdsc.errors import quoted
from fjdsc.schema_types.section import Section
from fjdsc.schema_types.values import NonNegativeNumber, PositiveVector

#: Link bandwidth [rad/s] of the RBF-NN baseline's default gains (the DSC's suggestion at this bandwidth).
RBF_DEFAULT_BANDWIDTH = 10.0


def _node_count(most: int):
    """A validator of a whole number of nodes in [1, most]."""
    def check(value: Any) -> int:
        if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= most:
            raise PydanticCustomError("fjdsc", "expected a whole number of nodes in [1, {most}], got {got}",
                                      {"most": most, "got": quoted(value)})
        return value
    return BeforeValidator(check)


#: The DSC gains this law keeps (``controller.gains``), per joint, by their ``DSCGains`` names.
RBF_GAIN_NAMES = ("Lambda1", "Lambda2", "Lambda3", "Lambda4", "tau1", "tau2", "Gamma2", "eta2")

if TYPE_CHECKING:
    class RBFGainsSection(Section):
        """``rbf_nn_backstepping`` gains given value by value: one positive vector per name of ``RBF_GAIN_NAMES``."""

        def __getattr__(self, name: str) -> Any: ...
else:
    RBFGainsSection = create_model(
        "RBFGainsSection", __base__=Section,
        __doc__="``rbf_nn_backstepping`` gains given value by value: the DSC's Λ1..Λ4, τ1, τ2 and θ̂2's Γ2, η2.",
        **{name: (PositiveVector, ...) for name in RBF_GAIN_NAMES},
    )


RBFGains = Annotated[
    Annotated[SuggestedGains, Tag("*suggest")] | Annotated[RBFGainsSection, Tag("*explicit")],
    Discriminator(gains_form),
]


class LinkNetworkSection(Section):
    """``controller.network.link``: l1 nodes on the diagonal; range and width per signal (q, q̇, v1, a1)."""

    nodes: Annotated[int, _node_count(200)] | None = None
    range: PositiveVector | None = None
    width: PositiveVector | None = None


class MotorNetworkSection(Section):
    """``controller.network.motor``: a grid of nodes_per_input² centres; range and width per input (δ, α̇2)."""

    nodes_per_input: Annotated[int, _node_count(30)] | None = None
    range: PositiveVector | None = None
    width: PositiveVector | None = None


class NetworkSection(Section):
    """``controller.network``: the two RBF nets and their weight laws; left out, the rules of ``rbf_nn``."""

    link: LinkNetworkSection = LinkNetworkSection()
    motor: MotorNetworkSection = MotorNetworkSection()
    Gamma_W1: PositiveVector | None = None
    Gamma_W2: PositiveVector | None = None
    sigma1: PositiveVector | None = None
    sigma2: PositiveVector | None = None


class FractionSection(Section):
    """``controller.theta_hat0`` of the NN baseline: θ̂2(0) = fraction × K⁻¹ (the weights start at 0)."""

    fraction: NonNegativeNumber = 0.0


class RBFNNSection(Section):
    """``controller`` of type ``rbf_nn_backstepping``: the DSC with RBF networks for the model (``rbf_nn``)."""

    type: Literal["rbf_nn_backstepping"]
    #: The DSC's suggested gains at a link bandwidth of 10 rad/s (``RBF_DEFAULT_BANDWIDTH``): at the DSC's
    #: default of 20 rad/s the networks' pumping of θ̂2 diverges the paper's arm within 0.1 s.
    gains: RBFGains = SuggestedGains(suggest=SuggestOptions(bandwidth=RBF_DEFAULT_BANDWIDTH))
    network: NetworkSection = NetworkSection()
    theta_hat0: FractionSection = FractionSection()
