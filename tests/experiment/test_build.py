"""``experiment.build`` builds every controller type through its record, and the schema is made of the records."""

from __future__ import annotations

import copy

import pytest

from fjdsc.config import load_experiment
from fjdsc.config.loading import parse_experiment
from fjdsc.controllers.plugin import controller_types, default_type
from fjdsc.errors import ConfigError
from fjdsc.experiment.build import build
from fjdsc.runs.files import resolved_config

KINDS = tuple(controller_types())


def _experiment(kind: str):
    exp = load_experiment("paper/baseline")
    raw = copy.deepcopy(exp.raw)
    raw["controller"] = {"type": kind}
    if kind == "adaptive_dsc":
        raw["controller"]["gains"] = exp.raw["controller"]["gains"]
    return parse_experiment(raw, exp.source, {})


def test_each_record_names_its_section_and_one_is_the_default():
    """Every record's section takes its own name as ``type``; exactly the paper's law is the default type."""
    for name, record in controller_types().items():
        assert record.section.model_fields["type"].annotation.__args__ == (name,)
    assert default_type() == "adaptive_dsc"
    assert {r.role for r in controller_types().values()} == {"paper", "model_based", "learning"}


@pytest.mark.parametrize("kind", KINDS)
def test_each_type_is_built_by_its_record(kind):
    """A config naming a type gets the record's class, and the run's config names the type with its gains."""
    setup = build(_experiment(kind))
    assert type(setup.controller) is controller_types()[kind].controller
    written = resolved_config(setup)["controller"]
    assert written["type"] == kind and written["gains"] == setup.gains_section


def test_an_unknown_type_lists_every_record():
    """controller.type of no record is refused, the message listing each record's name."""
    exp = load_experiment("paper/baseline")
    raw = copy.deepcopy(exp.raw)
    raw["controller"]["type"] = "pid"
    with pytest.raises(ConfigError, match="controller.type") as info:
        parse_experiment(raw, exp.source, {})
    assert all(f"'{kind}'" in str(info.value) for kind in KINDS)
