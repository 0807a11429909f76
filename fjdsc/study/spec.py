"""The study file, typed: what a study runs, checked before any run starts.

.. code-block:: yaml

    name: sample_rate                    # optional, the file's stem by default
    description: error against sample rate
    base: sampled/paper_arm_1khz         # a bundled config or a file (relative to this one)
    set:                                 # fixed overrides, dotted keys as --set takes them
      simulation.duration: 2.0
    grid:                                # every combination of these values
      simulation.sample_rate: [1000, 2000, 5000]
      controller.type: [adaptive_dsc, pd_gravity]
    draws:                               # random values per run
      joints.stiffness: {uniform: [70, 130]}
    repeat: 10                           # runs per grid point (draws differ, seeds differ)
    seed: 1                              # the study seed; run i's seed derives from it and i
    seed_key: null                       # a dotted key that receives each run's seed (a noise seed)
    torque_limit: null                   # [N.m] a run whose peak |u| exceeds it is counted in study.md

An unknown key, an empty grid, a repeat below 1, a key given twice (in ``set``,
``grid`` or ``draws``) or a malformed draw is a ``ConfigError`` naming the study
file and the key. Whether each dotted key exists in the experiment schema is
checked on the first run's config, before any run starts (``fjdsc.study.plan``).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

from pydantic import AfterValidator, ValidationError, field_validator, model_validator
from pydantic_core import PydanticCustomError

from fjdsc.config import resolve_config_path, schema_error
from fjdsc.config.names import check_file_kind
from fjdsc.config.schema import Section
from fjdsc.errors import ConfigError, quoted
from fjdsc.files.paths import check_run_name
from fjdsc.files.yaml_file import read_yaml
from fjdsc.schema_types.values import PositiveNumber, Text
from fjdsc.study.draws import Draw

#: Most runs one study may plan (a million-run table is a cluster's job, not one file's).
MAX_RUNS = 1_000_000


def _dotted(key: Any) -> str:
    """A dotted key such as ``simulation.sample_rate`` (no empty part, no ``extends``)."""
    if not isinstance(key, str) or not key or len(key) > 256 or not all(key.split(".")) or not key.isprintable():
        raise PydanticCustomError("fjdsc", "expected a dotted config key such as simulation.sample_rate, got {got}",
                                  {"got": quoted(key)})
    if key.split(".")[0] in ("extends", "name"):
        raise PydanticCustomError("fjdsc", "'{key}' cannot vary in a study", {"key": key})
    return key


def _non_empty(values: list[Any]) -> list[Any]:
    if not values:
        raise PydanticCustomError("fjdsc", "expected a non-empty list of values, got []")
    return values


#: A grid key's values: a non-empty list.
GridValues = Annotated[list[Any], AfterValidator(_non_empty)]


class StudyFile(Section):
    """The keys of a study file (see the module docstring)."""

    name: Text | None = None
    description: str = ""
    base: Text
    set: dict[str, Any] = {}
    grid: dict[str, GridValues] = {}
    draws: dict[str, Draw] = {}
    repeat: int = 1
    seed: int = 0
    seed_key: str | None = None
    torque_limit: PositiveNumber | None = None

    @field_validator("set", "grid", "draws", mode="before")
    @classmethod
    def _keys(cls, value: Any) -> Any:
        if isinstance(value, dict):
            for key in value:
                _dotted(key)
        return value

    @field_validator("repeat")
    @classmethod
    def _repeat(cls, value: int) -> int:
        if value < 1:
            raise PydanticCustomError("fjdsc", "expected at least 1 run per grid point, got {got}", {"got": value})
        return value

    @field_validator("seed")
    @classmethod
    def _seed(cls, value: int) -> int:
        if not 0 <= value < 2**63:
            raise PydanticCustomError("fjdsc", "expected a seed from 0 to 2^63 - 1, got {got}", {"got": value})
        return value

    @field_validator("seed_key")
    @classmethod
    def _seed_key(cls, value: str | None) -> str | None:
        return None if value is None else _dotted(value)

    @model_validator(mode="after")
    def _each_key_once(self) -> StudyFile:
        seen: dict[str, str] = {}
        for section in ("set", "grid", "draws"):
            for key in getattr(self, section):
                for other, where in seen.items():
                    if key == other or key.startswith(other + ".") or other.startswith(key + "."):
                        raise PydanticCustomError("fjdsc", "'{key}' is given in {where} and in {section}; give it once",
                                                  {"key": key, "where": where, "section": section})
                seen[key] = section
        if self.seed_key in seen:
            raise PydanticCustomError("fjdsc", "seed_key '{key}' is also in {where}",
                                      {"key": self.seed_key, "where": seen[self.seed_key]})
        return self


@dataclass(frozen=True)
class StudySpec:
    """A checked study file.

    Attributes:
        name: the study's name (a plain folder name).
        source: the study file.
        base: the base config file (resolved).
        base_argument: how to name the base on a ``fjdsc run`` command line (as the study file gives it,
            or the resolved path when it was relative to the study file).
        file: the typed keys.
    """

    name: str
    source: Path
    base: Path
    base_argument: str
    file: StudyFile

    @property
    def grid_points(self) -> int:
        """How many combinations the grid has (1 without a grid)."""
        count = 1
        for values in self.file.grid.values():
            count *= len(values)
        return count

    @property
    def run_count(self) -> int:
        """How many runs the study has."""
        return self.grid_points * self.file.repeat

    @property
    def varied_keys(self) -> list[str]:
        """The grid's keys, then the drawn keys, in the file's order."""
        return [*self.file.grid, *self.file.draws]


def load_study(path: str | Path, repeat: int | None = None) -> StudySpec:
    """Read and check a study file.

    Args:
        path: a YAML study file, or a bundled study name (``studies/paper_monte_carlo``).
        repeat: runs per grid point, instead of the file's ``repeat`` (``--repeat``).

    Raises:
        ConfigError: naming the study file, the key and what was expected.
    """
    source = resolve_config_path(path)
    src = str(source)
    data = read_yaml(source, src)
    if not isinstance(data, dict):
        raise ConfigError(f"expected a mapping of study keys, got {quoted(data)}", source=src)
    check_file_kind(data, "study", src)  # a run config here: say `fjdsc run`, not "unknown key"
    if repeat is not None:
        data = {**data, "repeat": repeat}
    try:
        study = StudyFile.model_validate(data)
    except ValidationError as e:
        raise schema_error(e, src) from None
    name = check_run_name(study.name or source.stem, source=src)
    beside = source.parent / study.base
    if beside.is_file():
        base, argument = beside.resolve(), str(beside.resolve())
    else:
        try:
            base, argument = resolve_config_path(study.base), study.base
        except ConfigError as e:
            raise ConfigError(f"{study.base}: no such file next to the study file, nor a bundled config",
                              source=src, key="base") from e
    spec = StudySpec(name=name, source=source, base=base, base_argument=argument, file=study)
    if spec.run_count > MAX_RUNS:
        raise ConfigError(f"plans {spec.run_count} runs, more than {MAX_RUNS}", source=src,
                          key="repeat" if study.repeat > 1 else "grid")
    return spec
