"""The commands agree with each other: config names, gravity, defaults, flags, file kinds, names, exit codes."""

from __future__ import annotations

import dataclasses
import inspect
import json
import os
import selectors
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from fjdsc._resources import configs_dir
from fjdsc.cli.main import main
from fjdsc.config import load_experiment, parse_experiment

ROOT = Path(__file__).resolve().parents[2]
PAPER_ARM = ["two_link_fj", "--stiffness", "100", "--motor-inertia", "0.0197"]


def one_line_error(argv: list[str], capsys) -> str:
    """The one stderr line of a command that exits 2 (no traceback, nothing on stdout)."""
    capsys.readouterr()
    assert main(argv) == 2
    captured = capsys.readouterr()
    err = captured.err.strip()
    assert err.startswith("fjdsc: error: ") and "\n" not in err and "Traceback" not in err, err
    return err


def output(argv: list[str], capsys) -> str:
    """What a command that succeeds prints on stdout."""
    capsys.readouterr()
    assert main(argv) == 0
    return capsys.readouterr().out


# -- 1. one way to name a config ----------------------------------------------------
@pytest.mark.parametrize("name", ["ur5_fj", "paper/baseline"])
def test_params_and_gains_take_the_bundled_config_names_run_takes(name, capsys):
    """``params`` and ``gains`` resolve ``ur5_fj`` and ``paper/baseline`` as ``run`` does: the config's arm."""
    arm = load_experiment(name).robot.urdf_path()
    assert output(["params", name], capsys).startswith(f"{arm}: ")
    assert "Lambda1" in output(["gains", name], capsys)


# -- 2. the paper arm's gravity -----------------------------------------------------
def test_params_of_the_paper_arm_gives_its_six_base_parameters_and_says_its_gravity(capsys):
    """The paper's arm falls along -y (section 4): 6 base parameters, as in its experiments; the line says so."""
    line = output(["params", "two_link_fj"], capsys).splitlines()[0]
    assert "6 base parameters" in line and "gravity [0.0, -9.8, 0.0] m/s^2" in line, line
    of_config = output(["params", "paper/baseline"], capsys).splitlines()[0]
    assert line.split(" m/s^2")[0] == of_config.split(" m/s^2")[0]  # the same arm, count and gravity
    z_up = output(["params", "two_link_fj", "--gravity", "0", "0", "-9.81"], capsys).splitlines()[0]
    assert "4 base parameters" in z_up and "gravity [0.0, 0.0, -9.81] m/s^2, from --gravity" in z_up, z_up


def test_a_config_of_the_paper_arm_without_gravity_gets_the_arm_s_own():
    """``robot: {name: two_link_fj}`` without ``gravity`` gets -y, as ``params two_link_fj`` does; other arms -z."""
    data = yaml.safe_load((configs_dir() / "paper" / "baseline.yaml").read_text())
    data["robot"] = {"name": "two_link_fj"}
    assert parse_experiment(data).robot.gravity == (0.0, -9.8, 0.0)
    data["robot"] = {"name": "ur5"}
    assert parse_experiment(data).robot.gravity == (0.0, 0.0, -9.81)


# -- 3. one default bandwidth -------------------------------------------------------
def test_the_gain_procedure_has_one_default_bandwidth_the_examples_use(capsys):
    """``gains`` without ``--bandwidth`` is ``--bandwidth 20`` (the examples' value), as its help and
    ``suggest_gains`` and ``gains: {suggest: {}}`` say."""
    default = output(["gains", *PAPER_ARM], capsys)
    assert default == output(["gains", *PAPER_ARM, "--bandwidth", "20"], capsys)
    assert default != output(["gains", *PAPER_ARM, "--bandwidth", "10"], capsys)
    with pytest.raises(SystemExit):
        main(["gains", "--help"])
    help_text = " ".join(capsys.readouterr().out.split())
    assert "omega [rad/s] (default 20)" in help_text and "(default 10)" not in help_text

    from fjdsc.controllers.dsc import build as dsc_build  # builds `gains: {suggest: {}}`
    from fjdsc.controllers.dsc.tuning import suggest as tuning
    from fjdsc.controllers.dsc.tuning.defaults import DEFAULT_BANDWIDTH

    assert DEFAULT_BANDWIDTH == 20.0 and dsc_build.DEFAULT_BANDWIDTH == DEFAULT_BANDWIDTH
    assert inspect.signature(tuning.suggest_gains).parameters["bandwidth"].default == DEFAULT_BANDWIDTH


# -- 4. flags with a config ---------------------------------------------------------
def test_gains_flags_are_laid_over_a_config(tmp_path, capsys):
    """``gains CONFIG --stiffness K --amplitude A`` is the gains of the config with K and A in it."""
    data = yaml.safe_load((configs_dir() / "paper" / "baseline.yaml").read_text())
    data["robot"]["urdf"] = str(ROOT / "urdf" / "two_link_fj.urdf")
    data["joints"]["stiffness"] = 300.0
    data["reference"]["amplitude"] = 0.5
    edited = tmp_path / "baseline.yaml"
    edited.write_text(yaml.safe_dump(data))
    flagged = output(["gains", "paper/baseline", "--stiffness", "300", "--amplitude", "0.5"], capsys)
    assert flagged == output(["gains", str(edited)], capsys)
    assert flagged != output(["gains", "paper/baseline"], capsys)


def test_params_flags_are_laid_over_a_config(capsys):
    """``params CONFIG --lock J`` and ``--gravity`` change the config's arm, and the line says which gravity."""
    locked = output(["params", "paper/baseline", "--lock", "joint2"], capsys).splitlines()[0]
    assert "1 joint (joint1)" in locked
    z_up = output(["params", "paper/baseline", "--gravity", "0", "0", "-9.81"], capsys).splitlines()[0]
    assert "4 base parameters" in z_up and "from --gravity" in z_up


def test_a_bad_flag_over_a_config_is_named(capsys):
    """A flag whose value does not fit the config's arm is one line naming the flag."""
    err = one_line_error(["gains", "paper/baseline", "--stiffness", "1", "2", "3"], capsys)
    assert "--stiffness" in err and "joints.stiffness" in err, err
    err = one_line_error(["params", "paper/baseline", "--lock", "elbow"], capsys)
    assert "'elbow'" in err and "movable joints: 'joint1', 'joint2'" in err, err


# -- 5. a study file given to run, a run config given to study ---------------------
def test_run_of_a_study_file_names_the_study_command(tmp_path, capsys):
    """``fjdsc run STUDY`` says it is a study file and to use ``fjdsc study``; nothing is written."""
    out = tmp_path / "out"
    err = one_line_error(["run", "studies/sample_rate", "--out", str(out)], capsys)
    assert "this is a study file" in err and "fjdsc study" in err and "unknown key" not in err, err
    assert not out.exists()


def test_study_of_a_run_config_names_the_run_command(tmp_path, capsys):
    """``fjdsc study CONFIG`` says it is an experiment config and to use ``fjdsc run``; nothing is written."""
    out = tmp_path / "out"
    err = one_line_error(["study", "paper/baseline", "--out", str(out)], capsys)
    assert "experiment config" in err and "fjdsc run" in err and "unknown key" not in err, err
    assert not out.exists()


# -- 6. a mistyped name -------------------------------------------------------------
@pytest.mark.parametrize("typo, nearest", [("paper/basline", "paper/baseline"), ("ur5fj", "ur5_fj"),
                                           ("studies/sample_rates", "studies/sample_rate")])
def test_a_mistyped_config_name_suggests_the_nearest(typo, nearest, capsys):
    """A name that is no file nor bundled config is one line with the nearest names, not the whole list
    (``params`` and ``gains`` too, for a name with a folder)."""
    commands = [["run"], ["study"]] + ([["params"], ["gains"]] if "/" in typo else [])
    for command in commands:
        err = one_line_error([*command, typo], capsys)
        assert f"did you mean {nearest}" in err and "arms/z1_fj" not in err, (command, err)


# -- 7. Metrics.from_json of a path -------------------------------------------------
def test_metrics_from_json_reads_a_path_as_its_docstring_says(tmp_path, capsys):
    """``Metrics.from_json`` takes a metrics.json path (str or Path) or its run folder, as well as the parsed JSON."""
    from fjdsc.errors import RunFolderError
    from fjdsc.runs.metrics import Metrics

    out = tmp_path / "run"
    assert main(["run", "paper/baseline", "--out", str(out), "--duration", "0.02", "--no-plots", "-q"]) == 0
    file = out / "metrics.json"
    parsed = Metrics.from_json(json.loads(file.read_text()), file)
    for given in (str(file), file, out):
        assert Metrics.from_json(given) == parsed
    with pytest.raises(RunFolderError, match="nowhere.json: no such metrics file"):
        Metrics.from_json(str(tmp_path / "nowhere.json"))


# -- 8. a run's folder is named after its file --------------------------------------
def test_a_run_folder_is_named_after_the_config_file(tmp_path, monkeypatch, capsys):
    """``fjdsc run real_loop/paper_arm_1khz`` writes ``runs/paper_arm_1khz`` (its ``name:`` says otherwise)
    and labels its lines with that name."""
    monkeypatch.chdir(tmp_path)
    assert load_experiment("real_loop/paper_arm_1khz").name != "paper_arm_1khz"  # the case in point
    capsys.readouterr()
    assert main(["run", "real_loop/paper_arm_1khz", "--duration", "0.02", "--no-plots"]) == 0
    captured = capsys.readouterr()
    assert [p.name for p in (tmp_path / "runs").iterdir()] == ["paper_arm_1khz"]
    assert captured.out.startswith("paper_arm_1khz: ") and "_suggested" not in captured.out + captured.err


def test_two_configs_of_one_file_name_are_refused_before_anything_is_written(tmp_path, capsys):
    """Two files whose folders would be one (``paper/baseline``, ``paper/bounded/baseline``) are named, exit 2."""
    out = tmp_path / "out"
    err = one_line_error(["run", "paper/baseline", "paper/bounded/baseline", "--out", str(out)], capsys)
    assert "--out" in err and "bounded" in err, err
    assert not out.exists()


# -- 9. which limit the peak torque is compared with ---------------------------------
def test_the_peak_torque_ratio_names_the_limit_and_its_source(tmp_path, capsys):
    """The run's line gives the limit it divides by, and says when that is the URDF's placeholder."""
    from fjdsc.cli.summary import summary_line
    from fjdsc.runs.metrics import Metrics

    out = tmp_path / "run"
    capsys.readouterr()
    assert main(["run", "paper/baseline", "--out", str(out), "--duration", "0.02", "--no-plots"]) == 0
    line = capsys.readouterr().out
    assert "limit 10000 N.m, the URDF's placeholder, not a drive" in line, line
    metrics = Metrics.from_json(out)
    real = dataclasses.replace(metrics, effort_limit=[150.0, 28.0],
                               max_abs_torque_to_limit=[0.5, 1.5])
    text = summary_line("arm", real, [("rad", "N.m")] * 2, out)
    assert "1.5 at most (joint2: limit 28 N.m, the URDF's) (OVER the URDF limit)" in text, text


def test_the_real_loop_tables_say_the_paper_arm_s_limit_is_a_placeholder():
    """docs/real_loop.md's torque table marks the paper arm's 10000 N.m as the URDF's placeholder."""
    text = (ROOT / "docs" / "real_loop.md").read_text()  # rendered from its data: tests/docs/test_readme.py
    block = text.split("<!-- table:torques -->")[1].split("<!-- end -->")[0]
    paper_rows = [row for row in block.splitlines() if row.startswith("| paper_arm")]
    assert paper_rows and all("| 10000 (placeholder) |" in row for row in paper_rows)
    assert "within URDF limits" in block and "vs stated drive" in block


# -- 10. view on Ctrl-C --------------------------------------------------------------
def test_view_exits_130_on_ctrl_c(tmp_path):
    """``fjdsc view`` interrupted once it serves exits 130, as the README's exit codes say."""
    run = tmp_path / "run"
    assert main(["run", "paper/baseline", "--out", str(run), "--duration", "0.2", "--no-plots", "-q"]) == 0
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    proc = subprocess.Popen([sys.executable, "-m", "fjdsc.cli.main", "view", str(run)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env)
    try:
        with selectors.DefaultSelector() as sel:  # wait for the URL line, bounded: never an assertion on time
            sel.register(proc.stdout, selectors.EVENT_READ)
            line = ""
            for _ in range(600):
                if sel.select(timeout=0.5):
                    line = proc.stdout.readline()
                    if not line or line.startswith("meshcat viewer:"):
                        break
                if proc.poll() is not None:
                    break
        assert line.startswith("meshcat viewer: http://127.0.0.1:"), (line, proc.poll())
        time.sleep(3.0)  # into the playing loop (an interrupt before it was always 130); not a measurement
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=120) == 130
        assert "Traceback" not in proc.stderr.read()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


# -- 11. the engine in the progress line ---------------------------------------------
def test_the_progress_line_names_the_engine_used(tmp_path, capsys):
    """A CVODES run says CVODES; a scipy run says scipy and its method; a sampled run its rate and loop."""
    capsys.readouterr()
    assert main(["run", "paper/baseline", "--out", str(tmp_path / "a"), "--duration", "0.02", "--no-plots"]) == 0
    assert "(continuous, CVODES (BDF, exact Jacobian))" in capsys.readouterr().err

    from fjdsc.cli.progress import run_description
    from fjdsc.simulation import SimulationOptions

    assert run_description(SimulationOptions(engine="scipy", method="Radau")) == "continuous, scipy Radau"
    sampled = run_description(SimulationOptions(mode="sampled", sample_rate=1000.0))
    assert sampled == "sampled at 1000 Hz, compiled loop, RK4"
