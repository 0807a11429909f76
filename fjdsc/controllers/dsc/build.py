"""The adaptive DSC and ``dsc_known`` from their checked sections: gains (given or suggested), θ̂(0), projection.

Every size is checked against the arm here (n joints, p base parameters), each error naming its dotted key
and the file (or ``--set``) that gave it.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from fjdsc.controllers.dsc.gains import GAIN_NAMES, DSCGains, ThetaHat, gain_sizes
from fjdsc.controllers.dsc.law import Projection
from fjdsc.controllers.dsc.schedule import Constant, Sinusoidal
from fjdsc.controllers.dsc.section import SinSchedule, SuggestedGains
from fjdsc.controllers.dsc.tuning.defaults import (
    DEFAULT_BANDWIDTH,  # of ``gains: {suggest: {}}``, as ``fjdsc gains``
)
from fjdsc.controllers.plugin import BuildContext
from fjdsc.errors import ConfigError, FjdscError, FjdscWarning
from fjdsc.validation.sizes import sized, vector_for_joints

if TYPE_CHECKING:
    from fjdsc.controllers.dsc.controller import AdaptiveDSC
    from fjdsc.controllers.dsc.known import DSCKnown

#: ``dotted key -> source`` named in errors
SourceOf = Callable[[str], "str | None"]


def dsc_gains(gains: Any, n: int, p: int, source_of: SourceOf) -> DSCGains:
    """``controller.gains`` (the checked ``ExplicitGains``, or a mapping of plain values) as ``DSCGains``.

    Scalars are broadcast to n joints (p base parameters for Γ1, one entry for each η).

    Raises:
        GainError: a value of the wrong size, naming the gain's key.
    """
    values = gains if isinstance(gains, dict) else {name: getattr(gains, name) for name in GAIN_NAMES}
    out: dict[str, Any] = {}
    for name, size in gain_sizes(n, p).items():
        key = f"controller.gains.{name}"
        where = source_of(key)
        what = "base parameter" if name == "Gamma1" else "" if size == 1 else "joint"
        value = values[name]
        if name.startswith("tau"):
            out[name] = sized(value, size, key, where, what, gain=name)
        elif isinstance(value, SinSchedule):
            out[name] = Sinusoidal(sized(value.amplitude, size, f"{key}.amplitude", where, what, gain=name),
                                   value.omega, value.phase,
                                   sized(value.offset, size, f"{key}.offset", where, what, gain=name))
        else:
            out[name] = Constant(sized(value, size, key, where, what, gain=name))
    return DSCGains(**out)


def projection_bounds(section, nominal: ThetaHat, n: int, p: int,
                      source_of: SourceOf) -> Projection | None:
    """``controller.projection`` as the intervals (lower, upper) of θ̂1..θ̂4 stacked (±inf where unbounded), or None
    when not given.

    Args:
        section: the checked ``ProjectionSection`` or None.
        nominal: the true θ1..θ4, for ``lower_fraction``/``upper_fraction``.
        n: number of joints; p: number of base parameters.
        source_of: ``key -> source`` for errors.

    Raises:
        ConfigError: a bound of the wrong size, or lower > upper, naming the key.
    """
    if section is None:
        return None
    lower, upper = [], []
    for name, size in (("theta1", p), ("theta2", n), ("theta3", n), ("theta4", n)):
        key = f"controller.projection.{name}"
        where = source_of(key)
        bounds = getattr(section, name)
        if bounds is None:
            lo, hi = np.full(size, -np.inf), np.full(size, np.inf)
        elif bounds.lower_fraction is not None:  # of nominal; a negative nominal entry swaps the ends
            value = np.asarray(getattr(nominal, name), dtype=float)
            a, b = bounds.lower_fraction * value, bounds.upper_fraction * value
            lo, hi = np.minimum(a, b), np.maximum(a, b)
        else:
            what = "base parameter" if name == "theta1" else "joint"
            lo = (np.full(size, -np.inf) if bounds.lower is None
                  else sized(bounds.lower, size, f"{key}.lower", where, what))
            hi = (np.full(size, np.inf) if bounds.upper is None
                  else sized(bounds.upper, size, f"{key}.upper", where, what))
            bad = np.flatnonzero(lo > hi)
            if bad.size:
                i = int(bad[0])
                raise ConfigError(f"lower > upper at entry {i + 1} ({lo[i]:g} > {hi[i]:g}): expected lower <= upper",
                                  source=where, key=key)
        lower.append(lo)
        upper.append(hi)
    return Projection(np.concatenate(lower), np.concatenate(upper))


def suggested_gains(ctx: BuildContext, gains_cfg: SuggestedGains, stacklevel: int = 4) -> dict:
    """The DSC gains of ``fjdsc gains`` for this arm and mode (its notes issued as warnings).

    Args:
        stacklevel: of the warnings: the frame of ``experiment.build``'s caller.
    """
    from fjdsc.controllers.dsc.tuning.suggest import suggest_gains

    options = gains_cfg.options()
    bandwidth = options.pop("bandwidth", DEFAULT_BANDWIDTH)
    suggestion = suggest_gains(ctx.rigid, ctx.plant.stiffness, ctx.plant.motor_inertia, ctx.reference, bandwidth,
                               base=ctx.base, sample_rate=ctx.sample_rate, **options)
    for note in suggestion.notes:
        warnings.warn(f"{ctx.name}: suggested gains: {note}", FjdscWarning, stacklevel=stacklevel)
    return suggestion.gains


def _gains(ctx: BuildContext, section) -> tuple[DSCGains, dict]:
    """The section's gains as ``DSCGains`` and as written to the run's config (the suggested ones when asked for)."""
    n, p = ctx.rigid.n, ctx.base.count
    if isinstance(section.gains, SuggestedGains):
        used = suggested_gains(ctx, section.gains, stacklevel=5)  # through _gains and the builder
        where = ctx.source_of("controller.gains")
        return dsc_gains(used, n, p, lambda key: where), used
    return dsc_gains(section.gains, n, p, ctx.source_of), ctx.raw["gains"]


def adaptive_dsc(cls: type[AdaptiveDSC], ctx: BuildContext, section) -> tuple[AdaptiveDSC, dict]:
    """The adaptive DSC of ``controller`` (``ControllerSection``) and the gains it used."""
    src, n, p = ctx.source_of, ctx.rigid.n, ctx.base.count
    gains, used = _gains(ctx, section)
    try:
        est = section.theta_hat0
        if est.fraction is not None:
            theta_hat0 = ThetaHat.fraction_of(ctx.nominal, est.fraction)
        else:
            key = "controller.theta_hat0"
            theta_hat0 = ThetaHat(
                _exact(est.theta1, p, src(f"{key}.theta1"), f"{key}.theta1", "base parameter"),
                *(vector_for_joints(getattr(est, k), n, src(f"{key}.{k}"), f"{key}.{k}")
                  for k in ("theta2", "theta3", "theta4")),
            )
        projection = projection_bounds(section.projection, ctx.nominal, n, p, src)
        return cls(ctx.rigid, ctx.base, gains, theta_hat0, ctx.reference, projection), used
    except ConfigError:
        raise
    except FjdscError as e:
        raise ConfigError(str(e), source=src("controller.gains"), key="controller.gains") from e


def dsc_known(cls: type[DSCKnown], ctx: BuildContext, section) -> tuple[DSCKnown, dict]:
    """``dsc_known`` of ``controller`` (``DSCKnownSection``): the DSC on the true θ, and the gains it used."""
    gains, used = _gains(ctx, section)
    try:
        return cls(ctx.rigid, ctx.base, gains, ctx.nominal, ctx.reference), used
    except ConfigError:
        raise
    except FjdscError as e:
        raise ConfigError(str(e), source=ctx.source_of("controller.gains"), key="controller.gains") from e


def _exact(value, size: int, src: str | None, key: str, what: str) -> np.ndarray:
    arr = np.atleast_1d(np.asarray(value, dtype=float))
    if arr.shape != (size,):
        raise ConfigError(f"expected {size} entries (one per {what}), got {arr.size}", source=src, key=key)
    return arr
