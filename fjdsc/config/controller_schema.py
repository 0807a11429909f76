"""The ``controller`` and ``compare`` sections of an experiment file: one typed section per controller type.

Part of the schema (``fjdsc.config.schema``, which re-exports these names): the
gains of each law, the DSC's θ̂(0) and projection, the RBF networks, the
section chosen by ``controller.type``, and ``compare``'s per-type sections.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal, Union

from pydantic import AfterValidator, BaseModel, BeforeValidator, ConfigDict, Discriminator, Field, Tag, create_model, model_validator
from pydantic_core import PydanticCustomError

from fjdsc.errors import quoted
from fjdsc.schema_types.section import Section
from fjdsc.schema_types.values import NonNegativeNumber, Number, PositiveNumber, PositiveVector, Vector

GAIN_NAMES = ("Lambda1", "Lambda2", "Lambda3", "Lambda4", "tau1", "tau2",
              "Gamma1", "Gamma2", "Gamma3", "Gamma4", "eta1", "eta2", "eta3", "eta4")
#: The controller type of a config that names none (``fjdsc.controllers.registry.DEFAULT_TYPE``, a test holds them equal).
DEFAULT_CONTROLLER_TYPE = "adaptive_dsc"


class SinSchedule(Section):
    """A gain ``offset + amplitude sin(omega t + phase)`` (the paper's Γ sin(t) of Figure 4)."""

    schedule: Literal["sin"]
    amplitude: PositiveVector
    omega: Number = 1.0
    phase: Number = 0.0
    offset: Vector = 0.0


def _gain_form(value: Any) -> str:
    return "*schedule" if isinstance(value, dict) else "*value"


#: A gain: a positive number, a positive list, or a schedule.
Gain = Annotated[
    Union[Annotated[SinSchedule, Tag("*schedule")], Annotated[PositiveVector, Tag("*value")]],
    Discriminator(_gain_form),
]


class ExplicitGains(Section):
    """``controller.gains`` given value by value (eqs. 10-38); τ are constants [s]."""

    Lambda1: Gain
    Lambda2: Gain
    Lambda3: Gain
    Lambda4: Gain
    tau1: PositiveVector
    tau2: PositiveVector
    Gamma1: Gain
    Gamma2: Gain
    Gamma3: Gain
    Gamma4: Gain
    eta1: Gain
    eta2: Gain
    eta3: Gain
    eta4: Gain


class SuggestOptions(Section):
    """Options of ``fjdsc.controllers.dsc.tuning.suggest.suggest_gains`` (docs/gain_selection.md); what is left out takes its default."""

    bandwidth: PositiveNumber | None = None
    ratio: PositiveNumber | None = None
    error_budget: PositiveNumber | None = None
    adaptation_time: PositiveNumber | None = None
    leakage_bias: PositiveNumber | None = None
    drift_fraction: PositiveNumber | None = None

    @model_validator(mode="after")
    def _ranges(self) -> "SuggestOptions":
        if self.ratio is not None and not self.ratio > 1:
            raise PydanticCustomError("fjdsc", "ratio must be > 1 (each loop faster than the one it serves), got {got}",
                                      {"got": self.ratio})
        if self.drift_fraction is not None and not self.drift_fraction <= 1:
            raise PydanticCustomError("fjdsc", "drift_fraction must be in (0, 1], got {got}", {"got": self.drift_fraction})
        return self

    def given(self) -> dict[str, float]:
        """The options that were set, as keyword arguments of ``suggest_gains``."""
        return {k: v for k, v in self.model_dump().items() if v is not None}


#: Link bandwidth [rad/s] of the RBF-NN baseline's default gains (the DSC's suggestion at this bandwidth).
RBF_DEFAULT_BANDWIDTH = 10.0


class SuggestedGains(Section):
    """``controller.gains: {suggest: {...}}``: gains from the arm's D(q), K, J and reference."""

    suggest: SuggestOptions | None = None

    def options(self) -> dict[str, float]:
        """The procedure's options that were given."""
        return self.suggest.given() if self.suggest is not None else {}


def _gains_form(value: Any) -> str:
    return "*suggest" if isinstance(value, dict) and "suggest" in value else "*explicit"


Gains = Annotated[
    Union[Annotated[SuggestedGains, Tag("*suggest")], Annotated[ExplicitGains, Tag("*explicit")]],
    Discriminator(_gains_form),
]


class ThetaHat0(Section):
    """``controller.theta_hat0``: a fraction of the nominal values, or the four vectors."""

    fraction: NonNegativeNumber | None = None
    theta1: Vector | None = None
    theta2: Vector | None = None
    theta3: Vector | None = None
    theta4: Vector | None = None

    @model_validator(mode="after")
    def _one_form(self) -> "ThetaHat0":
        thetas = {k: getattr(self, k) for k in ("theta1", "theta2", "theta3", "theta4")}
        given = [k for k, v in thetas.items() if v is not None]
        if self.fraction is not None and given:
            raise PydanticCustomError("fjdsc", "give either 'fraction' or explicit theta1..theta4, not both")
        if self.fraction is None:
            if not given:
                raise PydanticCustomError("fjdsc", "give 'fraction' (of nominal) or theta1, theta2, theta3, theta4")
            missing = [k for k, v in thetas.items() if v is None]
            if missing:
                raise PydanticCustomError("fjdsc", "missing {missing} (or give 'fraction')", {"missing": ", ".join(missing)})
        return self


class EstimateBounds(Section):
    """An estimate's interval: ``lower``/``upper`` (a side left out is free), or ``lower_fraction``/``upper_fraction``."""

    lower: Vector | None = None
    upper: Vector | None = None
    lower_fraction: NonNegativeNumber | None = None
    upper_fraction: NonNegativeNumber | None = None

    @model_validator(mode="after")
    def _one_form(self) -> "EstimateBounds":
        given = (fractions := (self.lower_fraction, self.upper_fraction)) != (None, None)
        if (self.lower is None and self.upper is None) != given:
            raise PydanticCustomError("fjdsc", "give lower/upper, or lower_fraction and upper_fraction (of nominal)")
        if given and (None in fractions or fractions[0] > fractions[1]):
            raise PydanticCustomError("fjdsc", "expected both lower_fraction <= upper_fraction, got {lo} and {hi}",
                                      {"lo": quoted(fractions[0]), "hi": quoted(fractions[1])})
        if self.lower is not None and self.upper is not None:  # entry by entry where the sizes agree
            lo, hi = _entries(self.lower), _entries(self.upper)
            lo, hi = (lo * len(hi) if len(lo) == 1 else lo), (hi * len(lo) if len(hi) == 1 else hi)
            if len(lo) == len(hi):  # other sizes: refused against the arm by ``sizing.build_projection``
                for i, (a, b) in enumerate(zip(lo, hi), start=1):
                    if a > b:
                        raise PydanticCustomError("fjdsc", "lower > upper at entry {i} ({a} > {b}): expected lower <= upper",
                                                  {"i": i, "a": f"{a:g}", "b": f"{b:g}"})
        return self


def _entries(value: float | tuple[float, ...]) -> tuple[float, ...]:
    """A checked vector (one number or a tuple) as a tuple."""
    return tuple(value) if isinstance(value, tuple) else (value,)


class ProjectionSection(Section):
    """``controller.projection`` (off by default): intervals for θ̂1 (β̂), θ̂2 (K̂⁻¹), θ̂3 (K̂), θ̂4 (Ĵ); one left out is free."""

    theta1: EstimateBounds | None = None
    theta2: EstimateBounds | None = None
    theta3: EstimateBounds | None = None
    theta4: EstimateBounds | None = None


class ControllerSection(Section):
    """``controller`` of type ``adaptive_dsc`` (the default): the law, its gains, θ̂(0) and an optional projection."""

    type: Literal["adaptive_dsc"] = "adaptive_dsc"
    gains: Gains
    theta_hat0: ThetaHat0 = ThetaHat0(fraction=0.0)
    projection: ProjectionSection | None = None


class DSCKnownSection(Section):
    """``controller`` of type ``dsc_known``: the DSC with the true θ and adaptation off (Γ = η = 0).

    ``gains`` as for ``adaptive_dsc`` (Γ and η are replaced by 0); default: the suggested gains.
    """

    type: Literal["dsc_known"]
    gains: Gains = SuggestedGains()


class LinkGains(Section):
    """Gains of a link-side error law: explicit Kp [1/s^2], Kd [1/s], or the rule's bandwidth [rad/s] and damping.

    Left out, Kp = ω², Kd = 2 ζ ω per joint (ω = ``bandwidth``, default 20 rad/s, pd_gravity's capped by its springs; ζ = ``damping``, default 1).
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


def _node_count(most: int):
    """A validator of a whole number of nodes in [1, most]."""
    def check(value: Any) -> int:
        if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= most:
            raise PydanticCustomError("fjdsc", "expected a whole number of nodes in [1, {most}], got {got}",
                                      {"most": most, "got": quoted(value)})
        return value
    return BeforeValidator(check)


class RBFGainsSection(Section):
    """``rbf_nn_backstepping`` gains given value by value: the DSC's Λ1..Λ4, τ1, τ2 and θ̂2's Γ2, η2."""

    Lambda1: PositiveVector
    Lambda2: PositiveVector
    Lambda3: PositiveVector
    Lambda4: PositiveVector
    tau1: PositiveVector
    tau2: PositiveVector
    Gamma2: PositiveVector
    eta2: PositiveVector


RBFGains = Annotated[
    Union[Annotated[SuggestedGains, Tag("*suggest")], Annotated[RBFGainsSection, Tag("*explicit")]],
    Discriminator(_gains_form),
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


#: The section of each controller type (``fjdsc.controllers.registry`` holds the same names, a test checks).
CONTROLLER_SECTIONS: dict[str, type[Section]] = {
    "adaptive_dsc": ControllerSection,
    "dsc_known": DSCKnownSection,
    "computed_torque_rigid": ComputedTorqueSection,
    "pd_gravity": PDGravitySection,
    "singular_perturbation": SingularPerturbationSection,
    "rbf_nn_backstepping": RBFNNSection,
}


class UnknownController(BaseModel):
    """A ``controller`` whose type is none of the known ones: its error lists them."""

    model_config = ConfigDict(extra="ignore", frozen=True)
    type: Literal[tuple(CONTROLLER_SECTIONS)]  # type: ignore[valid-type]


def _controller_form(value: Any) -> str:
    kind = value.get("type", DEFAULT_CONTROLLER_TYPE) if isinstance(value, dict) else DEFAULT_CONTROLLER_TYPE
    return f"*{kind}" if isinstance(kind, str) and kind in CONTROLLER_SECTIONS else "*unknown"


#: ``controller``: one section per type, chosen by ``type`` (default ``adaptive_dsc``).
AnyController = Annotated[
    Union[tuple(Annotated[section, Tag(f"*{name}")] for name, section in CONTROLLER_SECTIONS.items())
          + (Annotated[UnknownController, Tag("*unknown")],)],  # type: ignore[valid-type]
    Discriminator(_controller_form),
]


def _compare_entry(kind: str, section: type[Section]) -> type[Section]:
    """``compare.<kind>``: the section of controller ``kind`` with ``type`` implied."""
    return create_model(f"Compare_{kind}", __base__=section, __doc__=f"``compare.{kind}``: {section.__doc__}",
                        type=(Literal[kind], kind))  # type: ignore[call-overload]


def _once_each(kinds: list[str]) -> list[str]:
    """``compare.controllers`` names each type once (two runs of one type would share a run folder)."""
    repeated = sorted({k for k in kinds if kinds.count(k) > 1})
    if repeated:
        raise PydanticCustomError("fjdsc", "names {names} twice: expected each controller type once",
                                  {"names": ", ".join(repeated)})
    return kinds


#: ``compare.controllers``: a list of known controller types, each once.
ControllerList = Annotated[list[Literal[tuple(CONTROLLER_SECTIONS)]], Field(min_length=1),  # type: ignore[valid-type]
                           AfterValidator(_once_each)]

#: ``compare``: which controllers ``fjdsc compare`` runs, and each one's section (its gains), by type.
CompareSection = create_model(
    "CompareSection", __base__=Section,
    __doc__="``compare``: ``controllers`` (default: every type) and, per type, its ``controller`` section without "
            "``type`` (e.g. ``pd_gravity: {gains: {bandwidth: 5}}``); a type left out takes its documented default.",
    controllers=(ControllerList | None, None),
    **{kind: (_compare_entry(kind, section) | None, None) for kind, section in CONTROLLER_SECTIONS.items()},
)
