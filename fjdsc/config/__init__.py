"""Experiment files: YAML in, a checked ``Experiment`` out.

Every key is known: an unknown one, a wrong type or length, a non-positive
gain, stiffness or inertia, or a missing file is a ``ConfigError`` that names
the file (or ``--set``), the dotted key and what was expected. YAML is read
with ``safe_load``, bounded against hostile files. ``extends: other.yaml``
lays a file over another. See ``configs/paper/baseline.yaml`` for a commented
example of every section.

Modules: ``values`` (numbers, vectors, names), ``schema`` (the typed
sections), ``yaml_file`` (safe reading), ``names`` (config names and file kinds), ``loading`` (layers and
errors),
and ``fjdsc.experiment.sizing`` sizes the sections against the loaded arm.
"""

from fjdsc.config.loading import (
    SET_SOURCE,
    Experiment,
    command_overrides,
    load_experiment,
    merge_overrides,
    parse_assignment,
    parse_experiment,
    schema_error,
)
from fjdsc.config.names import resolve_config_path
from fjdsc.config.schema import GAIN_NAMES, SuggestOptions, experiment_config

#: Options of ``controller.gains: {suggest: {...}}``
#: (arguments of ``fjdsc.controllers.dsc.tuning.suggest.suggest_gains``).
SUGGEST_OPTIONS = tuple(SuggestOptions.model_fields)

__all__ = [
    "GAIN_NAMES", "SET_SOURCE", "SUGGEST_OPTIONS", "Experiment", "ExperimentConfig", "experiment_config",
    "command_overrides", "load_experiment", "merge_overrides", "parse_assignment", "parse_experiment",
    "resolve_config_path", "schema_error",
]


def __getattr__(name: str):
    # the model for today's controller types (``experiment_config()``), built on first use
    if name == "ExperimentConfig":
        return experiment_config()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
