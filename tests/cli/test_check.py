"""``fjdsc check``: the feasibility table, its warnings, exit codes (0, 1 with --strict, 2 a bad config), no file."""

from __future__ import annotations

import os
from pathlib import Path

from fjdsc._resources import configs_dir
from fjdsc.cli.main import main


def table_rows(out: str) -> dict[str, list[str]]:
    """The table's rows by joint name (cells split on two or more spaces)."""
    import re

    rows = {}
    for line in out.splitlines():
        if line.startswith("  ") and not line.strip().startswith(("joint ", "*")):
            cells = re.split(r"\s{2,}", line.strip())
            rows[cells[0]] = cells
    return rows


def test_a_feasible_config_prints_the_table_and_exits_0(tmp_path, capsys):
    """The UR5's bundled config: one row per joint with limits and margins, no warning, exit 0 even --strict,
    and no file written in the working folder."""
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        assert main(["check", "arms/ur5_fj", "--strict"]) == 0
    finally:
        os.chdir(cwd)
    assert list(tmp_path.iterdir()) == []
    captured = capsys.readouterr()
    assert "warning" not in captured.err
    rows = table_rows(captured.out)
    assert list(rows) == ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
                              "wrist_2_joint", "wrist_3_joint"]
    pan = rows["shoulder_pan_joint"]
    assert pan[1:4] == ["[-0.3, 0.3]", "[-6.283, 6.283]", "95%"]  # 1 - 0.3 / 2π
    assert pan[4:7] == ["0.9425", "3.15", "70%"]  # 0.3 π rad/s against 3.15 rad/s
    assert pan[9] == "150" and pan[10].endswith("%")
    assert "within every URDF limit" in captured.out


def test_broken_limits_warn_and_strict_exits_1(capsys):
    """2 Hz on the UR5: the velocity and effort lines come as warnings, the count closes the output; exit 0,
    and 1 with --strict."""
    args = ["check", "arms/ur5_fj", "--set", "reference.frequency=2.0"]
    assert main(args) == 0
    captured = capsys.readouterr()
    warned = [line for line in captured.err.splitlines() if line.startswith("fjdsc: warning:")]
    assert sum("above its URDF velocity limit" in line for line in warned) == 6
    assert any("'shoulder_lift_joint' needs 188.5 N.m" in line for line in warned)
    assert table_rows(captured.out)["shoulder_lift_joint"][6] == "-20%"
    assert captured.out.rstrip().endswith("8 limits broken")
    assert main(args + ["--strict"]) == 1


def test_a_bad_config_is_one_line_exit_2(tmp_path, capsys):
    """A config with a misspelt key is the usual one-line error naming it, exit 2."""
    bad = tmp_path / "bad.yaml"
    text = (Path(configs_dir()) / "arms" / "ur5_fj.yaml").read_text()
    bad.write_text(text.replace("  amplitude: 0.3", "  amplitud: 0.3"))
    assert main(["check", str(bad)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("fjdsc: error: ") and "\n" not in err and "amplitud" in err


def test_check_is_in_the_help(capsys):
    """``fjdsc --help`` lists the subcommand."""
    try:
        main(["--help"])
    except SystemExit:
        pass
    assert "check" in capsys.readouterr().out


def test_run_prints_the_same_warnings(tmp_path, capsys):
    """``fjdsc run`` builds the same check: its broken limits come as ``fjdsc: warning:`` lines before the run."""
    args = ["run", "arms/ur5_fj", "--set", "reference.frequency=2.0", "--duration", "0.2", "--no-plots",
            "--out", str(tmp_path / "run")]
    assert main(args) in (0, 3)
    warned = [line for line in capsys.readouterr().err.splitlines() if line.startswith("fjdsc: warning:")]
    assert sum("above its URDF velocity limit" in line for line in warned) == 6
