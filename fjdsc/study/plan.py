"""A study as a list of runs: each run's varied values, seed, resolved config, hash and rerun command.

Run ``i`` is grid point ``i // repeat`` (the grid's combinations in the file's order,
the last key varying fastest) with the draws of seed ``run_seed(seed, i)``. Its
overrides are laid over the base config exactly as ``fjdsc run BASE --set key=value``
lays them (``fjdsc.config.merge_overrides``), so ``PlannedRun.command`` reruns it alone.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import shlex
import warnings
from dataclasses import dataclass, field
from typing import Any

from ..config import load_experiment, merge_overrides, parse_assignment, parse_experiment
from .draws import draw_values, run_seed
from .spec import StudySpec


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


def plan_runs(spec: StudySpec) -> list[PlannedRun]:
    """Every run of the study, in order.

    Raises:
        ConfigError: the base config is bad (naming its file), or a key of the study's
            ``set`` section does not parse.
    """
    base = load_experiment(spec.base)
    grid_keys = list(spec.file.grid)
    combos = list(itertools.product(*spec.file.grid.values())) if grid_keys else [()]
    runs, seen = [], {}
    for index in range(spec.run_count):
        seed = run_seed(spec.file.seed, index)
        values = dict(zip(grid_keys, combos[index // spec.file.repeat]))
        values.update(draw_values(spec.file.draws, seed))
        if spec.file.seed_key:
            values[spec.file.seed_key] = seed
        assignments = [f"{k}={yaml_value(v)}" for k, v in [*spec.file.set.items(), *values.items()]]
        overrides: dict = {}
        for assignment in assignments:  # as `fjdsc run --set` reads them, then lays them over the base
            merge_overrides(overrides, parse_assignment(assignment))
        data = copy.deepcopy(base.raw)
        merge_overrides(data, overrides)
        digest = config_hash(data)
        seen[digest] = seen.get(digest, 0) + 1
        run_id = digest if seen[digest] == 1 else f"{digest}-{seen[digest]}"
        command = " ".join(["fjdsc", "run", shlex.quote(spec.base_argument),
                            *(f"--set {shlex.quote(a)}" for a in assignments)])
        runs.append(PlannedRun(index, seed, values, data, run_id, command))
    return runs


def origins_of(spec: StudySpec, run: PlannedRun) -> dict[str, str]:
    """Where each varied key's value came from, for messages: the study file."""
    return {key: f"{spec.source} ({section})" for section in ("set", "grid", "draws")
            for key in getattr(spec.file, section)} | (
        {spec.file.seed_key: f"{spec.source} (seed_key)"} if spec.file.seed_key else {})


def check_first_run(spec: StudySpec, runs: list[PlannedRun]) -> None:
    """Parse and build the first run's config, so that a key the schema does not know, or a value
    of the wrong size for the arm, is refused before any run starts (naming the study file and key).

    Every run has the same keys; values that only some runs get wrong become their ``error`` rows.

    Raises:
        ConfigError: the first run's config is not valid.
    """
    from ..experiment import build

    if not runs:
        return
    exp = parse_experiment(copy.deepcopy(runs[0].data), source=spec.base, origins=origins_of(spec, runs[0]))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the run's own warnings go into its row
        build(exp)

