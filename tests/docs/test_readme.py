"""The README tells the truth: its Python example runs and CI calls its test command."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tests.accuracy import accuracy, agrees

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text()


def _blocks(lang: str) -> list[str]:
    return re.findall(rf"```{lang}\n(.*?)```", README, flags=re.S)


def test_quick_start_test_command_is_what_ci_runs():
    """The README's test command is the command .ci/run calls."""
    test_command = next(line for block in _blocks("bash") for line in block.splitlines() if "pytest" in line)
    assert test_command.strip() in (ROOT / ".ci" / "run").read_text()


def test_first_command_installs_what_reproduce_needs(tmp_path):
    """`fjdsc reproduce` runs with only the extras the README's first command installs (the others absent)."""
    from fjdsc._extras import EXTRAS

    first = next(line for block in _blocks("bash") for line in block.splitlines() if "fjdsc reproduce" in line)
    assert first.endswith("&& fjdsc reproduce"), first
    installed = set(re.findall(r"\.\[([\w,]+)\]", first)[0].split(",")) if "[" in first else set()
    absent = [d.split("[")[0] for extra, dists in EXTRAS.items() if extra not in installed for d in dists]
    absent += ["distributed"] if "dask" in absent else []
    script = (f"import sys\nfor name in {absent!r}:\n    sys.modules[name] = None\n"
              "from fjdsc.cli.main import main\n"
              f"sys.exit(main(['reproduce', '--out', {str(tmp_path / 'out')!r}, '--duration', '0.05', '--jobs', '1']))")
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=600, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert (tmp_path / "out" / "report.html").is_file()


@pytest.mark.parametrize("index", [0, 1])
def test_python_example_runs(tmp_path, index):
    """Each of the README's Controller.step examples (a sinusoid, via points) runs and tracks to within 0.05 rad
    at its end."""
    examples = _blocks("python")
    assert len(examples) == 2
    example = examples[index]
    proc = subprocess.run([sys.executable, "-c", example], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    errors = [float(v) for v in re.findall(r"[-+]?\d+\.\d+(?:e[-+]?\d+)?", proc.stdout.split("=")[-1])]
    assert len(errors) == 2 and max(abs(e) for e in errors) < 0.05


def test_own_arm_config_builds_and_runs(tmp_path):
    """The README's config for an arm without a shipped config loads, builds and starts tracking."""
    from fjdsc.config import load_experiment
    from fjdsc.experiment.build import build, run

    (config,) = [b for b in _blocks("yaml") if "robot:" in b]
    path = tmp_path / "arm.yaml"
    path.write_text(config)
    setup = build(load_experiment(path, {"simulation": {"duration": 0.2}}))
    assert setup.rigid.n == 7
    _, metrics = run(setup)
    assert not metrics.diverged and max(metrics.max_abs_error_ratio) < 0.05


def test_compare_section_example_is_a_valid_section(tmp_path):
    """The README's `compare:` example, laid over the paper's baseline, loads and names the controllers it lists."""
    from fjdsc.compare.run import compared_kinds
    from fjdsc.config import load_experiment

    (section,) = [b for b in _blocks("yaml") if b.startswith("compare:")]
    path = tmp_path / "cmp.yaml"
    path.write_text("extends: paper/baseline\n" + section)
    exp = load_experiment(path)
    assert compared_kinds(exp) == ["adaptive_dsc", "singular_perturbation", "rbf_nn_backstepping"]


@pytest.mark.parametrize("first_key", ["actuator:", "controller:\n  projection:"])
def test_real_loop_examples_load_and_build(tmp_path, first_key):
    """The README's loop-effects and projection examples, laid over the paper's baseline (sampled), build."""
    from fjdsc.config import load_experiment
    from fjdsc.experiment.build import build

    (section,) = [b for b in _blocks("yaml") if b.startswith(first_key)]
    path = tmp_path / "real.yaml"
    path.write_text("extends: paper/baseline\nsimulation: {mode: sampled, sample_rate: 50000}\n" + section)
    setup = build(load_experiment(path))
    assert setup.effects.active or setup.controller.projection is not None


def test_study_example_loads_and_plans_its_runs(tmp_path):
    """The README's study example is a valid study: two grid values, ten draws each."""
    from fjdsc.study.plan import plan_runs
    from fjdsc.study.spec import load_study

    (study,) = [b for b in _blocks("yaml") if b.startswith("name: my_study")]
    path = tmp_path / "study.yaml"
    path.write_text(study)
    runs = plan_runs(load_study(path))
    assert len(runs) == 20 and len({r.run_id for r in runs}) == 20


def _table_rows(marker: str) -> list[list[str]]:
    block = README.split(f"<!-- {marker}")[1].split("-->", 1)[1].split("<!--")[0]
    rows = [[c.strip() for c in line.strip().strip("|").split("|")] for line in block.strip().splitlines()]
    return [r for r in rows[2:]]  # after the header and its rule


def test_paper_table_is_what_the_runs_give():
    """Every number of the README's paper-runs table is what `fjdsc run paper/<name>` measures now."""
    from fjdsc.config import load_experiment
    from fjdsc.experiment.build import build, run

    rows = _table_rows("paper-table")
    assert {r[0] for r in rows} == {"baseline", "initial_50", "initial_80", "varying_gains", "disturbance"}
    for name, *cells in rows:
        setup = build(load_experiment(f"paper/{name}"))
        _, metrics = run(setup)
        rel = accuracy(setup.experiment.options)  # the table was measured in another process
        for cell, key in zip(cells, ("max_abs_error", "steady_max_abs_error", "max_abs_torque")):
            printed = [v.strip() for v in cell.split(",")]
            assert all(agrees(p, v, rel) for p, v in zip(printed, getattr(metrics, key))), (
                name, key, printed, getattr(metrics, key))


@pytest.mark.parametrize("name", ["paper", "ur5"])
def test_saved_comparisons_are_what_fjdsc_compare_gives_now(name, tmp_path):
    """The saved data list every controller type, and rerunning cheap rows gives their figures again."""
    import json

    from fjdsc.compare.run import compare
    from fjdsc.config import load_experiment
    from fjdsc.controllers import CONTROLLER_TYPES

    sys.path.insert(0, str(ROOT / "benchmarks"))
    from compare_runs import CONFIGS, results_path

    saved = {r["controller"]: r for r in json.loads(results_path(name).read_text())["controllers"]}
    assert list(saved) == list(CONTROLLER_TYPES)
    kinds = ["singular_perturbation", "pd_gravity"]
    experiment = load_experiment(ROOT / CONFIGS[name])
    again = compare(experiment, kinds, tmp_path / "c", plots=False)
    for row in again.rows:
        for key in ("max_abs_error", "steady_max_abs_error", "rms_error", "max_abs_torque"):
            np.testing.assert_allclose(getattr(row, key), saved[row.controller][key], rtol=accuracy(experiment.options),
                                       err_msg=f"{name} {row.controller} {key}")


def test_saved_study_rows_rerun_alone_with_their_command():
    """Rows of the saved Monte Carlo, rerun alone from their `fjdsc run ... --set ...` command, give their figures."""
    import json
    import shlex

    from fjdsc.config import command_overrides, load_experiment
    from fjdsc.experiment.build import build, run

    saved = json.loads((ROOT / "benchmarks" / "results" / "studies.json").read_text())["paper_monte_carlo"]
    for row in saved["reruns"][:2]:
        words = shlex.split(row["command"])
        assert words[:2] == ["fjdsc", "run"], row["command"]
        sets = [words[i + 1] for i, w in enumerate(words) if w == "--set"]
        setup = build(load_experiment(words[2], command_overrides(sets)))
        _, metrics = run(setup)
        saved_error = [row[f"max_abs_error[{j}]"] for j in range(len(metrics.max_abs_error))]
        # saved on another machine: the same run to the integrator's accuracy, not to the bit
        np.testing.assert_allclose(metrics.max_abs_error, saved_error, rtol=accuracy(setup.experiment.options),
                                   err_msg=row["command"])


def test_generated_blocks_are_rendered_from_saved_data():
    """Every generated block of README.md and docs/ is what tools/docs.py renders from benchmarks/results/."""
    proc = subprocess.run([sys.executable, str(ROOT / "tools" / "docs.py"), "--check"],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr


def test_the_check_names_a_stale_block(monkeypatch):
    """A block edited by hand is not what its data render, and the check names it."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("docs_tool", ROOT / "tools" / "docs.py")
    docs = importlib.util.module_from_spec(spec)
    monkeypatch.setitem(sys.modules, spec.name, docs)
    spec.loader.exec_module(docs)
    block = next(b for b in docs.BLOCKS if b.name == "claims-table")
    start, end = block.markers
    page = f"intro\n{start}\nedited by hand\n{end}\nafter\n"
    assert docs.with_block(page, block, "rendered") == f"intro\n{start}\nrendered\n{end}\nafter\n"
    with pytest.raises(docs.StaleBlock, match="claims-table"):
        docs.with_block("no markers\n", block, "rendered")


def test_saved_arm_run_reruns_with_its_command():
    """A saved row of the arm tables, rerun now, gives its figures to the integrator's accuracy."""
    import json

    from fjdsc.config import command_overrides, load_experiment

    sys.path.insert(0, str(ROOT / "benchmarks"))
    from arm_runs import run_case

    from fjdsc.experiment.build import build

    saved = json.loads((ROOT / "benchmarks" / "results" / "arms.json").read_text())["sampled"]["paper_arm_1khz"]
    again = run_case(saved["config"], saved["sets"])
    assert again["diverged"] == saved["diverged"]
    options = build(load_experiment(ROOT / saved["config"], command_overrides(saved["sets"]))).experiment.options
    # saved on another machine: the same run to the integrator's accuracy, not to the bit
    np.testing.assert_allclose(again["steady_error_ratio"], saved["steady_error_ratio"], rtol=accuracy(options))


def test_saved_claims_are_the_claims_reproduce_judges():
    """The saved verdicts cover exactly the claims `fjdsc reproduce` judges now, in its order."""
    import json

    from fjdsc.paper.claims import CLAIMS

    saved = json.loads((ROOT / "benchmarks" / "results" / "claims.json").read_text())["claims"]
    assert [c["key"] for c in saved] == [c.key for c in CLAIMS]


@pytest.mark.parametrize("label", ["trajectories/paper_arm_excitation", "trajectories/paper_arm_file"])
def test_saved_trajectory_runs_rerun_with_their_config(label):
    """Rows of the trajectory table, rerun now from their config, give their errors to the integrator's accuracy,
    and the table lists every bundled trajectory config."""
    import json

    sys.path.insert(0, str(ROOT / "benchmarks"))
    from trajectory_runs import cases, run_case

    saved = json.loads((ROOT / "benchmarks" / "results" / "trajectories.json").read_text())["runs"]
    assert set(saved) == set(cases())
    again = run_case(saved[label]["config"])
    assert again["diverged"] == saved[label]["diverged"] and again["type"] == saved[label]["type"]
    # an error is a difference of q and q_d: the integrator's accuracy is on q (rtol x |q|), so the bound is
    # 10 x rtol of the largest amplitude [rad], and of it over the smallest moving amplitude for the ratios
    amplitude = np.asarray(saved[label]["amplitude"])
    error_tol = 10 * saved[label]["rtol"] * float(amplitude.max())
    ratio_tol = error_tol / float(amplitude[amplitude > 1e-6].min())
    for key, tol in (("max_error_ratio", ratio_tol), ("rms_error_ratio", ratio_tol), ("max_abs_error", error_tol),
                     ("steady_max_abs_error", error_tol)):
        np.testing.assert_allclose(again[key], saved[label][key], rtol=0, atol=tol, err_msg=key)
