"""A hostile set of sample files for reference.type: file: each written here, each refused in one line that names
the config key, the file, and the column and the row where there is one; through the CLI: exit 2, no run folder."""

from __future__ import annotations

import re
import zipfile
from pathlib import Path

import numpy as np
import pytest

from fjdsc.cli.main import main
from fjdsc.errors import ConfigError
from tests.reference.test_file import build_file

GOOD = "t,joint1,joint2\n0,0,0\n0.1,0.1,0.2\n0.2,0.2,0.1\n0.3,0.1,0.0\n0.4,0.0,0.0\n"


def _npz(path: Path, **arrays) -> None:
    np.savez(path, **arrays)


def _parquet(path: Path, **columns) -> None:
    import pyarrow as pa
    import pyarrow.parquet as pq

    pq.write_table(pa.table(columns), path)


#: label -> (file name, how to write it (text, bytes or a function of the path), what the message says).
CASES = {
    "time repeats": ("a.csv", GOOD.replace("0.2,0.2", "0.1,0.2"), r"column 't', row 3 \(line 4\): times must "
                                                                   r"increase strictly, got 0\.1 s after 0\.1 s"),
    "time goes back": ("a.csv", GOOD.replace("0.3,0.1", "0.15,0.1"), r"column 't', row 4 \(line 5\)"),
    "nan": ("a.csv", GOOD.replace("0.2,0.2,0.1", "0.2,0.2,nan"),
            r"column 'joint2', row 3 \(line 4\): expected a finite number, got nan"),
    "inf": ("a.csv", GOOD.replace("0.1,0.1,0.2", "0.1,1e400,0.2"), r"column 'joint1', row 2 \(line 3\): expected a "
                                                                   r"finite number, got inf"),
    "text": ("a.csv", GOOD.replace("0.1,0.1,0.2", "0.1,up,0.2"), r"column 'joint1', row 2 \(line 3\): expected a "
                                                                  r"number, got 'up'"),
    "empty field": ("a.csv", GOOD.replace("0.1,0.1,0.2", "0.1,,0.2"), r"column 'joint1', row 2 \(line 3\)"),
    "short row": ("a.csv", GOOD.replace("0.1,0.1,0.2", "0.1,0.1"), r"row 2 \(line 3\) has 2 fields, the header has 3"),
    "missing joint": ("a.csv", "t,joint1\n0,0\n0.4,1\n", r"no column 'joint2' for the arm's joints \(joint1, "
                                                         r"joint2\); the columns are 't', 'joint1'"),
    "misspelt joint": ("a.csv", GOOD.replace("joint2", "Joint2"), r"no column 'joint2' .*'Joint2'"),
    "no t": ("a.csv", GOOD.replace("t,", "time,"), r"no column 't' \(the time \[s\]\); the columns are 'time'"),
    "name twice": ("a.csv", GOOD.replace("joint2", "joint1"), r"columns named twice: joint1"),
    "empty name": ("a.csv", GOOD.replace("joint2", ""), r"column 3: expected a column name"),
    "one row": ("a.csv", "t,joint1,joint2\n0,0,0\n", r"1 row: expected at least 2 samples"),
    "header only": ("a.csv", "t,joint1,joint2\n", r"0 rows: expected at least 2 samples"),
    "empty": ("a.csv", "", r"no header line"),
    "binary": ("a.csv", b"\xff\xfe\x00\x81garbage", r"not a CSV file: not UTF-8 text"),
    "ends before the run": ("a.csv", GOOD.replace("0.4,0.0,0.0\n", ""),
                            r"spans t = 0 \.\. 0\.3 s, which does not cover the run \(simulation\.duration = 0\.35"),
    "starts after the run": ("a.csv", "t,joint1,joint2\n1,0,0\n2,0,0\n", r"spans t = 1 \.\. 2 s"),
    "partial velocities": ("a.csv", "t,joint1,joint2,joint1.dq\n0,0,0,0\n0.4,0,0,0\n", r"no column 'joint2\.dq'"),
    "accelerations alone": ("a.csv", "t,joint1,joint2,joint1.ddq,joint2.ddq\n0,0,0,0,0\n0.4,0,0,0,0\n",
                            r"joint1\.ddq, \.\.\. without joint1\.dq"),
    "npz not a zip": ("a.npz", b"not a zip at all", r"not a readable NPZ file"),
    "npz wrong keys": ("a.npz", lambda p: _npz(p, t=np.arange(3.0), q=np.zeros((3, 2)), names=np.array(["a", "b"])),
                       r"arrays names, q, t: with 'q' expected t, q, joint_names"),
    "npz q shape": ("a.npz", lambda p: _npz(p, t=np.arange(3.0), q=np.zeros((4, 2)), joint_names=np.array(["joint1",
                                                                                                         "joint2"])),
                    r"array 'q' has shape \(4, 2\), expected \(len\(t\), len\(joint_names\)\) = \(3, 2\)"),
    "npz 2-D column": ("a.npz", lambda p: _npz(p, t=np.arange(3.0), joint1=np.zeros((3, 2))),
                       r"array 'joint1' has shape \(3, 2\)"),
    "npz text column": ("a.npz", lambda p: _npz(p, t=np.arange(3.0), joint1=np.array(["a", "b", "c"]),
                                                joint2=np.zeros(3)), r"array 'joint1' holds <U1, expected numbers"),
    "npz nan": ("a.npz", lambda p: _npz(p, t=np.array([0, 0.2, 0.4]), joint1=np.array([0, np.nan, 0]),
                                        joint2=np.zeros(3)), r"column 'joint1', row 2: expected a finite number"),
    "npz bomb": ("a.npz", lambda p: _bomb(p), r"unpacked, more than"),
    "parquet broken": ("a.parquet", b"PAR1 not really", r"not a readable Parquet file"),
    "parquet text": ("a.parquet", lambda p: _parquet(p, t=[0.0, 0.4], joint1=["a", "b"], joint2=[0.0, 0.0]),
                     r"column 'joint1' holds string, expected numbers"),
    "parquet null": ("a.parquet", lambda p: _parquet(p, t=[0.0, 0.2, 0.4], joint1=[0.0, None, 1.0],
                                                     joint2=[0.0, 0.0, 0.0]),
                     r"column 'joint1', row 2: expected a finite number, got nan"),
    "unknown suffix": ("a.txt", GOOD, r"unknown file type '\.txt', expected one of \.csv, \.npz, \.parquet"),
}


def _bomb(path: Path) -> None:
    """An NPZ whose one member claims 300 MB unpacked (zeros compress to nearly nothing)."""
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as archive:
        with archive.open("t.npy", "w", force_zip64=True) as member:
            chunk = bytes(10_000_000)
            for _ in range(30):
                member.write(chunk)


def write_case(tmp_path: Path, label: str) -> Path:
    name, content, _ = CASES[label]
    path = tmp_path / name
    if callable(content):
        content(path)
    elif isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content)
    return path


@pytest.mark.parametrize("label", list(CASES))
def test_bad_file_is_refused_in_one_line_naming_file_column_and_row(tmp_path, label):
    """One ConfigError: ``<config>: reference.path: <file>: column 'c', row k (line l): ...``."""
    path = write_case(tmp_path, label)
    with pytest.raises(ConfigError) as caught:
        build_file(path, duration=0.35)
    message = str(caught.value)
    assert "\n" not in message and len(message) < 600, message
    assert f"reference.path: {path}: " in message, message
    assert caught.value.key == "reference.path"
    assert re.search(CASES[label][2], message), message


def test_missing_file_names_the_path(tmp_path):
    """A path that is no file: refused naming reference.path and the path tried."""
    with pytest.raises(ConfigError, match=r"reference\.path: no such file .*nothing\.csv"):
        build_file(tmp_path / "nothing.csv")


@pytest.mark.parametrize("label", ["nan", "missing joint", "npz not a zip"])
def test_cli_refuses_a_bad_file_in_one_line_and_writes_no_run(tmp_path, capsys, monkeypatch, label):
    """fjdsc run of a config whose reference file is bad: exit 2, one line naming the file, no run folder."""
    monkeypatch.chdir(tmp_path)
    path = write_case(tmp_path, label)
    config = tmp_path / "mine.yaml"
    config.write_text(f"extends: paper/baseline.yaml\nname: mine\nreference:\n  type: file\n  path: {path.name}\n")
    out = tmp_path / "runs"
    assert main(["run", str(config), "--out", str(out), "--duration", "0.35", "--no-plots", "-q"]) == 2
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert len(err) == 1 and err[0].startswith("fjdsc: error: ") and path.name in err[0], err
    assert "mine.yaml: reference.path: " in err[0] and "Traceback" not in err[0]
    assert not out.exists()
