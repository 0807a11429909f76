"""Sizes checked once against the loaded arm: n joints, p base parameters.

Every per-joint value of an experiment (one number for all joints, or one per
joint) becomes an array of length n here, and the gains become ``DSCGains``;
a wrong length is a ``ConfigError`` naming the dotted key and the expected size.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from pydantic import ValidationError

from fjdsc.controllers import DSCGains
from fjdsc.errors import ConfigError, GainError
from fjdsc.controllers.dsc.schedule import Constant, Sinusoidal
from fjdsc.config.loading import gain_named_by, schema_error
from fjdsc.config.schema import GAIN_NAMES, ExplicitGains, SinSchedule


def sized(value: Any, size: int, key: str, source: str | None = None, what: str = "") -> np.ndarray:
    """A scalar broadcast to ``size`` entries, or a list that has exactly ``size``.

    Raises:
        ConfigError: a list of another length, naming the key and the size expected.
    """
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        return np.full(size, float(arr))
    if arr.shape != (size,):
        per = f" (one per {what})" if what else ""
        facts = dict(source=source, key=key, expected=f"{size} entries", got=str(arr.size))
        message = f"expected a scalar or {size} entries{per}, got {arr.size}"
        gain = gain_named_by(key)
        raise GainError(message, gain=gain, **facts) if gain else ConfigError(message, **facts)
    return arr.copy()


def vector_for_joints(value: Any, n: int, src: str | None, key: str) -> np.ndarray:
    """A scalar or list given for each of n joints, as an array of length n."""
    return sized(value, n, key, src, "joint")


def gain_size(name: str, n: int, p: int) -> int:
    """Entries of a gain: p for Γ1 (one per base parameter), 1 for each η, n for the others."""
    return 1 if name.startswith("eta") else (p if name == "Gamma1" else n)


def build_gains(gains: dict | ExplicitGains, n: int, p: int, src: str | None = "<config>",
                source_of=None) -> DSCGains:
    """The gains section as ``DSCGains``, scalars broadcast to n joints (p base parameters for Γ1).

    Args:
        gains: the ``controller.gains`` values (a dict as in a YAML file, or the checked section).
        n: number of joints.
        p: number of base parameters.
        src: the file named in errors.
        source_of: optional ``key -> source`` (errors about ``--set`` values name ``--set``).

    Raises:
        ConfigError: a missing or unknown gain, a non-positive value or a wrong size, naming the key.
    """
    if not isinstance(gains, ExplicitGains):

        try:
            gains = ExplicitGains.model_validate(gains)
        except ValidationError as e:
            raise schema_error(e, src or "<config>", prefix=("controller", "gains")) from None
    out = {}
    for name in GAIN_NAMES:
        key = f"controller.gains.{name}"
        where = source_of(key) if source_of else src
        size = gain_size(name, n, p)
        what = "base parameter" if name == "Gamma1" else "" if size == 1 else "joint"
        value = getattr(gains, name)
        if name.startswith("tau"):
            out[name] = sized(value, size, key, where, what)
        elif isinstance(value, SinSchedule):
            out[name] = Sinusoidal(sized(value.amplitude, size, f"{key}.amplitude", where, what), value.omega,
                                   value.phase, sized(value.offset, size, f"{key}.offset", where, what))
        else:
            out[name] = Constant(sized(value, size, key, where, what))
    return DSCGains(**out)


def build_projection(section, nominal, n: int, p: int, source_of=None) -> tuple[np.ndarray, np.ndarray] | None:
    """``controller.projection`` as (lower, upper) of θ̂1..θ̂4 stacked (±inf where unbounded), or None when not given.

    Args:
        section: the checked ``ProjectionSection`` or None.
        nominal: the true θ1..θ4 (``ThetaHat``), for ``lower_fraction``/``upper_fraction``.
        n: number of joints.
        p: number of base parameters.
        source_of: optional ``key -> source`` for errors.

    Raises:
        ConfigError: a bound of the wrong size, or lower > upper, naming the key.
    """
    if section is None:
        return None
    lower, upper = [], []
    for name, size in (("theta1", p), ("theta2", n), ("theta3", n), ("theta4", n)):
        key = f"controller.projection.{name}"
        where = source_of(key) if source_of else "<config>"
        bounds = getattr(section, name)
        if bounds is None:
            lo, hi = np.full(size, -np.inf), np.full(size, np.inf)
        elif bounds.lower_fraction is not None:  # of nominal; a negative nominal entry swaps the ends
            value = np.asarray(getattr(nominal, name), dtype=float)
            a, b = bounds.lower_fraction * value, bounds.upper_fraction * value
            lo, hi = np.minimum(a, b), np.maximum(a, b)
        else:
            what = "base parameter" if name == "theta1" else "joint"
            lo = np.full(size, -np.inf) if bounds.lower is None else sized(bounds.lower, size, f"{key}.lower", where, what)
            hi = np.full(size, np.inf) if bounds.upper is None else sized(bounds.upper, size, f"{key}.upper", where, what)
            bad = np.flatnonzero(lo > hi)
            if bad.size:
                i = int(bad[0])
                raise ConfigError(f"lower > upper at entry {i + 1} ({lo[i]:g} > {hi[i]:g}): expected lower <= upper",
                                  source=where, key=key)
        lower.append(lo)
        upper.append(hi)
    return np.concatenate(lower), np.concatenate(upper)
