"""Hostile command lines: each exits 2 with one line on stderr, no traceback, and nothing written or deleted."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from fjdsc._resources import urdf_dir
from fjdsc.cli.main import main

PAPER_URDF = str(urdf_dir() / "two_link_fj.urdf")


def _tree(root: Path) -> dict[str, bytes]:
    return {str(p.relative_to(root)): (p.read_bytes() if p.is_file() else b"<dir>") for p in sorted(root.rglob("*"))}


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    """A working folder holding a user's file, a bad YAML, a non-run folder and a file where a folder might go."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "notes.txt").write_text("mine")
    (tmp_path / "bad.yaml").write_text("robot: [unclosed\n")
    (tmp_path / "list.yaml").write_text("- a\n")
    (tmp_path / "folder").mkdir()
    (tmp_path / "folder" / "keep.txt").write_text("keep")
    (tmp_path / "binary.yaml").write_bytes(b"\xff\xfe\x00\x81")
    (tmp_path / "broken.urdf").write_text("<robot name='x'><link name='a'>")
    (tmp_path / "run_like").mkdir()
    (tmp_path / "run_like" / "metrics.json").write_text("[1, 2, 3]")
    (tmp_path / "run_like" / "config.yaml").write_text("a: 1\n")
    (tmp_path / "run_like" / "timeseries.csv").write_text("t,q_1\n0,0\n1\n")
    return tmp_path


CASES = {
    "no command": [],
    "unknown command": ["frobnicate"],
    "run without config": ["run"],
    "run unknown flag": ["run", "paper/baseline", "--frob"],
    "run missing config": ["run", "missing.yaml"],
    "run folder as config": ["run", "folder"],
    "run bad yaml": ["run", "bad.yaml"],
    "run list yaml": ["run", "list.yaml"],
    "run binary yaml": ["run", "binary.yaml"],
    "run one bad of two": ["run", "paper/baseline", "bad.yaml"],
    "run same name twice": ["run", "paper/baseline", "paper/baseline", "--out", "twice"],
    "run duration negative": ["run", "paper/baseline", "--duration", "-1"],
    "run duration nan": ["run", "paper/baseline", "--duration", "nan"],
    "run duration text": ["run", "paper/baseline", "--duration", "long"],
    "run duration huge": ["run", "paper/baseline", "--duration", "1e400"],
    "run set without value": ["run", "paper/baseline", "--set", "simulation.duration"],
    "run set bad value": ["run", "paper/baseline", "--set", "simulation.duration=abc"],
    "run set unknown key": ["run", "paper/baseline", "--set", "simulation.speed=2"],
    "run set bad yaml": ["run", "paper/baseline", "--set", "joints.stiffness=[1,"],
    "run set name escapes": ["run", "paper/baseline", "--set", "name=../../escape"],
    "run set alias bomb": ["run", "paper/baseline", "--set",
                           "description=" + "{a: &a [x,x,x,x,x,x,x,x,x], b: &b [*a,*a,*a,*a,*a,*a,*a,*a,*a], "
                           "c: &c [*b,*b,*b,*b,*b,*b,*b,*b,*b], d: &d [*c,*c,*c,*c,*c,*c,*c,*c,*c], "
                           "e: &e [*d,*d,*d,*d,*d,*d,*d,*d,*d], f: [*e,*e,*e,*e,*e,*e,*e,*e,*e]}"],
    "run out in a user folder": ["run", "paper/baseline", "--duration", "0.01", "--out", "folder"],
    "run out is a file": ["run", "paper/baseline", "--duration", "0.01", "--out", "notes.txt"],
    "run q and v together": ["run", "paper/baseline", "-q", "-v"],
    "params unknown robot": ["params", "nobody"],
    "params robot with slash": ["params", "no/such/dir/robot"],
    "params gravity text": ["params", "two_link_fj", "--gravity", "a", "b", "c"],
    "params gravity nan": ["params", "two_link_fj", "--gravity", "nan", "0", "0"],
    "params gravity two": ["params", "two_link_fj", "--gravity", "0", "0"],
    "params lock unknown": ["params", "ur5", "--lock", "no_such_joint"],
    "params broken urdf": ["params", "broken.urdf"],
    "params missing urdf": ["params", "missing.urdf"],
    "params bad yaml": ["params", "bad.yaml"],
    "params user file": ["params", "notes.txt"],
    "gains without K": ["gains", "two_link_fj"],
    "gains negative K": ["gains", "two_link_fj", "--stiffness", "-100", "--motor-inertia", "0.01"],
    "gains K count": ["gains", "two_link_fj", "--stiffness", "1", "2", "3", "--motor-inertia", "0.01"],
    "gains K text": ["gains", "two_link_fj", "--stiffness", "stiff", "--motor-inertia", "0.01"],
    "gains bad ratio": ["gains", "two_link_fj", "--stiffness", "100", "--motor-inertia", "0.01", "--ratio", "0.5"],
    "gains bad yaml": ["gains", "bad.yaml"],
    "view missing folder": ["view", "missing_run"],
    "view user folder": ["view", "folder"],
    "view bad port": ["view", "folder", "--port", "99999"],
    "export missing folder": ["export-html", "missing_run"],
    "export user folder": ["export-html", "folder"],
    "export bad speed": ["export-html", "folder", "--speed", "-1"],
    "reproduce negative duration": ["reproduce", "--duration", "-1", "--out", "rep"],
    "reproduce out is a file": ["reproduce", "--duration", "0.01", "--out", "notes.txt"],
    "study missing file": ["study", "missing.yaml"],
    "study bad yaml": ["study", "bad.yaml"],
    "study repeat zero": ["study", "studies/computing_times", "--repeat", "0"],
    "study scheduler local:0": ["study", "studies/computing_times", "--scheduler", "local:0"],
    "study scheduler without scheme": ["study", "studies/computing_times", "--scheduler", "127.0.0.1:8786"],
    "study out is a file": ["study", "studies/computing_times", "--out", "notes.txt"],
    "study out in a user folder": ["study", "studies/computing_times", "--out", "folder"],
    "study out in a run folder": ["study", "studies/computing_times", "--out", "run_like", "--resume"],
}


@pytest.mark.parametrize("label", list(CASES))
def test_hostile_command_lines(workdir, capsys, label):
    """Exit 2, exactly one line on stderr naming what is wrong, no traceback, the folder untouched."""
    before = _tree(workdir)
    code = main(CASES[label])
    captured = capsys.readouterr()
    assert code == 2, (code, captured.err)
    lines = [line for line in captured.err.splitlines() if line.strip()]
    assert len(lines) == 1, captured.err
    assert "Traceback" not in captured.err and "unexpected" not in captured.err, captured.err
    assert _tree(workdir) == before


@pytest.mark.parametrize("args", [["run", "missing.yaml"], ["params", "nobody"], ["frob"], ["run", "bad.yaml", "-v"]])
def test_console_script_one_line(workdir, args):
    """Through a real process too: one line, exit 2; -v adds the traceback."""
    proc = subprocess.run([sys.executable, "-m", "fjdsc.cli.main", *args], capture_output=True, text=True, timeout=120,
                          cwd=workdir, env={**os.environ, "PYTHONWARNINGS": ""})
    assert proc.returncode == 2
    if "-v" in args:
        assert "Traceback" in proc.stderr and proc.stderr.strip().splitlines()[-1].startswith("fjdsc: error:")
    else:
        assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr


def test_version_and_help_are_fast_and_light(workdir):
    """--version answers without importing Pinocchio (lazy imports)."""
    code = ("import sys, fjdsc.cli.main; fjdsc.cli.main.build_parser(); "
            "print('pinocchio' in sys.modules, 'scipy' in sys.modules)")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert proc.stdout.split() == ["False", "False"], proc.stdout + proc.stderr
    proc = subprocess.run([sys.executable, "-m", "fjdsc.cli.main", "--version"], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 0 and proc.stdout.startswith("fjdsc ")


def test_broken_pipe_is_quiet(workdir):
    """``fjdsc params ur5 | head -1``: a reader that leaves early gets no BrokenPipeError traceback."""
    proc = subprocess.Popen([sys.executable, "-m", "fjdsc.cli.main", "params", "ur5"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, cwd=workdir)
    proc.stdout.close()  # the reader is gone before fjdsc writes its first line
    err = proc.stderr.read().decode()
    proc.wait(timeout=120)
    assert "Traceback" not in err and "BrokenPipe" not in err and err == "", err
    assert proc.returncode == 141


@pytest.mark.parametrize("target", ["user_animation", "user_file", "run_data"])
def test_export_html_never_writes_over_a_file_it_did_not_write(tmp_path, target, capsys):
    """export-html refuses to replace a user's file or a run's own data; its own page it replaces."""
    run = tmp_path / "run"
    assert main(["run", "paper/baseline", "--out", str(run), "--duration", "0.05", "--no-plots", "-q"]) == 0
    out = {"user_animation": run / "animation.html", "user_file": tmp_path / "mine.yaml",
           "run_data": run / "timeseries.csv"}[target]
    if not out.exists():
        out.write_text("mine\n")
    before = out.read_bytes()
    args = ["export-html", str(run)] + ([] if target == "user_animation" else ["--out", str(out)])
    assert main(args) == 2
    assert "is not an animation fjdsc wrote" in capsys.readouterr().err and out.read_bytes() == before
    out.unlink() if target != "run_data" else None
    if target == "user_animation":
        assert main(["export-html", str(run)]) == 0 and main(["export-html", str(run)]) == 0  # its own page: replaced
