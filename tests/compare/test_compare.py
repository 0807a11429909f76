"""``fjdsc compare``: every controller on the same experiment, its folders, table and failures."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import fjdsc.compare.run as compare_module
from fjdsc.compare.run import compare
from fjdsc.config import load_experiment
from fjdsc.errors import ConfigError
from tests.accuracy import accuracy

KINDS = ["singular_perturbation", "computed_torque_rigid", "pd_gravity"]


@pytest.fixture(scope="module")
def outcome(tmp_path_factory):
    """The paper's baseline for 0.5 s with three baselines (the rigid computed torque diverges within it)."""
    exp = load_experiment("paper/baseline", {"simulation": {"duration": 0.5}})
    return compare(exp, KINDS, tmp_path_factory.mktemp("cmp") / "out")


def test_one_run_folder_per_controller_from_the_same_initial_state(outcome):
    """Each controller has its run folder; all start from the same state and follow the same reference."""
    out, n = outcome.out_dir, outcome.results[KINDS[0]].n
    first = [np.loadtxt(out / k / "timeseries.csv", delimiter=",", skiprows=1)[0] for k in KINDS]
    for row in first[1:]:
        np.testing.assert_array_equal(row[: 1 + 5 * n], first[0][: 1 + 5 * n])  # t, q_d, q, dq, q_m, dq_m at t = 0


def test_table_holds_each_runs_metrics_and_marks_divergence(outcome):
    """compare.json's figures are the run folders' metrics; the diverging law is marked, the others are ok."""
    data = json.loads((outcome.out_dir / "compare.json").read_text())
    rows = {r["controller"]: r for r in data["controllers"]}
    assert list(rows) == KINDS
    assert rows["computed_torque_rigid"]["status"] == "diverged" and rows["computed_torque_rigid"]["message"]
    for kind in ("singular_perturbation", "pd_gravity"):
        assert rows[kind]["status"] == "ok"
    for kind in KINDS:
        metrics = json.loads((outcome.out_dir / kind / "metrics.json").read_text())
        for key in ("max_abs_error", "steady_max_abs_error", "rms_error", "max_abs_torque", "max_abs_deflection"):
            assert rows[kind][key] == metrics[key], (kind, key)
        assert rows[kind]["step_cpu_us"] > 0
        u = outcome.results[kind].u
        np.testing.assert_allclose(rows[kind]["rms_torque"], np.sqrt(np.mean(u**2, axis=0)))
    md = (outcome.out_dir / "compare.md").read_text()
    assert "| computed_torque_rigid | DIVERGED |" in md
    worst = max(rows["pd_gravity"]["max_abs_error"])
    assert f"| pd_gravity | ok | {worst:.3g} |" in md


def test_a_figure_per_joint(outcome):
    """figures/ holds one PNG per joint."""
    names = sorted(p.name for p in (outcome.out_dir / "figures").glob("*.png"))
    assert names == ["joint_1.png", "joint_2.png"]


def test_a_failing_controller_is_a_row_and_the_others_still_run(tmp_path, monkeypatch):
    """A controller whose run raises is a FAILED row with its message; the others are compared."""
    real_run = compare_module.run

    def run(setup, progress=None, **options):
        if type(setup.controller).__name__ == "PDGravity":
            raise RuntimeError("planted failure")
        return real_run(setup, progress, **options)

    monkeypatch.setattr(compare_module, "run", run)
    exp = load_experiment("paper/baseline", {"simulation": {"duration": 0.1}})
    got = compare(exp, ["pd_gravity", "singular_perturbation"], tmp_path / "out", plots=False)
    rows = {r.controller: r for r in got.rows}
    assert rows["pd_gravity"].status == "failed" and "planted failure" in rows["pd_gravity"].message
    assert rows["singular_perturbation"].status == "ok"
    assert "| pd_gravity | FAILED |" in (tmp_path / "out" / "compare.md").read_text()
    assert (tmp_path / "out" / "singular_perturbation" / "metrics.json").is_file()


def test_unknown_controller_is_refused_before_anything_is_written(tmp_path):
    """An unknown type is a ConfigError listing the known ones, and no folder is made."""
    exp = load_experiment("paper/baseline", {"simulation": {"duration": 0.1}})
    with pytest.raises(ConfigError, match="known types: adaptive_dsc, dsc_known"):
        compare(exp, ["pd_gravity", "pid"], tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_command_line(tmp_path):
    """`fjdsc compare CONFIG --controllers a,b --out DIR` exits 0 and writes compare.md; a bad name exits 2."""
    cmd = [sys.executable, "-m", "fjdsc.cli.main", "compare", "paper/baseline", "--controllers",
           "dsc_known,singular_perturbation", "--duration", "0.2", "--no-plots", "--out", str(tmp_path / "c")]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "singular_perturbation" in done.stdout and (tmp_path / "c" / "compare.md").is_file()
    bad = subprocess.run(cmd[:6] + ["pid"] + cmd[7:], capture_output=True, text=True, timeout=300)
    assert bad.returncode == 2 and "--controllers" in bad.stderr and "pd_gravity" in bad.stderr


def test_a_baseline_run_folder_reruns_and_plays(outcome, tmp_path):
    """A baseline's run folder is a whole run: its config.yaml runs again to the same metrics, and it exports to
    HTML."""
    from fjdsc.experiment.build import build, run
    from fjdsc.viewer.html import export_html

    folder = outcome.out_dir / "singular_perturbation"
    setup = build(load_experiment(folder / "config.yaml"))
    again = run(setup)[1]
    before = json.loads((folder / "metrics.json").read_text())  # saved by compare, maybe in another process
    np.testing.assert_allclose(again.max_abs_error, before["max_abs_error"], rtol=accuracy(setup.experiment.options))
    assert export_html(folder).is_file()


def _with_compare(tmp_path, compare_section: str, name: str = "cmp.yaml"):
    path = tmp_path / name
    path.write_text(f"extends: paper/baseline\nsimulation: {{duration: 0.2}}\ncompare:\n{compare_section}")
    return load_experiment(path)


def test_the_compare_section_sets_the_controllers_and_their_gains(tmp_path):
    """compare.controllers is the default list; compare.<type> is that controller's section in its run."""
    exp = _with_compare(tmp_path, "  controllers: [pd_gravity, singular_perturbation]\n"
                                  "  pd_gravity: {gains: {Kp: 7.0, Kd: 3.0}}\n")
    got = compare(exp, None, tmp_path / "out", plots=False)
    assert [r.controller for r in got.rows] == ["pd_gravity", "singular_perturbation"]
    used = json.loads((tmp_path / "out" / "pd_gravity" / "metrics.json").read_text())
    config = (tmp_path / "out" / "pd_gravity" / "config.yaml").read_text()
    assert "Kp" in config and "7.0" in config, config
    assert used["experiment"] == f"{exp.name}_pd_gravity"
    default = compare_module.experiment_for(load_experiment("paper/baseline"), "pd_gravity")
    assert default.config.controller.gains.Kp is None  # without the section: the rule's gains


@pytest.mark.parametrize("section, key", [
    ("  pd_gravity: {gains: {Kpp: 1}}\n", "compare.pd_gravity.gains.Kpp"),
    ("  pd_gravity: {gains: {Kp: -1}}\n", "compare.pd_gravity.gains.Kp"),
    ("  controllers: [pid]\n", "compare.controllers"),
    ("  controllers: []\n", "compare.controllers"),
    ("  adaptive_dsc: {gains: {suggest: {}}}\n", "compare.adaptive_dsc"),
    ("  lqr: {}\n", "compare.lqr"),
])
def test_a_bad_compare_section_is_refused_naming_the_key(tmp_path, section, key):
    """Unknown keys and types, bad values, an empty list, and the experiment's own type given twice."""
    with pytest.raises(ConfigError) as info:
        _with_compare(tmp_path, section)
    assert key in str(info.value), str(info.value)


def test_a_gain_of_the_wrong_length_stops_the_comparison_before_any_run(tmp_path):
    """Sizes are checked when the arm is known: the error names compare.<type>.gains.<gain>, nothing is written."""
    exp = _with_compare(tmp_path, "  pd_gravity: {gains: {Kp: [1.0, 2.0, 3.0]}}\n")
    with pytest.raises(ConfigError, match=r"compare\.pd_gravity\.gains\.Kp.*2 entries"):
        compare(exp, ["singular_perturbation", "pd_gravity"], tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_a_layer_that_changes_the_controller_type_replaces_the_section(tmp_path):
    """extends or --set with another controller.type start that section afresh (the DSC's keys are not kept)."""
    path = tmp_path / "pd.yaml"
    path.write_text("extends: paper/baseline\ncontroller: {type: pd_gravity, gains: {bandwidth: 4.0}}\n")
    exp = load_experiment(path)
    assert exp.config.controller.type == "pd_gravity" and exp.config.controller.gains.bandwidth == 4.0
    assert not any(k.startswith("controller.theta_hat0") for k in exp.origins)
    assert exp.source_of("controller.gains.bandwidth") == str(path)
    by_set = load_experiment("paper/baseline", {"controller": {"type": "singular_perturbation"}})
    assert by_set.config.controller.type == "singular_perturbation"
    same = load_experiment("paper/baseline", {"controller": {"type": "adaptive_dsc", "theta_hat0": {"fraction": 0.5}}})
    assert same.config.controller.gains.Lambda1 is not None  # the same type merges as before


def test_cost_figures_are_measured_for_every_law(outcome):
    """Each row has graph operations, a graph evaluation, a numpy law call and a step, all positive."""
    for row in outcome.rows:
        assert row.state_size == 0 and row.graph_ops > 0, row
        assert row.graph_eval_us > 0 and row.law_cpu_us > 0 and row.step_cpu_us > 0 and row.run_cpu_s > 0
    md = (outcome.out_dir / "compare.md").read_text()
    assert "| controller | x_c size | law graph ops |" in md


def test_the_law_graph_evaluates_the_law(outcome):
    """law_graph gives the same u as Controller.law at a run's sample (so its operation count is the law's)."""
    from fjdsc.compare.cost import law_graph
    from fjdsc.controllers import Measurement, ReferenceSample
    from fjdsc.experiment.build import build

    exp = load_experiment("paper/baseline", {"controller": {"type": "singular_perturbation"}})
    setup = build(exp)
    result = outcome.results["singular_perturbation"]
    i = 123
    y = (result.q[i], result.dq[i], result.q_m[i], result.dq_m[i])
    ref = setup.reference.sample(float(result.t[i]))
    u, _ = law_graph(setup.controller, setup.plant)(float(result.t[i]), np.zeros(0), *y, *ref)
    expected = setup.controller.law(float(result.t[i]), np.zeros(0), Measurement(*y), ReferenceSample(*ref)).u
    np.testing.assert_allclose(np.asarray(u).ravel(), expected, rtol=1e-12, atol=1e-9)
