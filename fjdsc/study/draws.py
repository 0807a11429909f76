"""Random draws of a study: ``uniform``, ``normal`` and ``lognormal`` per dotted key, seeded per run.

Run ``i`` of a study with seed ``s`` draws from ``numpy.random.default_rng(run_seed(s, i))``,
key after key in the order of the study file, so a run's values depend on its index and
the study seed only (not on which worker ran it, nor on the runs before it).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from pydantic import field_validator, model_validator
from pydantic_core import PydanticCustomError

from fjdsc.config.schema import Section

#: The distributions a draw may name, and the meaning of their two numbers.
DISTRIBUTIONS = {
    "uniform": "[low, high]",
    "normal": "[mean, standard deviation]",
    "lognormal": "[mu, sigma] of the underlying normal (the value is exp(N(mu, sigma)))",
}


class Draw(Section):
    """One random value: exactly one of ``uniform``, ``normal``, ``lognormal``; ``size`` entries (default a scalar).

    Attributes:
        uniform: [low, high], low < high.
        normal: [mean, standard deviation >= 0].
        lognormal: [mu, sigma >= 0] of log(value).
        size: draw a list of this many independent values (one per joint, say) instead of one.
    """

    uniform: tuple[float, float] | None = None
    normal: tuple[float, float] | None = None
    lognormal: tuple[float, float] | None = None
    size: int | None = None

    @field_validator("size")
    @classmethod
    def _size(cls, value: int | None) -> int | None:
        if value is not None and not 1 <= value <= 10_000:
            raise PydanticCustomError("fjdsc", "expected a size of 1 to 10000 values, got {got}", {"got": value})
        return value

    @model_validator(mode="after")
    def _one_distribution(self) -> Draw:
        named = [name for name in DISTRIBUTIONS if getattr(self, name) is not None]
        if len(named) != 1:
            raise PydanticCustomError("fjdsc", "expected exactly one of {names}, got {got}",
                                      {"names": ", ".join(DISTRIBUTIONS), "got": ", ".join(named) or "none"})
        a, b = getattr(self, named[0])
        if not (np.isfinite(a) and np.isfinite(b)):
            raise PydanticCustomError("fjdsc", "{name}: expected finite numbers, got {got}",
                                      {"name": named[0], "got": [a, b]})
        if named[0] == "uniform" and not a < b:
            raise PydanticCustomError(
                "fjdsc", "uniform: expected [low, high] with low < high, got {got}", {"got": [a, b]}
            )
        if named[0] != "uniform" and b < 0:
            raise PydanticCustomError(
                "fjdsc", "{name}: expected a spread >= 0, got {got}", {"name": named[0], "got": b}
            )
        return self

    @property
    def distribution(self) -> str:
        """The distribution's name."""
        return next(name for name in DISTRIBUTIONS if getattr(self, name) is not None)

    def sample(self, rng: np.random.Generator) -> Any:
        """One value (a float, or a list of ``size`` floats) from ``rng``."""
        a, b = getattr(self, self.distribution)
        shape = None if self.size is None else self.size
        if self.distribution == "uniform":
            value = rng.uniform(a, b, shape)
        elif self.distribution == "normal":
            value = rng.normal(a, b, shape)
        else:
            value = rng.lognormal(a, b, shape)
        return [float(v) for v in value] if shape is not None else float(value)

    def describe(self) -> str:
        """``uniform [70, 130]`` (with ``x2`` for a size)."""
        a, b = getattr(self, self.distribution)
        return f"{self.distribution} [{a:g}, {b:g}]" + (f" x{self.size}" if self.size else "")


def run_seed(study_seed: int, index: int) -> int:
    """The seed of run ``index`` (0-based) of a study seeded ``study_seed``: 32 bits of ``SeedSequence``."""
    return int(np.random.SeedSequence([int(study_seed), int(index)]).generate_state(1)[0])


def draw_values(draws: dict[str, Draw], seed: int) -> dict[str, Any]:
    """Each drawn key's value for a run of seed ``seed``, keys in the study file's order."""
    rng = np.random.default_rng(seed)
    return {key: draw.sample(rng) for key, draw in draws.items()}
