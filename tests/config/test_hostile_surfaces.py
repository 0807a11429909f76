"""Hostile inputs on compare, projection, start_ramp, extends, gains/params over a config, run folders and metrics.

Each command-line case exits 2 with one line on stderr naming the flag, key or file, no traceback, and leaves
the working folder as it was; each Python case raises fjdsc's own error naming the argument.
"""

from __future__ import annotations

import copy
import json
import os
import shutil
import threading
import warnings
from pathlib import Path

import pytest
import yaml

from fjdsc._resources import configs_dir, urdf_dir
from fjdsc.cli.main import main
from fjdsc.config import load_experiment
from fjdsc.errors import ConfigError, FjdscError, FjdscWarning, RunFolderError
from fjdsc.runs.metrics import Metrics
from tests.config.test_hostile import _refused as refused_config


def _baseline() -> dict:
    data = yaml.safe_load((configs_dir() / "paper" / "baseline.yaml").read_text())
    data["robot"]["urdf"] = str(urdf_dir() / "two_link_fj.urdf")
    return data


BASELINE = _baseline()


def _tree(root: Path) -> dict[str, bytes]:
    return {str(p.relative_to(root)): (p.read_bytes() if p.is_file() else b"<dir>") for p in sorted(root.rglob("*"))}


def _with(dotted: str, value, data: dict | None = None) -> dict:
    data = copy.deepcopy(BASELINE if data is None else data)
    node = data
    *parents, last = dotted.split(".")
    for key in parents:
        node = node.setdefault(key, {})
    node[last] = value
    return data


@pytest.fixture(scope="module")
def saved_run(tmp_path_factory) -> Path:
    """One short run of the paper's baseline, written once for the run-folder cases."""
    out = tmp_path_factory.mktemp("saved") / "run"
    assert main(["run", "paper/baseline", "--duration", "0.01", "--no-plots", "-q", "--out", str(out)]) == 0
    return out


def _corrupt(run: Path, name: str, text: str | bytes) -> None:
    target = run / name
    if isinstance(text, bytes):
        target.write_bytes(text)
    else:
        target.write_text(text)


#: Corrupt run folders: (file, content) written over a copy of a good run.
CORRUPT_RUNS = {
    "metrics broken json": ("metrics.json", "{\"joint_names\": ["),
    "metrics a list": ("metrics.json", "[1, 2, 3]"),
    "metrics empty": ("metrics.json", ""),
    "metrics binary": ("metrics.json", b"\xff\xfe\x00\x81"),
    "metrics deep": ("metrics.json", "[" * 100_000 + "]" * 100_000),
    "metrics huge int": ("metrics.json", "{\"joint_names\": " + "9" * 5000 + "}"),
    "timeseries header only": ("timeseries.csv", "t,q_1\n"),
    "timeseries text cell": ("timeseries.csv", None),
    "timeseries cut short": ("timeseries.csv", None),
    "timeseries binary": ("timeseries.csv", b"\xff\xfe\x00\x81"),
    "timeseries empty": ("timeseries.csv", ""),
    "config not yaml": ("config.yaml", "robot: [unclosed\n"),
    "config a list": ("config.yaml", "- a\n"),
    "config wrong robot": ("config.yaml", "robot: {name: nobody_here}\n"),
}


@pytest.fixture(scope="module")
def corrupt_runs(tmp_path_factory, saved_run) -> Path:
    """A folder of copies of a good run, each with one file of ``CORRUPT_RUNS`` spoilt (made once: the cases
    only read them, and the test checks that nothing in it changed)."""
    root = tmp_path_factory.mktemp("corrupt")
    for label, (name, text) in CORRUPT_RUNS.items():
        run = root / label.replace(" ", "_")
        shutil.copytree(saved_run, run)
        if text is None:
            rows = (run / name).read_text().splitlines()
            if "text cell" in label:
                cells = rows[2].split(",")
                rows[2] = ",".join(cells[:1] + ["abc"] + cells[2:])
                text = "\n".join(rows) + "\n"
            else:
                text = "\n".join(rows)[:-3]
        _corrupt(run, name, text)
    return root


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    """A working folder with a user's file and folder, and configs with a bad compare section or ramp."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "notes.txt").write_text("mine")
    (tmp_path / "folder").mkdir()
    (tmp_path / "folder" / "keep.txt").write_text("keep")
    for dotted, value, file in [
        ("compare", {"controllers": []}, "compare_empty.yaml"),
        ("compare", {"controllers": ["nobody"]}, "compare_unknown.yaml"),
        ("compare", {"controllers": "pd_gravity"}, "compare_string.yaml"),
        ("compare", {"controllers": ["pd_gravity", "pd_gravity"]}, "compare_twice.yaml"),
        ("compare", {"nobody": {}}, "compare_section.yaml"),
        ("compare", {"pd_gravity": {"gains": {"Kp": -1.0}}}, "compare_gain.yaml"),
        ("compare", {"pd_gravity": {"gains": {"Kp": [1.0, 2.0, 3.0]}}, "controllers": ["pd_gravity"]},
         "compare_size.yaml"),
        ("compare", 5, "compare_number.yaml"),
        ("reference.start_ramp", -1.0, "ramp_negative.yaml"),
    ]:
        (tmp_path / file).write_text(yaml.safe_dump(_with(dotted, value)))
    return tmp_path


#: Stands for the folder of ``corrupt_runs`` in a command line.
CORRUPT = "<corrupt>/"
GAINS = ["gains", "paper/baseline"]
PARAMS = ["params", "paper/baseline"]

#: label -> (command line, text the one line must hold).
CLI_CASES = {
    # compare: --controllers, --set, --duration, --out and the compare section
    "compare unknown controller": (["compare", "paper/baseline", "--controllers", "nobody"], "--controllers"),
    "compare near controller": (["compare", "paper/baseline", "--controllers", "pd_gravit"], "pd_gravity"),
    "compare empty controllers": (["compare", "paper/baseline", "--controllers", ""], "--controllers"),
    "compare commas only": (["compare", "paper/baseline", "--controllers", ",,"], "--controllers"),
    "compare controller twice": (["compare", "paper/baseline", "--controllers", "pd_gravity,pd_gravity"],
                                 "--controllers"),
    "compare one unknown of two": (["compare", "paper/baseline", "--controllers", "pd_gravity,nobody"], "nobody"),
    "compare set no value": (["compare", "paper/baseline", "--set", "simulation.duration"], "--set"),
    "compare set unknown key": (["compare", "paper/baseline", "--set", "compare.nobody=1"], "compare.nobody"),
    "compare set controllers": (["compare", "paper/baseline", "--set", "compare.controllers=[nobody]"],
                                "compare.controllers"),
    "compare set bad gain": (["compare", "paper/baseline", "--controllers", "pd_gravity", "--set",
                              "compare.pd_gravity.gains.Kp=-1"], "--set: compare.pd_gravity.gains.Kp"),
    "compare set projection nan": (["compare", "paper/baseline", "--set", "controller.projection.theta2.lower=.nan"],
                                   "controller.projection.theta2.lower"),
    "compare set extends": (["compare", "paper/baseline", "--set", "extends=paper/baseline"], "extends"),
    "compare blank names": (["compare", "paper/baseline", "--controllers", " , "], "--controllers"),
    "compare duration tiny": (["compare", "paper/baseline", "--duration", "1e-9"], "--duration"),
    "compare out a run folder": (["compare", "paper/baseline", "--controllers", "pd_gravity", "--duration", "0.01",
                                  "--out", CORRUPT + "metrics_a_list"], "metrics_a_list"),
    "compare duration zero": (["compare", "paper/baseline", "--duration", "0"], "--duration"),
    "compare duration nan": (["compare", "paper/baseline", "--duration", "nan"], "--duration"),
    "compare duration inf": (["compare", "paper/baseline", "--duration", "inf"], "--duration"),
    "compare duration huge": (["compare", "paper/baseline", "--duration", "1e300"], "--duration"),
    "compare duration text": (["compare", "paper/baseline", "--duration", "soon"], "--duration"),
    "compare out is a file": (["compare", "paper/baseline", "--duration", "0.01", "--controllers", "pd_gravity",
                               "--out", "notes.txt"], "notes.txt"),
    "compare out a user folder": (["compare", "paper/baseline", "--duration", "0.01", "--controllers", "pd_gravity",
                                   "--out", "folder"], "folder"),
    "compare out empty": (["compare", "paper/baseline", "--out", ""], "--out"),
    "compare missing config": (["compare", "missing.yaml"], "missing.yaml"),
    "compare section empty list": (["compare", "compare_empty.yaml"], "compare.controllers"),
    "compare section unknown": (["compare", "compare_unknown.yaml"], "compare.controllers"),
    "compare section a string": (["compare", "compare_string.yaml"], "compare.controllers"),
    "compare section twice": (["compare", "compare_twice.yaml"], "compare.controllers"),
    "compare section unknown type": (["compare", "compare_section.yaml"], "compare.nobody"),
    "compare section bad gain": (["compare", "compare_gain.yaml", "--controllers", "pd_gravity"],
                                 "compare.pd_gravity.gains.Kp"),
    "compare section wrong size": (["compare", "compare_size.yaml", "--duration", "0.01", "--out", "cmp"],
                                   "compare.pd_gravity.gains.Kp"),
    "compare section a number": (["compare", "compare_number.yaml"], "compare"),
    "compare ramp negative": (["compare", "ramp_negative.yaml"], "reference.start_ramp"),
    # run --duration
    "run duration zero": (["run", "paper/baseline", "--duration", "0"], "--duration"),
    "run duration minus zero": (["run", "paper/baseline", "--duration", "-0"], "--duration"),
    "run duration negative": (["run", "paper/baseline", "--duration", "-1"], "--duration"),
    "run duration nan": (["run", "paper/baseline", "--duration", "nan"], "--duration"),
    "run duration inf": (["run", "paper/baseline", "--duration", "inf"], "--duration"),
    "run duration minus inf": (["run", "paper/baseline", "--duration", "-inf"], "--duration"),
    "run duration 1e300": (["run", "paper/baseline", "--duration", "1e300"], "--duration"),
    "run duration 1e400": (["run", "paper/baseline", "--duration", "1e400"], "--duration"),
    "run duration tiny": (["run", "paper/baseline", "--duration", "1e-300", "--out", "tiny"], "--duration"),
    "run duration empty": (["run", "paper/baseline", "--duration", ""], "--duration"),
    "run duration text": (["run", "paper/baseline", "--duration", "ten"], "--duration"),
    "run duration hex": (["run", "paper/baseline", "--duration", "0x10"], "--duration"),
    "run duration twice huge": (["run", "paper/baseline", "--set", "simulation.duration=1", "--duration", "1e7"],
                                "--duration"),
    "run ramp nan": (["run", "paper/baseline", "--set", "reference.start_ramp=.nan"], "reference.start_ramp"),
    "run ramp inf": (["run", "paper/baseline", "--set", "reference.start_ramp=.inf"], "reference.start_ramp"),
    "run ramp huge": (["run", "paper/baseline", "--set", "reference.start_ramp=1e300"], "reference.start_ramp"),
    "run ramp text": (["run", "paper/baseline", "--set", "reference.start_ramp=soon"], "reference.start_ramp"),
    "run ramp list": (["run", "paper/baseline", "--set", "reference.start_ramp=[1, 2]"], "reference.start_ramp"),
    # gains over a config, every flag hostile
    "gains stiffness nan": (GAINS + ["--stiffness", "nan"], "--stiffness"),
    "gains stiffness inf": (GAINS + ["--stiffness", "inf"], "--stiffness"),
    "gains stiffness negative": (GAINS + ["--stiffness", "-100"], "--stiffness"),
    "gains stiffness zero": (GAINS + ["--stiffness", "0"], "--stiffness"),
    "gains stiffness count": (GAINS + ["--stiffness", "1", "2", "3"], "--stiffness"),
    "gains stiffness huge": (GAINS + ["--stiffness", "1e300"], "--stiffness"),
    "gains inertia zero": (GAINS + ["--motor-inertia", "0"], "--motor-inertia"),
    "gains inertia count": (GAINS + ["--motor-inertia", "1", "2", "3"], "--motor-inertia"),
    "gains amplitude nan": (GAINS + ["--amplitude", "nan"], "--amplitude"),
    "gains amplitude count": (GAINS + ["--amplitude", "1", "2", "3"], "--amplitude"),
    "gains amplitude far out": (GAINS + ["--amplitude", "1e90", "-q"], "--amplitude"),  # -q: its limit warnings
    "gains robot amplitude far out": (["gains", "two_link_fj", "--stiffness", "100", "--motor-inertia", "0.01",
                                       "--amplitude", "1e90"], "--amplitude"),
    "gains frequency zero": (GAINS + ["--frequency", "0"], "--frequency"),
    "gains frequency negative": (GAINS + ["--frequency", "-1"], "--frequency"),
    "gains phase inf": (GAINS + ["--phase", "inf"], "--phase"),
    "gains offset count": (GAINS + ["--offset", "1", "2", "3"], "--offset"),
    "gains bandwidth zero": (GAINS + ["--bandwidth", "0"], "--bandwidth"),
    "gains bandwidth negative": (GAINS + ["--bandwidth", "-10"], "--bandwidth"),
    "gains bandwidth nan": (GAINS + ["--bandwidth", "nan"], "--bandwidth"),
    "gains bandwidth huge": (GAINS + ["--bandwidth", "1e300"], "--bandwidth"),
    "gains ratio one": (GAINS + ["--ratio", "1"], "--ratio"),
    "gains ratio negative": (GAINS + ["--ratio", "-3"], "--ratio"),
    "gains error budget zero": (GAINS + ["--error-budget", "0"], "--error-budget"),
    "gains adaptation time negative": (GAINS + ["--adaptation-time", "-1"], "--adaptation-time"),
    "gains leakage bias zero": (GAINS + ["--leakage-bias", "0"], "--leakage-bias"),
    "gains drift fraction two": (GAINS + ["--drift-fraction", "2"], "--drift-fraction"),
    "gains sample rate zero": (GAINS + ["--sample-rate", "0"], "--sample-rate"),
    "gains sample rate negative": (GAINS + ["--sample-rate", "-1000"], "--sample-rate"),
    "gains sample rate nan": (GAINS + ["--sample-rate", "nan"], "--sample-rate"),
    "gains sample rate inf": (GAINS + ["--sample-rate", "inf"], "--sample-rate"),
    "gains sample rate huge": (GAINS + ["--sample-rate", "1e300"], "--sample-rate"),
    "gains sample rate text": (GAINS + ["--sample-rate", "fast"], "--sample-rate"),
    "gains lock unknown": (GAINS + ["--lock", "nobody"], "nobody"),
    "gains lock every joint": (GAINS + ["--lock", "joint1", "joint2"], "--lock"),
    "gains gravity nan": (GAINS + ["--gravity", "nan", "0", "0"], "--gravity"),
    "gains gravity huge": (GAINS + ["--gravity", "0", "0", "1e9"], "--gravity"),
    "gains robot bandwidth zero": (["gains", "two_link_fj", "--stiffness", "100", "--motor-inertia", "0.01",
                                    "--bandwidth", "0"], "--bandwidth"),
    "gains robot sample rate zero": (["gains", "two_link_fj", "--stiffness", "100", "--motor-inertia", "0.01",
                                      "--sample-rate", "0"], "--sample-rate"),
    "gains robot inertia negative": (["gains", "two_link_fj", "--stiffness", "100", "--motor-inertia", "-0.01"],
                                     "--motor-inertia"),
    "gains robot frequency zero": (["gains", "two_link_fj", "--stiffness", "100", "--motor-inertia", "0.01",
                                    "--frequency", "0"], "--frequency"),
    "gains robot amplitude nan": (["gains", "two_link_fj", "--stiffness", "100", "--motor-inertia", "0.01",
                                   "--amplitude", "nan"], "--amplitude"),
    "gains study file": (["gains", "studies/sample_rate"], "fjdsc study"),
    # params over a config
    "params lock unknown": (PARAMS + ["--lock", "nobody"], "nobody"),
    "params lock every joint": (PARAMS + ["--lock", "joint1", "joint2"], "--lock"),
    "params lock twice": (PARAMS + ["--lock", "joint1", "joint1"], "--lock"),
    "params gravity nan": (PARAMS + ["--gravity", "nan", "0", "0"], "--gravity"),
    "params gravity inf": (PARAMS + ["--gravity", "0", "inf", "0"], "--gravity"),
    "params gravity huge": (PARAMS + ["--gravity", "0", "0", "1e9"], "--gravity"),
    "params gravity count": (PARAMS + ["--gravity", "0", "0"], "--gravity"),
    # export-html and view on what is not a run, or a corrupt one
    "export a file": (["export-html", "notes.txt"], "notes.txt"),
    "export a user folder": (["export-html", "folder"], "folder"),
    "view a file": (["view", "notes.txt"], "notes.txt"),
    "view a user folder": (["view", "folder"], "folder"),
    "export empty name": (["export-html", ""], "run folder"),
    "export out empty": (["export-html", CORRUPT + "metrics_a_list", "--out", ""], "."),
    "view fps zero": (["view", "folder", "--fps", "0"], "--fps"),
    "view speed nan": (["view", "folder", "--speed", "nan"], "--speed"),
    "export deflection negative": (["export-html", "folder", "--deflection-scale", "-1"], "--deflection-scale"),
    **{f"export {label}": (["export-html", CORRUPT + label.replace(" ", "_")], name)
       for label, (name, _) in CORRUPT_RUNS.items()},
    **{f"view {label}": (["view", CORRUPT + label.replace(" ", "_")], name)
       for label, (name, _) in CORRUPT_RUNS.items()},
}


@pytest.mark.parametrize("label", list(CLI_CASES))
def test_hostile_surface_command_lines(workdir, corrupt_runs, capsys, label):
    """Exit 2, one line on stderr naming the flag, key or file, no traceback, the folders untouched."""
    argv, needle = CLI_CASES[label]
    argv = [a.replace(CORRUPT, f"{corrupt_runs}/") for a in argv]
    before = _tree(workdir), _tree(corrupt_runs)
    code = main(argv)
    captured = capsys.readouterr()
    lines = [line for line in captured.err.splitlines() if line.strip()]
    assert code == 2, (code, captured.err)
    assert len(lines) == 1, captured.err
    assert "Traceback" not in captured.err and "unexpected" not in captured.err, captured.err
    assert needle in lines[0], lines[0]
    assert (_tree(workdir), _tree(corrupt_runs)) == before


# -- Python calls: load_experiment and build ------------------------------------------------------

def _refused(tmp_path: Path, data: dict, key: str) -> ConfigError:
    """The config ``data`` is refused in one line naming its file and ``key``, loaded and built."""
    return refused_config(tmp_path, data, key, build_too=True)


P = "controller.projection"

PROJECTIONS = {
    "reversed scalars": ({"theta2": {"lower": 1.0, "upper": 0.0}}, f"{P}.theta2"),
    "reversed one entry": ({"theta4": {"lower": [0.0, 0.1], "upper": [1.0, 0.05]}}, f"{P}.theta4"),
    "reversed fractions": ({"theta3": {"lower_fraction": 2.0, "upper_fraction": 0.5}}, f"{P}.theta3"),
    "negative fraction": ({"theta3": {"lower_fraction": -0.5, "upper_fraction": 2.0}}, f"{P}.theta3.lower_fraction"),
    "nan lower": ({"theta2": {"lower": float("nan")}}, f"{P}.theta2.lower"),
    "nan in a list": ({"theta4": {"upper": [1.0, float("nan")]}}, f"{P}.theta4.upper"),
    "nan fraction": ({"theta4": {"lower_fraction": float("nan"), "upper_fraction": 2.0}},
                     f"{P}.theta4.lower_fraction"),
    "inf fraction": ({"theta4": {"lower_fraction": 0.5, "upper_fraction": float("inf")}},
                     f"{P}.theta4.upper_fraction"),
    "text bound": ({"theta2": {"lower": "low"}}, f"{P}.theta2.lower"),
    "one fraction only": ({"theta2": {"lower_fraction": 0.5}}, f"{P}.theta2"),
    "fractions and values mixed": ({"theta2": {"lower": 0.0, "upper_fraction": 2.0}}, f"{P}.theta2"),
    "all four mixed": ({"theta2": {"lower": 0.0, "upper": 1.0, "lower_fraction": 0.5, "upper_fraction": 2.0}},
                       f"{P}.theta2"),
    "empty bounds": ({"theta2": {}}, f"{P}.theta2"),
    "too long": ({"theta2": {"lower": [0.0, 0.0, 0.0]}}, f"{P}.theta2.lower"),
    "too short theta1": ({"theta1": {"upper": [1.0, 1.0]}}, f"{P}.theta1.upper"),
    "empty list": ({"theta2": {"lower": []}}, f"{P}.theta2.lower"),
    "unknown estimate": ({"theta5": {"lower": 0.0}}, f"{P}.theta5"),
    "unknown bound key": ({"theta2": {"low": 0.0}}, f"{P}.theta2.low"),
    "bounds a number": ({"theta2": 1.0}, f"{P}.theta2"),
    "section a list": ([1.0, 2.0], P),
    "section a string": ("on", P),
    "huge bound": ({"theta2": {"upper": 1e300}}, f"{P}.theta2.upper"),
}


@pytest.mark.parametrize("label", list(PROJECTIONS))
def test_projection_sections(tmp_path, label):
    """A projection with reversed, negative, non-finite, mixed or wrong-sized bounds is refused by its key."""
    value, key = PROJECTIONS[label]
    _refused(tmp_path, _with(P, value), key)


@pytest.mark.parametrize("kind", ["dsc_known", "computed_torque_rigid", "pd_gravity", "singular_perturbation",
                                  "rbf_nn_backstepping"])
def test_projection_on_a_controller_without_estimates(tmp_path, kind):
    """``projection`` on a controller type that has no such estimates is an unknown key of that type."""
    data = _with("controller", {"type": kind, "projection": {"theta2": {"lower": 0.0}}})
    err = _refused(tmp_path, data, "controller.projection")
    assert kind in str(err) or "unknown key" in str(err)


RAMPS = {"negative": -1.0, "nan": float("nan"), "inf": float("inf"), "huge": 1e300, "text": "soon", "list": [1.0],
         "bool": True, "mapping": {"a": 1}}


@pytest.mark.parametrize("label", list(RAMPS))
def test_start_ramp_refuses_what_is_not_a_duration(tmp_path, label):
    """``reference.start_ramp`` that is not a duration >= 0 [s] is refused by key."""
    _refused(tmp_path, _with("reference.start_ramp", RAMPS[label]), "reference.start_ramp")


@pytest.mark.parametrize("ramp, warned", [(2.0, True), (0.25, False)])
def test_start_ramp_longer_than_the_run_is_said(tmp_path, ramp, warned):
    """A ramp longer than the run (the sinusoid never reached) loads with one warning naming both keys; a shorter
    one loads without."""
    path = tmp_path / "ramp.yaml"
    path.write_text(yaml.safe_dump(_with("simulation.duration", 0.5, _with("reference.start_ramp", ramp))))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert load_experiment(path).config.reference.start_ramp == ramp
    said = [str(w.message) for w in caught if issubclass(w.category, FjdscWarning)]
    assert bool(said) == warned, said
    assert all("reference.start_ramp" in m and "simulation.duration" in m and str(path) in m for m in said), said


# -- extends ----------------------------------------------------------------------------------------

def _write(path: Path, data) -> Path:
    path.write_text(yaml.safe_dump(data) if not isinstance(data, str) else data)
    return path


def _extending(parent) -> dict:
    return {"extends": parent, "simulation": {"duration": 0.1}}


EXTENDS = {
    "itself": lambda d: _write(d / "a.yaml", _extending("a.yaml")),
    "a cycle": lambda d: (_write(d / "b.yaml", _extending("a.yaml")), _write(d / "a.yaml", _extending("b.yaml")))[1],
    "a missing file": lambda d: _write(d / "a.yaml", _extending("missing.yaml")),
    "a folder": lambda d: ((d / "sub").mkdir(), _write(d / "a.yaml", _extending("sub")))[1],
    "a url": lambda d: _write(d / "a.yaml", _extending("https://example.com/base.yaml")),
    "a deep chain": lambda d: [_write(d / f"c{i}.yaml", _extending(f"c{i + 1}.yaml") if i < 11 else BASELINE)
                               for i in range(12)][0],
    "a study file": lambda d: _write(d / "a.yaml", _extending("studies/sample_rate")),
    "a number": lambda d: _write(d / "a.yaml", _extending(5)),
    "a list": lambda d: _write(d / "a.yaml", _extending(["paper/baseline"])),
    "a mapping": lambda d: _write(d / "a.yaml", _extending({"file": "paper/baseline"})),
    "a boolean": lambda d: _write(d / "a.yaml", _extending(True)),
    "an empty string": lambda d: _write(d / "a.yaml", _extending("")),
    "a nul byte": lambda d: _write(d / "a.yaml", _extending("base\0.yaml")),
    "a huge name": lambda d: _write(d / "a.yaml", _extending("x" * 5000)),
    "a binary file": lambda d: ((d / "bin.yaml").write_bytes(b"\xff\xfe\x00"),
                                _write(d / "a.yaml", _extending("bin.yaml")))[1],
    "a list file": lambda d: (_write(d / "list.yaml", "- a\n"), _write(d / "a.yaml", _extending("list.yaml")))[1],
    "a bad yaml file": lambda d: (_write(d / "bad.yaml", "robot: [\n"),
                                  _write(d / "a.yaml", _extending("bad.yaml")))[1],
    "a urdf": lambda d: _write(d / "a.yaml", _extending(str(urdf_dir() / "two_link_fj.urdf"))),
    "up and out": lambda d: _write(d / "a.yaml", _extending("../../../../../../../../etc/passwd")),
    "a fifo": lambda d: (os.mkfifo(d / "pipe.yaml"), _write(d / "a.yaml", _extending("pipe.yaml")))[1],
}


@pytest.mark.parametrize("label", list(EXTENDS))
def test_extends_that_cannot_be_followed(tmp_path, label):
    """``extends`` to itself, a cycle, a missing file, a folder, a URL, a deep chain, a study file or a non-string
    is one ConfigError naming the file and the key ``extends``."""
    path = EXTENDS[label](tmp_path)
    with pytest.raises(ConfigError) as info:
        load_experiment(path)
    message = str(info.value)
    assert "\n" not in message and len(message) < 500, message
    assert "extends" in message and str(path) in message, message


def test_extends_a_bundled_name_and_a_sibling_file(tmp_path):
    """The refusals above are about the target: a bundled name and a file beside it both load."""
    _write(tmp_path / "base.yaml", BASELINE)
    assert load_experiment(_write(tmp_path / "a.yaml", _extending("base.yaml"))).options.duration == 0.1
    assert load_experiment(_write(tmp_path / "b.yaml", _extending("paper/baseline"))).options.duration == 0.1


# -- Metrics.from_json ----------------------------------------------------------------------------

@pytest.fixture(scope="module")
def good_metrics(saved_run) -> dict:
    """The parsed metrics.json of a real run."""
    return json.loads((saved_run / "metrics.json").read_text())


METRICS_FILES = {
    "broken json": "{\"joint_names\": [",
    "a list": "[1, 2]",
    "a string": "\"metrics\"",
    "null": "null",
    "empty": "",
    "deep nesting": "[" * 100_000 + "]" * 100_000,
    "huge integer": "{\"joint_names\": " + "9" * 5000 + "}",
    "binary": b"\xff\xfe\x00\x81",
    "nan strings": None,
    "another version": None,
}


@pytest.mark.parametrize("label", list(METRICS_FILES))
def test_metrics_files_that_are_not_metrics(tmp_path, good_metrics, label):
    """A metrics.json that is broken, not an object, too deep, binary or from another version: RunFolderError
    naming the file."""
    path = tmp_path / "metrics.json"
    text = METRICS_FILES[label]
    if label == "nan strings":
        text = json.dumps({**good_metrics, "max_abs_error": ["NaN", "NaN"]})
    elif label == "another version":
        text = json.dumps({k: v for k, v in good_metrics.items() if k != "solver"} | {"format": 99})
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    with pytest.raises(RunFolderError) as info:
        Metrics.from_json(path)
    message = str(info.value)
    assert "\n" not in message and len(message) < 400 and "metrics.json" in message, message


def test_metrics_huge_file_is_refused_without_reading_it(tmp_path):
    """A metrics.json of 200 MB (a sparse file) is refused by its size."""
    path = tmp_path / "metrics.json"
    with path.open("wb") as f:
        f.truncate(200 * 1024 * 1024)
    with pytest.raises(RunFolderError, match="bytes"):
        Metrics.from_json(path)


@pytest.mark.parametrize("where", ["missing", "a folder without it", "metrics.json a folder", "nul in the name",
                                   "empty name", "a fifo"])
def test_metrics_paths_that_name_no_file(tmp_path, where):
    """A path to nothing, to a folder without metrics.json, to a folder named metrics.json, a FIFO (never opened),
    or not a path."""
    target = {"missing": tmp_path / "nowhere" / "metrics.json", "a folder without it": tmp_path,
              "metrics.json a folder": tmp_path / "metrics.json", "nul in the name": f"{tmp_path}/a\0b",
              "empty name": "", "a fifo": None}[where]
    if where == "metrics.json a folder":
        (tmp_path / "metrics.json").mkdir()
    if where == "a fifo":
        target = tmp_path / "metrics.json"
        os.mkfifo(target)
    with pytest.raises(RunFolderError) as info:
        Metrics.from_json(target)
    assert "metrics" in str(info.value)


WRONG_TYPES = [("joint_names", ["a", 1]), ("joint_names", "joint1"), ("joint_names", []),
               ("max_abs_error", "small"), ("max_abs_error", [0.1]), ("max_abs_error", [True, 0.1]),
               ("max_abs_error", {"a": 1}), ("steady_window_s", "1"), ("steady_window_s", [1.0]),
               ("sim_time_s", True), ("solver", "BDF"), ("solver", []), ("solver.steps", 1.5),
               ("solver.steps", "10"), ("solver.method", 3), ("diverged", "no"), ("diverged", 0),
               ("message", None), ("base_parameter_count", 6.0), ("base_parameter_count", -1),
               ("final_theta_hat", [[1.0]]), ("loop", [1]), ("loop.torque_limit", "high"),
               ("effort_limit", ["x", None]), ("experiment", 5)]


@pytest.mark.parametrize("dotted, value", WRONG_TYPES, ids=repr)
def test_metrics_fields_of_the_wrong_type(good_metrics, dotted, value):
    """Each field given a value of the wrong type is refused naming the file and the key."""
    data = copy.deepcopy(good_metrics)
    node = data
    *parents, last = dotted.split(".")
    for key in parents:
        node = node.setdefault(key, {})
    node[last] = value
    with pytest.raises(RunFolderError) as info:
        Metrics.from_json(data, "runs/x/metrics.json")
    assert "runs/x/metrics.json" in str(info.value) and dotted.split(".")[0] in str(info.value), str(info.value)


@pytest.mark.parametrize("data", [None, 5, "", b"{}", [1], 1.5], ids=repr)
def test_metrics_from_what_is_neither_a_path_nor_an_object(data):
    """Metrics.from_json of a number, bytes or a list: fjdsc's error, not a TypeError."""
    with pytest.raises(FjdscError):
        Metrics.from_json(data)


def test_metrics_of_a_later_version_and_of_this_one_read(tmp_path, good_metrics, saved_run):
    """The refusals above are about the content: this run's metrics.json reads, by path, by folder and as an
    object, and keys a later version adds are ignored."""
    by_path = Metrics.from_json(saved_run / "metrics.json")
    assert Metrics.from_json(saved_run) == by_path == Metrics.from_json(good_metrics)
    assert Metrics.from_json({**good_metrics, "added_later": [1, 2]}).joint_names == by_path.joint_names


def test_gains_over_a_config_with_good_flags_answer(workdir, capsys):
    """The flags refused above are refused for their values: in range, the same flags give gains."""
    assert main(GAINS + ["--bandwidth", "15", "--ratio", "3", "--sample-rate", "2000", "--drift-fraction", "0.5"]) == 0
    assert "Lambda1" in capsys.readouterr().out


def test_command_line_numbers_are_bounded_as_config_numbers():
    """A number on the command line has the bound of a number in a config file."""
    from fjdsc.cli.arguments import MAX_MAGNITUDE
    from fjdsc.schema_types.values import MAX_MAGNITUDE as CONFIG_MAX

    assert MAX_MAGNITUDE == CONFIG_MAX


@pytest.mark.parametrize("target", ["animation.html", "elsewhere.html"])
def test_export_html_to_a_fifo_is_refused_without_opening_it(tmp_path, saved_run, capsys, target):
    """``export-html --out FIFO`` (or a FIFO named animation.html in the run) exits 2 at once instead of blocking
    on the open."""
    run = tmp_path / "run"
    shutil.copytree(saved_run, run)
    fifo = run / target if target == "animation.html" else tmp_path / target
    os.mkfifo(fifo)
    unblock = threading.Timer(30.0, lambda: os.close(os.open(fifo, os.O_RDWR)))  # a blocked open fails, not hangs
    unblock.start()
    try:
        code = main(["export-html", str(run)] + ([] if target == "animation.html" else ["--out", str(fifo)]))
    finally:
        unblock.cancel()
    assert code == 2 and "not a regular file" in capsys.readouterr().err
