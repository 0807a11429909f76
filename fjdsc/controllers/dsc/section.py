"""The ``controller`` sections of the adaptive DSC (``adaptive_dsc``) and of ``dsc_known``.

The gains ``controller.gains`` are given value by value (``ExplicitGains``, derived from the one declaration
``DSCGains``: names, and which may follow a time schedule) or asked for (``SuggestedGains``); then θ̂(0) and
an optional projection. Sizes against the arm are checked when the controller is built (``dsc/build.py``).
"""

from __future__ import annotations

from dataclasses import fields
from typing import TYPE_CHECKING, Annotated, Any, Literal

from pydantic import BeforeValidator, Discriminator, Tag, create_model, model_validator
from pydantic_core import PydanticCustomError

from fjdsc.controllers.dsc.gains import GAIN_NAMES, DSCGains
from fjdsc.errors import quoted
from fjdsc.schema_types.section import Section
from fjdsc.schema_types.values import (
    NonNegativeNumber,
    Number,
    PositiveNumber,
    PositiveVector,
    Vector,
    vector,
)

__all__ = ["GAIN_NAMES", "ControllerSection", "DSCKnownSection", "ExplicitGains", "Gain", "Gains", "ProjectionSection",
           "SinSchedule", "SuggestOptions", "SuggestedGains", "ThetaHat0", "gain_named_by"]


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
    Annotated[SinSchedule, Tag("*schedule")] | Annotated[PositiveVector, Tag("*value")],
    Discriminator(_gain_form),
]


def _constant_gain(value: Any) -> Any:
    """A positive number or list; a schedule is refused (a Λ(t) would make a1 = q̈_d − Λ1 (q̇ − q̇_d) miss −Λ̇1 q̃)."""
    if isinstance(value, dict):
        raise PydanticCustomError("fjdsc", "expected a constant (a positive number or list): only the Gamma and eta "
                                  "gains may vary in time")
    return vector(value, positive=True)


#: A gain that stays constant: a positive number or a positive list.
ConstantGain = Annotated[Any, BeforeValidator(_constant_gain)]


def _explicit_field(name: str, schedulable: bool) -> Any:
    """The type of ``controller.gains.<name>``: τ a positive vector, a schedulable gain ``Gain``, the others
    constant."""
    return Gain if schedulable else PositiveVector if name.startswith("tau") else ConstantGain


if TYPE_CHECKING:
    class ExplicitGains(Section):
        """``controller.gains`` given value by value: one field per gain of ``DSCGains`` (built below)."""

        def __getattr__(self, name: str) -> Any: ...
else:  # the fields of ``DSCGains``, in its order
    ExplicitGains = create_model(
        "ExplicitGains", __base__=Section,
        __doc__="``controller.gains`` given value by value (eqs. 10-38); τ and Λ are constants, Γ and η may be "
                "schedules.",
        **{f.name: (_explicit_field(f.name, f.metadata["schedulable"]), ...) for f in fields(DSCGains)},
    )


def gain_named_by(key: str | None) -> str | None:
    """The gain a dotted key is about (``controller.gains.Gamma1.amplitude`` -> ``Gamma1``), or None."""
    parts = (key or "").split(".")
    return parts[2] if len(parts) >= 3 and parts[:2] == ["controller", "gains"] and parts[2] in GAIN_NAMES else None


class SuggestOptions(Section):
    """Options of ``fjdsc.controllers.dsc.tuning.suggest.suggest_gains`` (docs/gain_selection.md); what is left out
    takes its default."""

    bandwidth: PositiveNumber | None = None
    ratio: PositiveNumber | None = None
    error_budget: PositiveNumber | None = None
    adaptation_time: PositiveNumber | None = None
    leakage_bias: PositiveNumber | None = None
    drift_fraction: PositiveNumber | None = None

    @model_validator(mode="after")
    def _ranges(self) -> SuggestOptions:
        if self.ratio is not None and not self.ratio > 1:
            raise PydanticCustomError("fjdsc", "ratio must be > 1 (each loop faster than the one it serves), got {got}",
                                      {"got": self.ratio})
        if self.drift_fraction is not None and not self.drift_fraction <= 1:
            raise PydanticCustomError("fjdsc", "drift_fraction must be in (0, 1], got {got}",
                                      {"got": self.drift_fraction})
        return self

    def given(self) -> dict[str, float]:
        """The options that were set, as keyword arguments of ``suggest_gains``."""
        return {k: v for k, v in self.model_dump().items() if v is not None}


class SuggestedGains(Section):
    """``controller.gains: {suggest: {...}}``: gains from the arm's D(q), K, J and reference."""

    suggest: SuggestOptions | None = None

    def options(self) -> dict[str, float]:
        """The procedure's options that were given."""
        return self.suggest.given() if self.suggest is not None else {}


def gains_form(value: Any) -> str:
    """The member of a gains union ``value`` is: ``*suggest`` (a mapping with ``suggest`` when read, a
    ``SuggestedGains`` when written back) or ``*explicit``."""
    suggested = isinstance(value, SuggestedGains) or (isinstance(value, dict) and "suggest" in value)
    return "*suggest" if suggested else "*explicit"


Gains = Annotated[
    Annotated[SuggestedGains, Tag("*suggest")] | Annotated[ExplicitGains, Tag("*explicit")],
    Discriminator(gains_form),
]


class ThetaHat0(Section):
    """``controller.theta_hat0``: a fraction of the nominal values, or the four vectors."""

    fraction: NonNegativeNumber | None = None
    theta1: Vector | None = None
    theta2: Vector | None = None
    theta3: Vector | None = None
    theta4: Vector | None = None

    @model_validator(mode="after")
    def _one_form(self) -> ThetaHat0:
        thetas = {k: getattr(self, k) for k in ("theta1", "theta2", "theta3", "theta4")}
        given = [k for k, v in thetas.items() if v is not None]
        if self.fraction is not None and given:
            raise PydanticCustomError("fjdsc", "give either 'fraction' or explicit theta1..theta4, not both")
        if self.fraction is None:
            if not given:
                raise PydanticCustomError("fjdsc", "give 'fraction' (of nominal) or theta1, theta2, theta3, theta4")
            missing = [k for k, v in thetas.items() if v is None]
            if missing:
                raise PydanticCustomError("fjdsc", "missing {missing} (or give 'fraction')",
                                          {"missing": ", ".join(missing)})
        return self


class EstimateBounds(Section):
    """An estimate's interval: ``lower``/``upper`` (a side left out is free), or
    ``lower_fraction``/``upper_fraction``."""

    lower: Vector | None = None
    upper: Vector | None = None
    lower_fraction: NonNegativeNumber | None = None
    upper_fraction: NonNegativeNumber | None = None

    @model_validator(mode="after")
    def _one_form(self) -> EstimateBounds:
        low, high = self.lower_fraction, self.upper_fraction
        given = (low, high) != (None, None)
        if (self.lower is None and self.upper is None) != given:
            raise PydanticCustomError("fjdsc", "give lower/upper, or lower_fraction and upper_fraction (of nominal)")
        if given and (low is None or high is None or low > high):
            raise PydanticCustomError("fjdsc", "expected both lower_fraction <= upper_fraction, got {lo} and {hi}",
                                      {"lo": quoted(low), "hi": quoted(high)})
        if self.lower is not None and self.upper is not None:  # entry by entry where the sizes agree
            lo, hi = _entries(self.lower), _entries(self.upper)
            lo, hi = (lo * len(hi) if len(lo) == 1 else lo), (hi * len(lo) if len(hi) == 1 else hi)
            if len(lo) == len(hi):  # other sizes: refused against the arm by ``dsc.build.projection_bounds``
                for i, (a, b) in enumerate(zip(lo, hi), start=1):
                    if a > b:
                        raise PydanticCustomError(
                            "fjdsc", "lower > upper at entry {i} ({a} > {b}): expected lower <= upper",
                            {"i": i, "a": f"{a:g}", "b": f"{b:g}"})
        return self


def _entries(value: float | tuple[float, ...]) -> tuple[float, ...]:
    """A checked vector (one number or a tuple) as a tuple."""
    return tuple(value) if isinstance(value, tuple) else (value,)


class ProjectionSection(Section):
    """``controller.projection`` (off by default): intervals for θ̂1 (β̂), θ̂2 (K̂⁻¹), θ̂3 (K̂), θ̂4 (Ĵ); one left out
    is free."""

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
