"""Studies: the study file refused before any run when bad, seeded draws, local processes and a real
Dask LocalCluster giving the same table, failures as rows, resume, and a row rerun alone by its command."""

from __future__ import annotations

import json
import math
import shlex
from pathlib import Path

import pytest
import yaml

from fjdsc.cli.main import main
from fjdsc.config import load_experiment
from fjdsc.errors import ConfigError, RunFolderError
from fjdsc.study.draws import Draw, draw_values, run_seed
from fjdsc.study.plan import plan_runs
from fjdsc.study.runner import run_study
from fjdsc.study.spec import load_study
from fjdsc.study.table import COST_COLUMNS, RowLog, metric_values, read_table
from tests.accuracy import accuracy

#: A small study: 2 stiffnesses (one of them invalid) x 2 draws of the initial estimates, 0.3 s each.
SMALL = {
    "name": "small",
    "base": "paper/baseline",
    "set": {"simulation.duration": 0.3},
    "grid": {"joints.stiffness": [100.0, -1.0]},
    "draws": {"controller.theta_hat0.fraction": {"uniform": [0.0, 1.0]},
              "joints.motor_inertia": {"normal": [0.0197, 0.001]}},
    "repeat": 2,
    "seed": 7,
}


def study_file(folder: Path, content: dict, name: str = "study.yaml") -> Path:
    path = folder / name
    path.write_text(yaml.safe_dump(content), encoding="utf-8")
    return path


def comparable(rows: list[dict]) -> list[dict]:
    """Rows without the columns that measure time."""
    return [{k: v for k, v in r.items() if k not in COST_COLUMNS} for r in rows]


@pytest.fixture(scope="module")
def small_local(tmp_path_factory):
    """The small study run on 2 local processes: (study file, output folder, outcome)."""
    folder = tmp_path_factory.mktemp("study")
    path = study_file(folder, SMALL)
    return path, folder / "local", run_study(load_study(path), folder / "local", workers=2)


def test_local_processes_and_dask_cluster_give_identical_tables(small_local, tmp_path):
    """The same study on 2 local processes and on a 2-worker dask.distributed LocalCluster: identical rows."""
    path, _, local = small_local
    dask = run_study(load_study(path), tmp_path / "dask", scheduler="local:2")
    assert "Dask LocalCluster" in dask.executor and "local process" in local.executor
    assert [r["index"] for r in local.rows] == list(range(4))
    assert comparable(local.rows) == comparable(dask.rows)
    table = read_table(tmp_path / "dask" / "table.parquet")  # a column a row lacks is null there
    assert [{k: t[k] for k in r} for t, r in zip(comparable(table), comparable(dask.rows))] == comparable(dask.rows)


def test_a_run_that_raises_in_a_worker_is_an_error_row(small_local):
    """The invalid stiffness raises inside its worker: those runs are error rows naming the key, the others ran."""
    _, _, outcome = small_local
    status = {r["index"]: r["status"] for r in outcome.rows}
    assert status == {0: "ok", 1: "ok", 2: "error", 3: "error"}
    for row in outcome.rows[2:]:
        assert "joints.stiffness" in row["message"] and "positive" in row["message"]
    for row in outcome.rows[:2]:
        assert row["max_abs_error[0]"] > 0 and row["cost_s"] > 0 and row["message"] == ""


def test_rows_are_written_as_runs_finish_and_tables_hold_every_row(small_local):
    """rows.jsonl holds one line per run; table.csv and table.parquet one row per run, sorted by index."""
    _, folder, _ = small_local
    assert len(RowLog(folder / "rows.jsonl").read()) == 4
    table = read_table(folder / "table.parquet")
    assert [r["index"] for r in table] == [0, 1, 2, 3]
    assert len((folder / "table.csv").read_text().splitlines()) == 5
    assert {"seed", "status", "message", "command", "joints.stiffness", "cost_s", "solver.steps"} <= set(table[0])


def test_resume_skips_finished_runs(small_local, tmp_path):
    """After an interruption that lost the last finished run, --resume runs only that one and keeps the others."""
    path, folder, before = small_local
    copy = tmp_path / "copy"
    copy.mkdir()
    for name in (".fjdsc-study", "rows.jsonl"):
        (copy / name).write_bytes((folder / name).read_bytes())
    log = (copy / "rows.jsonl").read_text().splitlines()
    survivors = [line for line in log if json.loads(line)["index"] != 1]
    (copy / "rows.jsonl").write_text("\n".join(survivors) + "\n")
    with pytest.raises(RunFolderError, match="--resume"):
        run_study(load_study(path), copy, workers=1)
    after = run_study(load_study(path), copy, workers=1, resume=True)
    assert after.skipped == 1  # run 0; the error rows run again
    assert after.ran == 3
    kept = next(r for r in after.rows if r["index"] == 0)
    assert kept == next(r for r in before.rows if r["index"] == 0)  # not rerun: even its cost is the same
    assert comparable(after.rows) == comparable(before.rows)


def test_a_row_reruns_alone_with_its_command(small_local, tmp_path):
    """`fjdsc run` with a row's recorded --set values gives the row's metrics."""
    _, _, outcome = small_local
    row = outcome.rows[1]
    args = shlex.split(row["command"])
    assert args[:2] == ["fjdsc", "run"]
    assert main([*args[1:], "--out", str(tmp_path / "rerun"), "--no-plots", "-q"]) == 0
    metrics = json.loads((tmp_path / "rerun" / "metrics.json").read_text())
    rel = accuracy(load_experiment(tmp_path / "rerun" / "config.yaml").options)  # the row ran in another process
    for j, value in enumerate(metrics["max_abs_error"]):
        assert math.isclose(value, row[f"max_abs_error[{j}]"], rel_tol=rel)
    assert metrics["initial_theta_hat"][0] == pytest.approx(row["initial_theta_hat[0]"], rel=1e-15)


@pytest.mark.parametrize("content, key", [
    ({**SMALL, "grdi": {}}, "grdi"),
    ({**SMALL, "grid": {"joints.stiffness": []}}, "grid.joints.stiffness"),
    ({**SMALL, "repeat": -1}, "repeat"),
    ({**SMALL, "draws": {"joints.stiffness": {"uniform": [1.0, 2.0], "normal": [0, 1]}}}, "draws.joints.stiffness"),
    ({**SMALL, "draws": {"joints.stiffness": {"uniform": [2.0, 1.0]}}}, "draws.joints.stiffness"),
    ({**SMALL, "set": {"joints.stiffness": 3.0}}, None),
    ({k: v for k, v in SMALL.items() if k != "base"}, "base"),
])
def test_bad_study_files_are_refused_naming_the_key(tmp_path, content, key):
    """Unknown key, empty grid, negative repeat, bad draws, a key given twice, no base: ConfigError naming the key."""
    with pytest.raises(ConfigError) as info:
        load_study(study_file(tmp_path, content))
    if key is not None:
        assert info.value.key == key
    else:
        assert "joints.stiffness" in str(info.value) and "once" in str(info.value)
    assert "study.yaml" in str(info.value)


def test_a_key_the_config_does_not_know_is_refused_before_any_run(tmp_path):
    """A misspelt dotted key is refused naming it, and no output folder is made."""
    path = study_file(tmp_path, {**SMALL, "grid": {"joints.stifness": [1.0, 2.0]}})
    with pytest.raises(ConfigError, match="joints.stifness") as info:
        run_study(load_study(path), tmp_path / "out", workers=1)
    assert "study.yaml" in str(info.value)
    assert not (tmp_path / "out").exists()


def test_each_runs_draws_depend_on_its_index_and_the_study_seed_only():
    """run_seed and draw_values are reproducible, and differ between runs and between study seeds."""
    draws = {"a": Draw(uniform=(0.0, 1.0)), "b": Draw(lognormal=(0.0, 0.5), size=3)}
    assert draw_values(draws, run_seed(7, 3)) == draw_values(draws, run_seed(7, 3))
    assert draw_values(draws, run_seed(7, 3)) != draw_values(draws, run_seed(7, 4))
    assert run_seed(7, 3) != run_seed(8, 3)
    values = draw_values(draws, run_seed(1, 0))
    assert 0 <= values["a"] <= 1 and len(values["b"]) == 3 and min(values["b"]) > 0


def test_plan_gives_every_grid_combination_repeat_times(tmp_path):
    """Runs are the grid's product times repeat; repeats of one grid point share its values, not their draws."""
    spec = load_study(study_file(tmp_path, {**SMALL, "grid": {"joints.stiffness": [90.0, 110.0],
                                                                "reference.frequency": [0.5, 1.0, 2.0]}}), repeat=3)
    runs = plan_runs(spec)
    assert len(runs) == 2 * 3 * 3 == spec.run_count
    combos = {(r.values["joints.stiffness"], r.values["reference.frequency"]) for r in runs}
    assert len(combos) == 6
    assert len({r.values["controller.theta_hat0.fraction"] for r in runs}) == len(runs)
    assert len({r.run_id for r in runs}) == len(runs)


def test_identical_repeats_get_distinct_run_ids(tmp_path):
    """Without draws, repeats have the same config: their ids (the resume keys) still differ."""
    content = {k: v for k, v in SMALL.items() if k != "draws"}
    runs = plan_runs(load_study(study_file(tmp_path, content)))
    assert runs[0].data == runs[1].data
    assert runs[0].run_id != runs[1].run_id and runs[1].run_id.startswith(runs[0].run_id)


def test_setting_another_controller_type_replaces_the_section():
    """--set controller.type=pd_gravity gives a pd_gravity section, not the DSC's gains under another type."""
    exp = load_experiment("paper/baseline", {"controller": {"type": "pd_gravity"}})
    assert exp.config.controller.type == "pd_gravity"
    kept = load_experiment("paper/baseline", {"controller": {"type": "adaptive_dsc", "theta_hat0": {"fraction": 0.5}}})
    assert kept.config.controller.gains.Lambda3 == 150.0  # the same type: merged, gains kept


def test_metrics_are_read_from_a_dict_or_a_typed_object():
    """metric_values flattens lists per joint and nested figures, also from an object with to_json()."""
    metrics = {"max_abs_error": [0.1, 0.2], "solver": {"steps": 10}, "diverged": False, "joint_names": ["a", "b"]}

    class Typed:
        def to_json(self):
            return json.dumps(metrics)

    flat = {"max_abs_error[0]": 0.1, "max_abs_error[1]": 0.2, "solver.steps": 10.0, "diverged": False}
    assert metric_values(metrics) == flat == metric_values(Typed())


def test_cli_study_writes_table_and_summary(tmp_path):
    """`fjdsc study` writes table.parquet, table.csv and study.md; a second call without --resume is refused."""
    content = {**SMALL, "grid": {"joints.stiffness": [100.0]}, "repeat": 1}
    path = study_file(tmp_path, content)
    out = tmp_path / "out"
    assert main(["study", str(path), "--out", str(out), "--workers", "1", "-q"]) == 0
    assert {"table.parquet", "table.csv", "study.md", "rows.jsonl"} <= {p.name for p in out.iterdir()}
    text = (out / "study.md").read_text()
    assert "fjdsc run paper/baseline" in text and "joints.stiffness" in text
    assert main(["study", str(path), "--out", str(out), "--workers", "1", "-q"]) == 2
    assert main(["study", str(path), "--out", str(out), "--workers", "0"]) == 2


def test_a_folder_another_study_is_writing_is_refused(tmp_path):
    """While one study holds its folder's lock, a second study into the folder is refused naming the holder's pid,
    and the refusal leaves the holder's lock in place."""
    import os

    from fjdsc.study.lock import StudyLock, lock_path

    path = study_file(tmp_path, {**SMALL, "repeat": 1})
    with StudyLock(tmp_path / "out"):
        before = lock_path(tmp_path / "out").read_bytes()
        with pytest.raises(RunFolderError, match=f"another fjdsc study .pid {os.getpid()} "):
            run_study(load_study(path), tmp_path / "out", workers=1)
        assert lock_path(tmp_path / "out").read_bytes() == before
    assert not lock_path(tmp_path / "out").exists()
