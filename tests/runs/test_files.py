"""Run folders: the marker, the refusals (user files, --out ., under a file, bad names, a held lock), the
replacement of fjdsc's own folders, stale temporary siblings, and run files that are corrupt.

Every refusal is checked for its error kind, one line naming the path, and a file tree unchanged to the byte.
"""

from __future__ import annotations

import fcntl
import json
import os
import shutil
from pathlib import Path

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from fjdsc._resources import configs_dir
from fjdsc.cli.main import main
from fjdsc.errors import ConfigError, RunFolderError
from fjdsc.files.folder import MARKER, MAX_NAME_LENGTH, check_run_name, prepare_output, read_marker
from fjdsc.runs.files import read_run

RUN_FILES = {"metrics.json", "timeseries.csv", "config.yaml"}
QUICK = ["--duration", "0.05", "--no-plots", "-q"]  # -q: stderr holds only what goes wrong


def snapshot(root: Path) -> dict[str, bytes | None]:
    """Every path under root with its bytes (None for a folder): what must not change when fjdsc refuses."""
    out: dict[str, bytes | None] = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for d in dirnames:
            out[os.path.relpath(os.path.join(dirpath, d), root)] = None
        for f in filenames:
            p = os.path.join(dirpath, f)
            out[os.path.relpath(p, root)] = b"<link>" if os.path.islink(p) else Path(p).read_bytes()
    return out


def one_line(err: str) -> str:
    """The single line of a user error (and that there is one, without a traceback)."""
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert err.startswith("fjdsc: error: "), err
    return err


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory) -> Path:
    """A real 0.05 s run written by ``fjdsc run`` (copied by the tests that change it)."""
    out = tmp_path_factory.mktemp("made") / "baseline"
    assert main(["run", "paper/baseline", "--out", str(out), *QUICK]) == 0
    return out


def copy_run(run_folder: Path, dest: Path) -> Path:
    """A copy of the module's run at dest."""
    shutil.copytree(run_folder, dest)
    return dest


def config_named(tmp_path: Path, name: object) -> Path:
    """The paper's baseline as a file of its own, with ``name`` set."""
    data = yaml.safe_load((configs_dir() / "paper" / "baseline.yaml").read_text())
    data["robot"]["urdf"] = str(configs_dir().parent / "urdf" / "two_link_fj.urdf")
    data["name"] = name
    path = tmp_path / "cfg" / "exp.yaml"
    path.parent.mkdir(exist_ok=True)
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.fixture
def no_build(monkeypatch):
    """Fails the test if an experiment is built (a refusal must come before any building or simulating)."""
    import fjdsc.experiment.build
    import fjdsc.paper.reproduce

    def refuse(*args, **kwargs):
        raise AssertionError("an experiment was built although its output folder is refused")

    monkeypatch.setattr(fjdsc.experiment.build, "build", refuse)
    monkeypatch.setattr(fjdsc.paper.reproduce, "build", refuse)


# ------------------------------------------------------------------------------------------------------------
# Output folders fjdsc must not write: each refused before anything is built, with nothing written or deleted.

def _user_files(root: Path, out: Path, count: int) -> None:
    out.mkdir()
    for i in range(count):
        (out / f"note{i}.txt").write_text(f"mine {i}")


def _user_subfolder(root: Path, out: Path) -> None:
    (out / "data").mkdir(parents=True)
    (out / "data" / "x.csv").write_text("1,2\n")


def _only_metrics(root: Path, out: Path) -> None:
    out.mkdir()
    (out / "metrics.json").write_text("{}")  # what used to count as "an earlier run"


def _marker_plus(extra: str, folder: bool = False):
    def make(root: Path, out: Path) -> None:
        out.mkdir()
        for name in RUN_FILES:
            (out / name).write_text("x")
        (out / MARKER).write_text(json.dumps({"fjdsc": "0.1.0", "format": 1, "files": sorted(RUN_FILES)}))
        if folder:
            (out / extra).mkdir()
            (out / extra / "inside.txt").write_text("mine")
        else:
            (out / extra).write_text("mine")
    return make


def _under_file(root: Path, out: Path) -> None:
    (root / "file.txt").write_text("a file")


def _is_file(root: Path, out: Path) -> None:
    out.write_text("a file, not a folder")


def _symlink(root: Path, out: Path) -> None:
    (root / "real").mkdir()
    (root / "real" / "keep.txt").write_text("mine")
    out.symlink_to(root / "real")


def _broken_marker(root: Path, out: Path) -> None:
    out.mkdir()
    (out / MARKER).write_text("not json")
    (out / "metrics.json").write_text("{}")


REFUSED = {
    "user-folder-1-file": ("out", lambda r, o: _user_files(r, o, 1), "1 file fjdsc did not write: 'note0.txt'"),
    "user-folder-7-files": ("out", lambda r, o: _user_files(r, o, 7), "7 files fjdsc did not write: 'note0.txt'"),
    "user-subfolder": ("out", _user_subfolder, "1 file fjdsc did not write: 'data'"),
    "metrics-json-without-marker": ("out", _only_metrics, "no .fjdsc-run marker"),
    "unreadable-marker": ("out", _broken_marker, "no .fjdsc-run marker"),
    "marker-plus-notes": ("out", _marker_plus("notes.txt"), "1 file fjdsc did not write: 'notes.txt'"),
    "marker-plus-unrecorded-animation": ("out", _marker_plus("animation.html"), "'animation.html'"),
    "marker-plus-subfolder": ("out", _marker_plus("mine", folder=True), "'mine'"),
    "under-a-file": ("file.txt/out", _under_file, "file.txt is a file, not a folder"),
    "deep-under-a-file": ("file.txt/a/b/out", _under_file, "file.txt is a file, not a folder"),
    "out-is-a-file": ("out", _is_file, "is a file"),
    "out-is-a-symlink": ("out", _symlink, "is a symbolic link"),
}


@pytest.mark.parametrize("case", sorted(REFUSED))
def test_run_refuses_a_folder_it_must_not_replace(case, tmp_path, capsys, no_build):
    """``fjdsc run --out`` into a folder it must not replace exits 2, one line naming it, nothing touched."""
    rel, make, expected = REFUSED[case]
    out = tmp_path / rel
    make(tmp_path, out)
    before = snapshot(tmp_path)
    assert main(["run", "paper/baseline", "--out", str(out), *QUICK]) == 2
    err = one_line(capsys.readouterr().err)
    assert str(out) in err and expected in err, err
    assert snapshot(tmp_path) == before


@pytest.mark.parametrize("where", ["cwd", "parent-of-cwd", "home", "root"])
def test_working_home_and_root_folders_are_refused(where, tmp_path, monkeypatch, capsys, no_build):
    """--out ., an ancestor of the working folder, the home folder and / are refused outright."""
    work = tmp_path / "a" / "work"
    work.mkdir(parents=True)
    (work / "mine.txt").write_text("mine")
    home = tmp_path / "home"
    home.mkdir()
    monkeypatch.setenv("HOME", str(home))
    monkeypatch.chdir(work)
    out = {"cwd": ".", "parent-of-cwd": "..", "home": str(home), "root": "/"}[where]
    before = snapshot(tmp_path)
    assert main(["run", "paper/baseline", "--out", out, *QUICK]) == 2
    err = one_line(capsys.readouterr().err)
    assert f"output folder {out} is the" in err, err
    assert snapshot(tmp_path) == before


@pytest.mark.parametrize("out", [".", "..", "~"])
def test_several_configs_refuse_working_and_home_folders(out, tmp_path, monkeypatch, capsys, no_build):
    """With several configs, the folder holding the runs cannot be the working folder, above it, or home."""
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.setenv("HOME", str(work))
    monkeypatch.chdir(work)
    target = str(work) if out == "~" else out
    assert main(["run", "paper/baseline", "paper/initial_50", "--out", target, *QUICK]) == 2
    assert f"output folder {target} is the" in one_line(capsys.readouterr().err)
    assert list(tmp_path.iterdir()) == [work] and list(work.iterdir()) == []


def test_empty_cwd_is_refused_too(tmp_path, monkeypatch, capsys, no_build):
    """--out . is refused even when the working folder is empty (it is not a folder of its own)."""
    monkeypatch.chdir(tmp_path)
    assert main(["run", "paper/baseline", "--out", ".", *QUICK]) == 2
    assert "is the working folder" in one_line(capsys.readouterr().err)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders (chmod does not stop it)")
def test_read_only_parent_is_refused(tmp_path, capsys, no_build):
    """An --out in a folder without write permission is refused before any simulation."""
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        assert main(["run", "paper/baseline", "--out", str(ro / "out"), *QUICK]) == 2
        assert "is not writable" in one_line(capsys.readouterr().err)
        assert list(ro.iterdir()) == []
    finally:
        ro.chmod(0o755)


@pytest.mark.parametrize("out", ["a\x00b", "n" * 300, "n" * 300 + "/out", "line\nbreak/x\x00"],
                         ids=["nul", "long-name", "long-parent", "newline-and-nul"])
def test_impossible_path_is_one_line(out, tmp_path, capsys, no_build):
    """An --out with a NUL byte or a name longer than the file system allows is one line, nothing written."""
    before = snapshot(tmp_path)
    assert main(["run", "paper/baseline", "--out", str(tmp_path / out), *QUICK]) == 2
    assert "output folder" in one_line(capsys.readouterr().err)
    assert snapshot(tmp_path) == before


def test_failure_after_the_check_leaves_nothing(tmp_path, monkeypatch, capsys):
    """A config error found while building, after the folder was prepared, leaves no folder and no lock."""
    import fjdsc.experiment.build

    def bad_build(exp):
        raise ConfigError("found while building", key="joints")

    monkeypatch.setattr(fjdsc.experiment.build, "build", bad_build)
    assert main(["run", "paper/baseline", "--out", str(tmp_path / "runs" / "deep" / "out"), *QUICK]) == 2
    assert "found while building" in one_line(capsys.readouterr().err)
    assert list(tmp_path.iterdir()) == []


def test_held_lock_refuses_a_second_run(tmp_path, capsys, no_build):
    """A folder whose lock another run holds is refused at once, and the holder's lock file stays."""
    lock = tmp_path / ".out.lock"
    with lock.open("w") as held:
        fcntl.flock(held, fcntl.LOCK_EX | fcntl.LOCK_NB)
        before = snapshot(tmp_path)
        assert main(["run", "paper/baseline", "--out", str(tmp_path / "out"), *QUICK]) == 2
        err = one_line(capsys.readouterr().err)
        assert "being written by another fjdsc run" in err and str(tmp_path / "out") in err
        assert snapshot(tmp_path) == before


def test_one_refused_folder_of_several_runs_nothing(tmp_path, capsys, no_build):
    """With several configs, one refused folder stops them all before anything is written."""
    _user_files(tmp_path, tmp_path / "initial_50", 1)
    before = snapshot(tmp_path)
    assert main(["run", "paper/baseline", "paper/initial_50", "--out", str(tmp_path), *QUICK]) == 2
    assert str(tmp_path / "initial_50") in one_line(capsys.readouterr().err)
    assert snapshot(tmp_path) == before


# ------------------------------------------------------------------------------------------------------------
# Experiment names that would leave --out.

BAD_NAMES = {
    "dotdot-slash": "../x", "absolute": "/abs/path", "nul": "a\x00b", "dot": ".", "dotdot": "..",
    "hidden": ".hidden", "backslash": "a\\b", "slash-inside": "a/b", "too-long": "n" * (MAX_NAME_LENGTH + 1),
    "newline": "a\nb", "tab": "a\tb", "escape": "a\x1bb", "delete": "a\x7fb", "blank": "   ",
    "line-separator": "a\u2028b", "next-line": "a\x85b",
}


@pytest.mark.parametrize("case", sorted(BAD_NAMES))
@pytest.mark.parametrize("several", [False, True], ids=["one", "several"])
def test_bad_experiment_name_is_refused_before_running(case, several, tmp_path, capsys, no_build):
    """A name that is not a plain folder name is a ConfigError on key ``name``; nothing is written anywhere."""
    config = config_named(tmp_path, BAD_NAMES[case])
    configs = [str(config), "paper/initial_50"] if several else [str(config)]
    before = snapshot(tmp_path)
    assert main(["run", *configs, "--out", str(tmp_path / "out"), *QUICK]) == 2
    err = one_line(capsys.readouterr().err)
    assert f"{config}: name: " in err, err
    assert snapshot(tmp_path) == before


@pytest.mark.parametrize("name", [*BAD_NAMES.values(), "", None, 3, ["a", "b"]])
def test_check_run_name_raises_config_error_on_name(name):
    """check_run_name refuses every name that is not a plain folder name, with key ``name``."""
    with pytest.raises(ConfigError) as info:
        check_run_name(name, source="x.yaml")
    assert info.value.key == "name" and "\n" not in str(info.value) and "\x00" not in str(info.value)


@pytest.mark.parametrize("name", ["baseline", "initial_50", "run-2", "a" * MAX_NAME_LENGTH, "ünïcode", "a.b"])
def test_check_run_name_accepts_plain_names(name):
    """Plain folder names pass unchanged."""
    assert check_run_name(name) == name


@settings(max_examples=500, deadline=None)
@given(st.text(max_size=120))
def test_accepted_names_never_leave_the_output_folder(name):
    """Every name check_run_name accepts is one printable folder name that stays inside --out."""
    try:
        check_run_name(name)
    except ConfigError as e:
        assert e.key == "name" and str(e).isprintable()
        return
    out = Path("/base/out")
    target = Path(os.path.normpath(out / name))
    assert target.parent == out and target.name == name and name.isprintable()


# ------------------------------------------------------------------------------------------------------------
# fjdsc's own folders are replaced, and say so.

def test_run_folder_carries_a_marker_listing_its_files(run_folder):
    """The marker is JSON with the version, the format and exactly the files the folder holds."""
    marker = read_marker(run_folder)
    assert marker is not None and marker["format"] == 1 and marker["fjdsc"]
    assert set(marker["files"]) == {p.name for p in run_folder.iterdir()} - {MARKER}
    assert RUN_FILES <= set(marker["files"])


def test_marked_folder_is_replaced_and_says_so(run_folder, tmp_path, capsys):
    """A folder fjdsc wrote is replaced by the new run, with one line saying so, and nothing left beside it."""
    out = copy_run(run_folder, tmp_path / "out")
    assert main(["run", "paper/baseline", "--out", str(out), "--duration", "0.1", "--no-plots"]) == 0
    assert f"replaced the earlier run in {out}" in capsys.readouterr().out
    assert json.loads((out / "metrics.json").read_text())["sim_time_s"] == pytest.approx(0.1)
    assert [p.name for p in tmp_path.iterdir()] == ["out"]


@pytest.mark.parametrize("error", [OSError(28, "No space left on device"), RuntimeError("plotting failed")],
                         ids=["disk-full", "other-failure"])
def test_failed_write_keeps_the_earlier_run(error, run_folder, tmp_path, monkeypatch, capsys):
    """A write that fails half way (disk full, a plotting error) leaves the earlier run as it was, no temp."""
    import fjdsc.runs.files

    out = copy_run(run_folder, tmp_path / "out")
    before = snapshot(tmp_path)

    def failing_savetxt(path, *args, **kwargs):
        Path(path).write_text("t,q_1\n0,")  # half a file, then the failure
        raise error

    monkeypatch.setattr(fjdsc.runs.files.np, "savetxt", failing_savetxt)
    if isinstance(error, OSError):
        assert main(["run", "paper/baseline", "--out", str(out), *QUICK]) == 2
        assert f"cannot write run folder {out}: No space left" in one_line(capsys.readouterr().err)
    else:  # a failure that is not fjdsc's own: one line too, and nothing lost
        assert main(["run", "paper/baseline", "--out", str(out), *QUICK]) == 2
        assert "unexpected RuntimeError: plotting failed" in one_line(capsys.readouterr().err)
    assert snapshot(tmp_path) == before


def test_default_folder_replacement_is_announced(tmp_path, monkeypatch, capsys):
    """``fjdsc run X`` into an existing runs/<name> replaces it and prints one line naming it."""
    monkeypatch.chdir(tmp_path)
    assert main(["run", "paper/baseline", *QUICK]) == 0
    assert "replaced" not in capsys.readouterr().out
    assert main(["run", "paper/baseline", *QUICK]) == 0
    assert "replaced the earlier run in runs/baseline" in capsys.readouterr().out
    assert sorted(p.name for p in (tmp_path / "runs").iterdir()) == ["baseline"]


def test_exported_animation_is_recorded_and_replaced(run_folder, tmp_path):
    """export-html adds animation.html to the marker, so a later run may replace the folder."""
    out = copy_run(run_folder, tmp_path / "out")
    assert main(["export-html", str(out), "--fps", "5"]) == 0
    assert "animation.html" in read_marker(out)["files"]
    assert main(["run", "paper/baseline", "--out", str(out), *QUICK]) == 0
    assert not (out / "animation.html").exists()


def test_stale_siblings_are_cleaned_when_the_lock_is_free(run_folder, tmp_path):
    """Temporary siblings a killed run left are removed; one that is not fjdsc's is left alone."""
    out = copy_run(run_folder, tmp_path / "out")
    copy_run(run_folder, tmp_path / ".out.new-abc123")
    copy_run(run_folder, tmp_path / ".out.old-def456")
    (tmp_path / ".out.new-user").mkdir()
    (tmp_path / ".out.new-user" / "mine.txt").write_text("mine")
    with prepare_output(out) as folder:
        assert folder.existed
    assert sorted(p.name for p in tmp_path.iterdir()) == [".out.new-user", "out"]
    assert (tmp_path / ".out.new-user" / "mine.txt").read_text() == "mine"


def test_run_set_aside_by_a_killed_swap_is_restored(run_folder, tmp_path):
    """A run renamed aside when the process died before the new one came in is put back in place."""
    aside = copy_run(run_folder, tmp_path / ".out.old-k1ll3d")
    before = snapshot(aside)
    with prepare_output(tmp_path / "out") as folder:
        assert folder.existed
    assert [p.name for p in tmp_path.iterdir()] == ["out"] and snapshot(tmp_path / "out") == before


def test_released_folder_leaves_no_lock_and_no_parent_made_for_nothing(tmp_path):
    """Preparing and releasing without writing leaves the tree as it was (parents it made are removed)."""
    with prepare_output(tmp_path / "a" / "b" / "out"):
        assert (tmp_path / "a" / "b" / ".out.lock").is_file()
    assert list(tmp_path.iterdir()) == []


# ------------------------------------------------------------------------------------------------------------
# fjdsc reproduce follows the same rules.

@pytest.fixture(scope="module")
def report_folder(tmp_path_factory) -> Path:
    """A short ``fjdsc reproduce`` output folder."""
    out = tmp_path_factory.mktemp("report") / "out"
    assert main(["reproduce", "--out", str(out), "--duration", "0.05"]) == 0
    return out


def test_report_folder_and_its_parts_carry_markers(report_folder):
    """The report folder, each of its run folders and figures/ carry markers listing exactly what they hold."""
    for folder in [report_folder, *(p for p in report_folder.iterdir() if p.is_dir())]:
        marker = read_marker(folder)
        assert marker is not None, folder
        assert set(marker["files"]) == {p.name for p in folder.iterdir()} - {MARKER}, folder
    assert read_marker(report_folder)["kind"] == "reproduce"
    assert read_marker(report_folder / "baseline")["kind"] == "run"
    assert [p.name for p in report_folder.parent.iterdir()] == ["out"]


def _nested_note(out: Path) -> str:
    (out / "baseline" / "notes.txt").write_text("mine")
    return "'baseline/notes.txt'"


def _top_note(out: Path) -> str:
    (out / "notes.txt").write_text("mine")
    return "'notes.txt'"


def _figure_note(out: Path) -> str:
    (out / "figures" / "mine.png").write_bytes(b"png")
    return "'figures/mine.png'"


@pytest.mark.parametrize("add", [_nested_note, _top_note, _figure_note], ids=["in-run", "top", "in-figures"])
def test_reproduce_refuses_a_report_folder_with_user_files(add, report_folder, tmp_path, capsys, no_build):
    """A user's file anywhere in a report folder makes ``fjdsc reproduce`` refuse it before any run."""
    out = copy_run(report_folder, tmp_path / "out")
    expected = add(out)
    before = snapshot(tmp_path)
    assert main(["reproduce", "--out", str(out), "--duration", "0.05"]) == 2
    err = one_line(capsys.readouterr().err)
    assert str(out) in err and expected in err, err
    assert snapshot(tmp_path) == before


@pytest.mark.parametrize("command", [["reproduce", "--duration", "0.05"], ["run", "paper/baseline", *QUICK]],
                         ids=["reproduce-into-run", "run-into-report"])
def test_folder_of_the_other_kind_is_refused(command, report_folder, run_folder, tmp_path, capsys, no_build):
    """A run does not replace a report folder, nor a report a run folder."""
    source = report_folder if command[0] == "run" else run_folder
    out = copy_run(source, tmp_path / "out")
    before = snapshot(tmp_path)
    assert main([*command, "--out", str(out)]) == 2
    assert "not a" in one_line(capsys.readouterr().err)
    assert snapshot(tmp_path) == before


def test_reproduce_into_the_working_folder_is_refused(tmp_path, monkeypatch, capsys, no_build):
    """``fjdsc reproduce --out .`` is refused before any run."""
    monkeypatch.chdir(tmp_path)
    assert main(["reproduce", "--out", ".", "--duration", "0.05"]) == 2
    assert "is the working folder" in one_line(capsys.readouterr().err)
    assert list(tmp_path.iterdir()) == []


# ------------------------------------------------------------------------------------------------------------
# Corrupt run files are named.

def _write(name: str, data: bytes | str):
    def corrupt(run: Path) -> None:
        (run / name).write_bytes(data.encode() if isinstance(data, str) else data)
    return corrupt


def _edit_series(edit):
    def corrupt(run: Path) -> None:
        lines = (run / "timeseries.csv").read_text().splitlines(keepends=True)
        (run / "timeseries.csv").write_text("".join(edit(lines)))
    return corrupt


def _truncate(run: Path) -> None:
    data = (run / "timeseries.csv").read_bytes()
    (run / "timeseries.csv").write_bytes(data[: len(data) - 7])


def _append(file: Path, data: bytes) -> None:
    file.write_bytes(file.read_bytes() + data)


def _drop_key(run: Path) -> None:
    metrics = json.loads((run / "metrics.json").read_text())
    del metrics["joint_names"]
    (run / "metrics.json").write_text(json.dumps(metrics))


def _replace_cell(lines: list[str]) -> list[str]:
    cells = lines[2].split(",")
    cells[3] = "abc"
    return [*lines[:2], ",".join(cells), *lines[3:]]


CORRUPT = {
    "metrics-not-json": ("metrics.json", _write("metrics.json", "{not json"), "not JSON"),
    "metrics-a-list": ("metrics.json", _write("metrics.json", "[1, 2]"), "expected a JSON object, got list"),
    "metrics-a-number": ("metrics.json", _write("metrics.json", "3"), "expected a JSON object, got int"),
    "metrics-no-joint-names": ("metrics.json", _drop_key, "joint_names"),
    "metrics-joint-names-wrong": ("metrics.json", _write("metrics.json", '{"joint_names": 5}'), "joint_names"),
    "metrics-not-utf8": ("metrics.json", _write("metrics.json", b'{"a": "\xff\xfe"}'), "not UTF-8"),
    "metrics-missing": ("metrics.json", lambda r: (r / "metrics.json").unlink(), "has no metrics.json"),
    "config-a-list": ("config.yaml", _write("config.yaml", "- a\n- b\n"), "expected a mapping"),
    "config-a-string": ("config.yaml", _write("config.yaml", "hello\n"), "expected a mapping"),
    "config-not-yaml": ("config.yaml", _write("config.yaml", "a: [1, 2\n"), "not YAML"),
    "config-not-utf8": ("config.yaml", _write("config.yaml", b"name: \xc3\x28\n"), "not UTF-8"),
    "series-truncated": ("timeseries.csv", _truncate, "truncated"),
    "series-ragged-row": ("timeseries.csv", _edit_series(lambda ls: [*ls[:3], ls[3].rstrip("\n") + ",1\n", *ls[4:]]),
                          "line 4: "),
    "series-short-row": ("timeseries.csv", _edit_series(lambda ls: [*ls[:5], "0.1,0.2\n", *ls[5:]]), "line 6: 2 cells"),
    "series-non-numeric": ("timeseries.csv", _edit_series(_replace_cell), "line 3, column"),
    "series-header-only": ("timeseries.csv", _edit_series(lambda ls: ls[:1]), "no rows"),
    "series-empty": ("timeseries.csv", _write("timeseries.csv", ""), "header"),
    "series-bad-header": ("timeseries.csv", _edit_series(lambda ls: ["x" + ls[0], *ls[1:]]), "line 1"),
    "series-not-utf8": ("timeseries.csv", lambda r: _append(r / "timeseries.csv", b"\xff\n"), "not UTF-8"),
}


def _corrupt_copy(run_folder: Path, tmp_path: Path, case: str) -> tuple[Path, Path]:
    file, corrupt, _ = CORRUPT[case]
    run = copy_run(run_folder, tmp_path / "run")
    corrupt(run)
    return run, run / file


@pytest.mark.parametrize("case", sorted(CORRUPT))
def test_read_run_names_the_corrupt_file(case, run_folder, tmp_path):
    """read_run raises RunFolderError with one line naming the file and what is wrong in it."""
    run, file = _corrupt_copy(run_folder, tmp_path, case)
    with pytest.raises(RunFolderError) as info:
        read_run(run)
    message = str(info.value)
    assert "\n" not in message and (str(file) in message or f"{run} has no" in message), message
    assert CORRUPT[case][2] in message, message


@pytest.mark.parametrize("command", ["export-html", "view"])
@pytest.mark.parametrize("case", ["metrics-a-list", "metrics-not-json", "config-a-list", "series-truncated",
                                  "series-non-numeric", "metrics-not-utf8"])
def test_viewer_commands_of_a_corrupt_run_exit_2(command, case, run_folder, tmp_path, capsys):
    """``fjdsc export-html`` and ``fjdsc view`` of a corrupt run exit 2 with one line, writing nothing."""
    run, file = _corrupt_copy(run_folder, tmp_path, case)
    before = snapshot(tmp_path)
    assert main([command, str(run)]) == 2
    assert str(file) in one_line(capsys.readouterr().err)
    assert snapshot(tmp_path) == before


def test_a_run_that_is_fine_reads_back(run_folder):
    """The untouched run reads back with its joints and every row of its table."""
    run = read_run(run_folder)
    assert run.n == 2 and len(run.series["t"]) > 1


@pytest.mark.parametrize("config, kind", [("ur5_fj", "adaptive_dsc"), ("paper/baseline", "rbf_nn_backstepping")])
def test_resolved_config_of_suggested_gains_writes_them_without_a_warning(config, kind):
    """A section whose gains are suggested is written back as the union member it is (no serializer warning)."""
    import warnings

    from fjdsc.config import load_experiment
    from fjdsc.errors import FjdscWarning
    from fjdsc.experiment.build import build
    from fjdsc.runs.files import resolved_config

    exp = load_experiment(config, {"controller": {"type": kind}})  # both sections suggest their gains
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warnings.simplefilter("ignore", FjdscWarning)  # the gain procedure's notes on the paper arm
        setup = build(exp)
        config = resolved_config(setup)
    assert config["controller"]["type"] == kind and config["controller"]["gains"]
