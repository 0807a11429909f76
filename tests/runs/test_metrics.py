"""Metrics: metrics.json holds exactly the documented fields, reads back the same, and a bad file is refused."""

from __future__ import annotations

import copy
import dataclasses
import json
import math
import re
import shutil
from pathlib import Path

import pytest

from fjdsc.cli.main import main
from fjdsc.errors import RunFolderError
from fjdsc.report.provenance import MACHINE_DEPENDENT_METRICS, deterministic_metrics, metrics_digest
from fjdsc.runs.files import read_run
from fjdsc.runs.metrics import Metrics, SolverMetrics


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory) -> Path:
    """A real 0.05 s run of the paper's baseline written by ``fjdsc run``."""
    out = tmp_path_factory.mktemp("made") / "baseline"
    assert main(["run", "paper/baseline", "--out", str(out), "--duration", "0.05", "--no-plots", "-q"]) == 0
    return out


@pytest.fixture(scope="module")
def written(run_folder) -> dict:
    """The run's metrics.json as parsed JSON."""
    return json.loads((run_folder / "metrics.json").read_text())


def _documented(cls: type) -> list[str]:
    """The names listed under ``Attributes:`` in a class docstring, in order."""
    section = cls.__doc__.split("Attributes:", 1)[1]
    return re.findall(r"^\s{8}(\w+):", section, flags=re.MULTILINE)


def _write(tmp_path: Path, data: dict) -> Path:
    file = tmp_path / "metrics.json"
    file.write_text(json.dumps(data))
    return file


def test_every_field_is_documented_in_order():
    """The Attributes of Metrics and SolverMetrics name exactly their fields, in field order."""
    for cls in (Metrics, SolverMetrics):
        assert _documented(cls) == [f.name for f in dataclasses.fields(cls)], cls.__name__


def test_metrics_json_has_exactly_the_fields(written):
    """metrics.json of a real run has the fields of Metrics as keys, in order, and the solver's as ``solver``."""
    assert list(written) == list(Metrics.keys())
    assert list(written["solver"]) == [f.name for f in dataclasses.fields(SolverMetrics)]


def test_metrics_json_round_trips(run_folder, written):
    """from_json of the file gives the object read_run gives, and its to_json is the file again."""
    metrics = Metrics.from_json(written)
    assert metrics == read_run(run_folder).metrics
    assert metrics.to_json() == written
    assert isinstance(metrics.solver, SolverMetrics) and metrics.solver.nfev == written["solver"]["nfev"]


@pytest.mark.parametrize("key", [*Metrics.keys(), *(f"solver.{f.name}" for f in dataclasses.fields(SolverMetrics))])
def test_a_file_missing_a_key_is_refused_naming_it(written, tmp_path, key):
    """read_run refuses a metrics.json without one key, in one line naming the file and the key."""
    data = copy.deepcopy(written)
    *outer, last = key.split(".")
    del (data[outer[0]] if outer else data)[last]
    file = _write(tmp_path, data)
    with pytest.raises(RunFolderError) as info:
        Metrics.from_json(json.loads(file.read_text()), file)
    message = str(info.value)
    assert f"key {key} is missing" in message and str(file) in message and "\n" not in message, message
    assert info.value.path == str(file)


def test_read_run_refuses_a_metrics_file_missing_a_key(run_folder, tmp_path):
    """A run folder whose metrics.json lacks a key does not read back; the error names file and key."""
    run = shutil.copytree(run_folder, tmp_path / "run")
    data = json.loads((run / "metrics.json").read_text())
    del data["rms_error"]
    (run / "metrics.json").write_text(json.dumps(data))
    with pytest.raises(RunFolderError, match=r"metrics\.json: key rms_error is missing"):
        read_run(run)


@pytest.mark.parametrize(("key", "value", "expected"), [
    ("max_abs_error", "big", "a list of numbers"),
    ("max_abs_error", [0.1, "x"], "a number"),
    ("diverged", "no", "true or false"),
    ("base_parameter_count", 6.5, "an integer"),
    ("experiment", 3, "a string"),
    ("solver", [1], "a JSON object"),
])
def test_a_value_of_the_wrong_type_is_refused_naming_its_key(written, key, value, expected):
    """A value of the wrong type is refused, naming its key and what was expected."""
    data = dict(written, **{key: value})
    with pytest.raises(RunFolderError, match=rf"key {key}(\[1\])?: expected {expected}"):
        Metrics.from_json(data, "m.json")


def test_a_per_joint_list_of_the_wrong_length_is_refused(written):
    """A per-joint figure with more entries than joints is refused, naming the key and the count expected."""
    data = dict(written, rms_error=[*written["rms_error"], 0.0])
    with pytest.raises(RunFolderError, match=r"key rms_error: expected 2 values"):
        Metrics.from_json(data, "m.json")


def test_non_finite_numbers_are_written_as_null_and_read_as_nan(written):
    """NaN is written as null (strict JSON) and read back as NaN; a missing ratio stays None."""
    metrics = Metrics.from_json(written)
    metrics.max_abs_error[0] = math.nan
    metrics.max_abs_error_ratio[1] = None
    data = metrics.to_json()
    json.dumps(data, allow_nan=False)  # raises on NaN
    assert data["max_abs_error"][0] is None and data["max_abs_error_ratio"][1] is None
    back = Metrics.from_json(data)
    assert math.isnan(back.max_abs_error[0]) and back.max_abs_error_ratio[1] is None


def test_digest_leaves_out_exactly_the_machine_dependent_fields(written):
    """The metrics digest ignores wall and CPU time and changes with any other figure."""
    assert set(MACHINE_DEPENDENT_METRICS) == {"wall_time_s", "cpu_time_s"}
    metrics = Metrics.from_json(written)
    digest = metrics_digest(metrics)
    assert metrics_digest(dataclasses.replace(metrics, wall_time_s=99.0, cpu_time_s=98.0)) == digest
    assert metrics_digest(dataclasses.replace(metrics, sim_time_s=metrics.sim_time_s + 1)) != digest
    assert set(deterministic_metrics(written)) == set(Metrics.keys()) - set(MACHINE_DEPENDENT_METRICS)


def test_the_object_a_run_returns_is_the_one_its_folder_reads_back(tmp_path):
    """experiment.run's Metrics, written by write_run and read by read_run, come back equal (every field typed)."""
    from fjdsc.config import load_experiment
    from fjdsc.experiment.build import build, run
    from fjdsc.runs.files import write_run

    setup = build(load_experiment("paper/initial_50", {"simulation": {"duration": 0.05}}))
    result, metrics = run(setup)
    assert isinstance(metrics, Metrics) and metrics.experiment == "initial_50"
    back = read_run(write_run(tmp_path / "run", setup, result, metrics, plots=False)).metrics
    assert back == metrics
    for f in dataclasses.fields(Metrics):
        assert type(getattr(back, f.name)) is type(getattr(metrics, f.name)), f.name
