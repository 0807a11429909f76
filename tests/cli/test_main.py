"""The command line: outputs of ``fjdsc run``, one-line errors, diverged runs, ``fjdsc params``."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
import yaml

from fjdsc._resources import configs_dir
from fjdsc.cli.main import main
from fjdsc.config import parse_experiment
from fjdsc.runs.files import read_run

METRIC_KEYS = ["max_abs_error", "steady_max_abs_error", "rms_error", "max_abs_torque", "wall_time_s",
               "sim_time_s", "solver", "final_theta_hat", "diverged"]


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    """A 0.3 s run of the paper's baseline written by ``fjdsc run``."""
    out = tmp_path_factory.mktemp("runs") / "baseline"
    assert main(["run", "paper/baseline", "--out", str(out), "--duration", "0.3"]) == 0
    return out


def test_run_writes_every_output(short_run):
    """metrics.json, timeseries.csv, config.yaml and the three plots are written."""
    for name in ("metrics.json", "timeseries.csv", "config.yaml", "tracking.png", "error.png", "torque.png"):
        assert (short_run / name).is_file(), name
    assert not [p for p in short_run.parent.iterdir() if p.name.startswith(".")]


def test_metrics_have_per_joint_lists(short_run):
    """metrics.json has the per-joint figures as lists of two and the run's statistics."""
    metrics = json.loads((short_run / "metrics.json").read_text())
    for key in METRIC_KEYS:
        assert key in metrics, key
    for key in ("max_abs_error", "steady_max_abs_error", "rms_error", "max_abs_torque"):
        assert len(metrics[key]) == 2
    assert metrics["diverged"] is False
    assert metrics["sim_time_s"] == pytest.approx(0.3)
    assert metrics["solver"]["method"].startswith("CVODES") and metrics["solver"]["nfev"] > 0
    assert len(metrics["final_theta_hat"]) == 6 + 3 * 2


def test_timeseries_columns_and_consistency(short_run):
    """timeseries.csv holds t and per-joint q_d, q, dq, q_m, dq_m, u, e, θ̂; e = q − q_d; metrics agree with it."""
    run = read_run(short_run)
    for key in ("q_d", "q", "dq", "q_m", "dq_m", "u", "e"):
        assert run.joint_matrix(key).shape[1] == 2
    assert "theta_hat1_6" in run.series and "theta_hat4_2" in run.series and "V1" in run.series
    np.testing.assert_allclose(run.joint_matrix("e"), run.joint_matrix("q") - run.joint_matrix("q_d"), atol=1e-9)
    np.testing.assert_allclose(run.series["q_d_1"], np.sin(2 * np.pi * run.series["t"]), atol=1e-9)
    np.testing.assert_allclose(np.abs(run.joint_matrix("e")).max(axis=0), run.metrics.max_abs_error, rtol=1e-8)
    assert np.all(np.abs(run.joint_matrix("u")).max(axis=0) <= np.array(run.metrics.max_abs_torque) * (1 + 1e-9))


def test_resolved_config_runs_again(short_run):
    """The written config.yaml is a complete experiment that loads as it is, naming the bundled arm."""
    exp = parse_experiment(yaml.safe_load((short_run / "config.yaml").read_text()))
    assert exp.options.duration == pytest.approx(0.3) and exp.robot.name == "two_link_fj"


def test_user_error_is_one_line_without_output(tmp_path, capsys):
    """A bad config exits 2 with one line on stderr, no traceback, and no output folder."""
    bad = tmp_path / "bad.yaml"
    data = yaml.safe_load((configs_dir() / "paper" / "baseline.yaml").read_text())
    data["robot"]["urdf"] = str(configs_dir().parent / "urdf" / "two_link_fj.urdf")
    data["joints"]["stiffnes"] = 100.0
    bad.write_text(yaml.safe_dump(data))
    out = tmp_path / "out"
    assert main(["run", str(bad), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert "joints.stiffnes: unknown key" in err
    assert not out.exists() and [p.name for p in tmp_path.iterdir()] == ["bad.yaml"]


def test_diverged_run_keeps_results(tmp_path, capsys):
    """The paper's gains sampled at 1 kHz diverge: exit 3, files kept, marked diverged."""
    cfg = tmp_path / "sampled.yaml"
    data = yaml.safe_load((configs_dir() / "paper" / "baseline.yaml").read_text())
    data["robot"]["urdf"] = str(configs_dir().parent / "urdf" / "two_link_fj.urdf")
    data["simulation"].update({"mode": "sampled", "sample_rate": 1000.0, "duration": 0.2})
    cfg.write_text(yaml.safe_dump(data))
    out = tmp_path / "out"
    assert main(["run", str(cfg), "--out", str(out), "--no-plots"]) == 3
    assert "diverged" in capsys.readouterr().err
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["diverged"] is True and metrics["sim_time_s"] < 0.2
    assert "state left" in metrics["message"]


def test_params_prints_base_expressions(capsys):
    """``fjdsc params`` lists each base parameter as an expression with its value."""
    assert main(["params", "two_link_fj", "--gravity", "0", "-9.8", "0"]) == 0
    out = capsys.readouterr().out
    assert "6 base parameters" in out and "Izz1 + 0.09*m2" in out and "2.75383" in out


def test_params_unknown_robot_one_line(capsys):
    """An unknown robot exits 2 with one line."""
    assert main(["params", "nobody"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "unknown robot 'nobody'" in err


def test_console_script_entry_point(tmp_path):
    """``python -m fjdsc.cli.main`` exits non-zero with one line for a missing config (no traceback)."""
    proc = subprocess.run([sys.executable, "-m", "fjdsc.cli.main", "run", str(tmp_path / "none.yaml")],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "no such config file" in proc.stderr


def test_several_configs_share_an_output_folder(tmp_path):
    """``fjdsc run A B --out DIR`` writes DIR/<name> for each experiment."""
    code = main(["run", "paper/baseline", "paper/initial_50", "--out", str(tmp_path), "--duration", "0.05",
                 "--no-plots"])
    assert code == 0
    assert {p.name for p in tmp_path.iterdir()} == {"baseline", "initial_50"}
    assert json.loads((tmp_path / "initial_50" / "metrics.json").read_text())["experiment"] == "initial_50"


def test_bad_second_config_runs_nothing(tmp_path, capsys):
    """A bad config among several is reported before any run writes anything."""
    assert main(["run", "paper/baseline", str(tmp_path / "missing.yaml"), "--out", str(tmp_path / "out")]) == 2
    assert not (tmp_path / "out").exists()
    assert capsys.readouterr().err.count("\n") == 1


def test_out_folder_with_other_files_is_refused(tmp_path, capsys):
    """--out pointing at a folder of other files is refused and nothing in it is touched."""
    keep = tmp_path / "notes.txt"
    keep.write_text("mine")
    assert main(["run", "paper/baseline", "--out", str(tmp_path), "--duration", "0.05"]) == 2
    assert "1 file fjdsc did not write: 'notes.txt'" in capsys.readouterr().err
    assert keep.read_text() == "mine" and [p.name for p in tmp_path.iterdir()] == ["notes.txt"]


def test_earlier_run_is_replaced(short_run, tmp_path):
    """Running again into a run folder replaces that run."""
    out = tmp_path / "again"
    assert main(["run", "paper/baseline", "--out", str(out), "--duration", "0.05", "--no-plots"]) == 0
    assert main(["run", "paper/baseline", "--out", str(out), "--duration", "0.1", "--no-plots"]) == 0
    assert json.loads((out / "metrics.json").read_text())["sim_time_s"] == pytest.approx(0.1)


def test_metrics_compare_torque_with_effort_limits(short_run):
    """metrics.json gives the URDF effort limit per joint and the peak torque as a fraction of it."""
    metrics = json.loads((short_run / "metrics.json").read_text())
    assert len(metrics["effort_limit"]) == 2 and all(v > 0 for v in metrics["effort_limit"])
    np.testing.assert_allclose(np.array(metrics["max_abs_torque_to_limit"]) * metrics["effort_limit"],
                               metrics["max_abs_torque"])


def test_set_overrides_nested_keys(tmp_path):
    """--set controller.theta_hat0.fraction=0.8 reaches the run and its written config."""
    out = tmp_path / "r"
    assert main(["run", "paper/baseline", "--out", str(out), "--duration", "0.05", "--no-plots",
                 "--set", "controller.theta_hat0.fraction=0.8", "--set", "simulation.rtol=1e-7"]) == 0
    config = yaml.safe_load((out / "config.yaml").read_text())
    assert config["controller"]["theta_hat0"] == {"fraction": 0.8}
    assert config["simulation"]["rtol"] == pytest.approx(1e-7)
    assert config["controller"]["gains"]["Lambda1"] == 60.0  # the rest of the section is kept


def test_set_without_equals_is_one_line(capsys):
    """A --set without KEY=VALUE exits 2 with one line."""
    assert main(["run", "paper/baseline", "--set", "controller.theta_hat0.fraction"]) == 2
    assert "expected KEY=VALUE" in capsys.readouterr().err


def test_metrics_are_strict_json_for_a_joint_held_still(tmp_path):
    """A reference of amplitude 0 (a joint held still) gives null error ratios, never NaN or Infinity."""
    out = tmp_path / "still"
    assert main(["run", "paper/baseline", "--out", str(out), "--duration", "0.05", "--no-plots", "-q",
                 "--set", "reference.amplitude=0"]) == 0
    text = (out / "metrics.json").read_text()

    def refuse(token):
        raise AssertionError(f"metrics.json holds {token}, which is not JSON")

    metrics = json.loads(text, parse_constant=refuse)
    assert metrics["max_abs_error_ratio"] == [None, None]


def test_gains_of_a_config_use_its_suggest_options(capsys):
    """``fjdsc gains CONFIG.yaml`` sizes the gains with the config's own ``suggest`` options, as ``run`` does."""
    from fjdsc.config import load_experiment
    from fjdsc.experiment.build import build

    config = str(configs_dir() / "arms" / "ur5_fj.yaml")  # gains: {suggest: {bandwidth: 20}}
    assert main(["gains", config, "-q"]) == 0
    printed = yaml.safe_load(capsys.readouterr().out)["controller"]["gains"]
    used = build(load_experiment(config)).gains_section
    np.testing.assert_allclose(printed["Lambda1"], used["Lambda1"], rtol=1e-3)
    assert min(printed["Lambda1"]) >= 20.0 - 1e-9
    assert main(["gains", config, "-q", "--bandwidth", "40"]) == 0  # a flag given wins
    assert min(yaml.safe_load(capsys.readouterr().out)["controller"]["gains"]["Lambda1"]) >= 40.0 - 1e-9


def test_gain_notes_and_limits_are_one_line_warnings(tmp_path, capsys):
    """The gain procedure's notes reach ``fjdsc run`` as one ``fjdsc: warning:`` line each; -q hides them."""
    args = ["run", "sampled/ur5_1khz", "--out", str(tmp_path / "r"), "--duration", "0.01", "--no-plots"]
    assert main(args) == 0
    warned = [line for line in capsys.readouterr().err.splitlines() if line.startswith("fjdsc: warning:")]
    assert any("error budget" in line for line in warned) and all("suggested gains" in line for line in warned)
    assert main(args + ["-q"]) == 0
    assert capsys.readouterr().err == ""


def test_reference_outside_joint_limits_is_warned():
    """A reference that leaves a joint's URDF range is named in a warning (joint, range, limits)."""
    from fjdsc.config import load_experiment, parse_assignment
    from fjdsc.errors import FjdscWarning
    from fjdsc.experiment.build import build

    with pytest.warns(FjdscWarning, match=r"joint 'shoulder_pan_joint' moves over \[5.6, 6.4\], "
                                          r"outside its URDF limits \[-6.283, 6.283\]"):
        build(load_experiment("ur5_fj", parse_assignment("reference.offset=6.0")))


def test_run_summary_gives_peak_torque(short_run, capsys):
    """The run's one-line summary gives the peak torque and its share of the effort limit."""
    assert main(["run", "paper/baseline", "--out", str(short_run.parent / "again2"), "--duration", "0.05",
                 "--no-plots", "-q"]) == 0
    out = capsys.readouterr().out
    assert "peak |u| = [" in out and "N.m" in out and "effort limit" in out


def test_params_of_a_config_loads_its_arm(capsys):
    """``fjdsc params CONFIG.yaml`` uses the config's robot section (locked joints, gravity)."""
    assert main(["params", str(configs_dir() / "panda_fj.yaml")]) == 0
    assert "43 base parameters" in capsys.readouterr().out
