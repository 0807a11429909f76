"""A study as a lazy sequence of runs: each run's varied values, seed, resolved config, hash and rerun command.

Run ``i`` is grid point ``i // repeat`` (the grid's combinations in the file's order,
the last key varying fastest) with the draws of seed ``run_seed(seed, i)``. Its
overrides are laid over the base config exactly as ``fjdsc run BASE --set key=value``
lays them (``fjdsc.config.merge_overrides``), so ``PlannedRun.command`` reruns it alone.
Runs are made one at a time when asked for (``Plan``): a study of 10^6 runs starts at once.
"""

from __future__ import annotations

import copy
import hashlib
import json
import shlex
import warnings
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any, overload

from fjdsc.config import load_experiment, merge_overrides, parse_assignment, parse_experiment
from fjdsc.config.loading import FILE_KEYS, absolute_files
from fjdsc.study.draws import draw_values, run_seed
from fjdsc.study.spec import StudySpec


@dataclass(frozen=True)
class PlannedRun:
    """One run of a study.

    Attributes:
        index: its place in the study, from 0.
        seed: its seed (``draws.run_seed``).
        values: the varied dotted keys and their values (grid, draws, and ``seed_key``).
        data: the resolved config (the base with every override laid over it), a plain dict.
        run_id: a hash of ``data`` (and of the repetition, for runs with the same config).
        command: ``fjdsc run BASE --set key=value ...`` that reruns it alone.
    """

    index: int
    seed: int
    values: dict[str, Any]
    data: dict = field(repr=False)
    run_id: str
    command: str


def yaml_value(value: Any) -> str:
    """A value as ``--set`` reads it back exactly (JSON is YAML; floats at full precision)."""
    return json.dumps(value, separators=(", ", ": "))


def config_hash(data: dict) -> str:
    """16 hex digits of the SHA-256 of a config as canonical JSON."""
    return hashlib.sha256(json.dumps(data, sort_keys=True, separators=(",", ":")).encode()).hexdigest()[:16]


#: Bumped when the way runs are derived from a study file changes: a folder planned otherwise is another plan.
PLAN_FORMAT = 2


def _canonical(value: Any) -> str:
    """Canonical JSON of a study file's section (YAML's dates and other scalars as their text)."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), default=str)


class Plan(Sequence[PlannedRun]):
    """The runs of a study, made one at a time when asked for: nothing is built ahead.

    ``len(plan)`` is the grid's product times ``repeat``, computed arithmetically, and ``plan[i]``
    builds run ``i`` alone (its grid point decoded from ``i``), so a study of 10^6 runs starts its
    first run at once and holds no list of runs.

    A run's id is the hash of its resolved config; the repetitions of a grid point whose configs are
    the same (no draw with a spread, no ``seed_key``) get ``-2``, ``-3``, ... after the first one's.
    """

    def __init__(self, spec: StudySpec) -> None:
        self.spec = spec
        self._base = load_experiment(spec.base).raw
        self._keys = list(spec.file.grid)
        self._values = [list(v) for v in spec.file.grid.values()]
        self._count = spec.run_count
        spread = any(d.distribution == "uniform" or getattr(d, d.distribution)[1] > 0 for d in spec.file.draws.values())
        self._identical_repeats = not spread and spec.file.seed_key is None

    def __len__(self) -> int:
        return self._count

    @overload
    def __getitem__(self, index: int) -> PlannedRun: ...

    @overload
    def __getitem__(self, index: slice) -> list[PlannedRun]: ...

    def __getitem__(self, index: int | slice) -> PlannedRun | list[PlannedRun]:
        if isinstance(index, slice):
            return [self.run(i) for i in range(*index.indices(self._count))]
        if index < 0:
            index += self._count
        if not 0 <= index < self._count:
            raise IndexError(f"run {index} of a study of {self._count} runs")
        return self.run(index)

    def __iter__(self) -> Iterator[PlannedRun]:
        return (self.run(i) for i in range(self._count))

    def grid_values(self, point: int) -> dict[str, Any]:
        """The grid's values at combination ``point`` (the file's order, the last key varying fastest)."""
        values: dict[str, Any] = {}
        for key, options in zip(reversed(self._keys), reversed(self._values)):
            point, which = divmod(point, len(options))
            values[key] = options[which]
        return dict(reversed(values.items()))

    def file_value(self, key: str, value: Any) -> Any:
        """``value`` of ``key``, a file (``robot.urdf``, ``reference.path``, ...) made absolute from the study
        file's folder (a study names its files relative to itself, and its rerun commands work from anywhere)."""
        section, _, name = key.partition(".")
        if (section, name) not in FILE_KEYS or not isinstance(value, str):
            return value
        holder = {section: {name: value}}
        absolute_files(holder, self.spec.source.parent)
        return holder[section][name]

    def run(self, index: int) -> PlannedRun:
        """Run ``index`` (0-based): its grid point is ``index // repeat``, its draws from ``run_seed(seed, index)``."""
        spec = self.spec
        point, repetition = divmod(index, spec.file.repeat)
        seed = run_seed(spec.file.seed, index)
        values = self.grid_values(point)
        values.update(draw_values(spec.file.draws, seed))
        if spec.file.seed_key:
            values[spec.file.seed_key] = seed
        assignments = [f"{k}={yaml_value(self.file_value(k, v))}" for k, v in [*spec.file.set.items(), *values.items()]]
        overrides: dict = {}
        for assignment in assignments:  # as `fjdsc run --set` reads them, then lays them over the base
            merge_overrides(overrides, parse_assignment(assignment), gather=True)
        data = copy.deepcopy(self._base)
        merge_overrides(data, overrides)
        digest = config_hash(data)
        run_id = f"{digest}-{repetition + 1}" if self._identical_repeats and repetition else digest
        command = " ".join(["fjdsc", "run", shlex.quote(spec.base_argument),
                            *(f"--set {shlex.quote(a)}" for a in assignments)])
        return PlannedRun(index, seed, values, data, run_id, command)

    def record(self) -> dict[str, Any]:
        """What fixes the runs, for a study folder's marker: a hash of each part, and the plain counts.

        Two plans with the same record have the same runs (same ids, configs and seeds), so a folder's rows
        can be resumed only under the plan that wrote them (``differences``).
        """
        f = self.spec.file
        parts = {"base": config_hash(self._base), "set": _canonical(f.set), "grid": _canonical(f.grid),
                 "draws": _canonical({k: d.model_dump() for k, d in f.draws.items()})}
        record: dict[str, Any] = {k: hashlib.sha256(v.encode()).hexdigest()[:16] if k != "base" else v
                                  for k, v in parts.items()}
        record |= {"repeat": f.repeat, "seed": f.seed, "seed_key": f.seed_key, "runs": self._count,
                   "format": PLAN_FORMAT}
        record["digest"] = hashlib.sha256(_canonical(record).encode()).hexdigest()[:16]
        return record


#: How ``differences`` names each part of a plan's record.
PLAN_PARTS = {"base": "the base config", "set": "set", "grid": "grid", "draws": "draws", "repeat": "repeat",
              "seed": "seed", "seed_key": "seed_key", "runs": "the run count", "format": "fjdsc's plan format"}


def differences(held: Any, plan: dict[str, Any]) -> list[str]:
    """The parts in which a folder's plan record differs from ``plan`` (``Plan.record``), in words."""
    if not isinstance(held, dict):
        return ["the folder records no plan (written by an earlier fjdsc)"]
    out = []
    for key, label in PLAN_PARTS.items():
        if held.get(key) != plan[key]:
            shown = key in ("repeat", "seed", "seed_key", "runs")
            out.append(f"{label} ({held.get(key)!r} there, {plan[key]!r} now)" if shown else label)
    return out or (["the plan's digest"] if held.get("digest") != plan["digest"] else [])


def plan_runs(spec: StudySpec) -> Plan:
    """The study's runs, in order, made lazily (see ``Plan``).

    Raises:
        ConfigError: the base config is bad (naming its file), or a key of the study's
            ``set`` section does not parse (when the first run is made).
    """
    return Plan(spec)


def origins_of(spec: StudySpec, run: PlannedRun) -> dict[str, str]:
    """Where each varied key's value came from, for messages: the study file."""
    return {key: f"{spec.source} ({section})" for section in ("set", "grid", "draws")
            for key in getattr(spec.file, section)} | (
        {spec.file.seed_key: f"{spec.source} (seed_key)"} if spec.file.seed_key else {})


def check_first_run(spec: StudySpec, runs: Sequence[PlannedRun]) -> None:
    """Parse and build the first run's config, so that a key the schema does not know, or a value
    of the wrong size for the arm, is refused before any run starts (naming the study file and key).

    Every run has the same keys; values that only some runs get wrong become their ``error`` rows.

    Raises:
        ConfigError: the first run's config is not valid.
    """
    from fjdsc.experiment.build import build

    if not runs:
        return
    exp = parse_experiment(copy.deepcopy(runs[0].data), source=spec.base, origins=origins_of(spec, runs[0]))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the run's own warnings go into its row
        build(exp)

