""".ci/run: the README's test command beside two CPU-bound processes that never outlive the script.

The script is run with its install and test commands replaced by ``exit CODE`` (after
``sleep SLEEP``) and its busy loops by sleeping ones: what is checked is its plumbing
(exit status, the EXIT trap, the loops that stop when their parent is gone), not the load.
"""

from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = (ROOT / ".ci" / "run").read_text()
#: [s] The longest this test waits for a process to end: a guard against a hang, not a timing check.
HANG_GUARD_S = 120.0
#: The test command of the README (tests/docs/test_readme.py checks that the two agree).
TEST_COMMAND = "pip install '.[test]' && python -m pytest -q"


def _plumbing(folder: Path) -> Path:
    """The script with nothing installed, no suite, and burners that sleep instead of spinning."""
    replaced = {
        "python -m pip install --upgrade pip -q\n": "",
        "apt-get update -q\n": "",
        "apt-get install -y -q chromium\n": "",
        "import os, sys\n": "import os, sys, time\n",
        "    for _ in range(100_000):\n        pass\n": "    time.sleep(0.01)\n",
        TEST_COMMAND: 'echo "${burners[*]}" > burners.txt; sleep "$SLEEP"; exit "$CODE"',
        'cd "$(dirname "$0")/.."\n': "",
    }
    text = SCRIPT
    for old, new in replaced.items():
        assert text.count(old) == 1, f".ci/run no longer has {old!r}"
        text = text.replace(old, new)
    path = folder / "run"
    path.write_text(text)
    path.chmod(0o755)
    return path


def _running(pid: int) -> bool:
    """Whether process pid exists and is not a zombie."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except (FileNotFoundError, ProcessLookupError):
        return False


def _wait_until(condition, what: str) -> None:
    end = time.monotonic() + HANG_GUARD_S
    while not condition():
        assert time.monotonic() < end, what
        time.sleep(0.05)


def _start(folder: Path, code: int, sleep: float) -> subprocess.Popen:
    return subprocess.Popen(["bash", str(_plumbing(folder))], cwd=folder, start_new_session=True,
                            env={**os.environ, "CODE": str(code), "SLEEP": str(sleep)})


def _burners(folder: Path) -> list[int]:
    _wait_until(lambda: (folder / "burners.txt").is_file() and (folder / "burners.txt").read_text().strip(),
                "the script did not start its burners")
    return [int(pid) for pid in (folder / "burners.txt").read_text().split()]


def test_ci_runs_the_readme_test_command_beside_two_burners():
    """.ci/run starts two busy loops in the background, then the README's test command."""
    assert SCRIPT.count(TEST_COMMAND) == 1 and SCRIPT.index("burners+=") < SCRIPT.index(TEST_COMMAND)
    assert "for _ in 1 2; do" in SCRIPT and "trap stop_burners EXIT" in SCRIPT and "set -euo pipefail" in SCRIPT


@pytest.mark.parametrize("code", [0, 7])
def test_ci_keeps_the_test_commands_exit_status_and_ends_its_burners(tmp_path, code):
    """The script exits with its test command's status, and its two burners are gone when it returns (the EXIT trap)."""
    proc = _start(tmp_path, code, 0)
    assert proc.wait(timeout=HANG_GUARD_S) == code
    burners = _burners(tmp_path)
    assert len(burners) == 2 and not any(_running(pid) for pid in burners)


def test_burners_do_not_outlive_a_killed_script(tmp_path):
    """Killed outright (SIGKILL: no trap runs), the script leaves no burner: each sees its parent gone and stops."""
    proc = _start(tmp_path, 0, HANG_GUARD_S)
    try:
        burners = _burners(tmp_path)
        assert all(_running(pid) for pid in burners)
        proc.kill()
        assert proc.wait(timeout=HANG_GUARD_S) == -signal.SIGKILL
        _wait_until(lambda: not any(_running(pid) for pid in burners), "a burner outlived the script")
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)  # the script's own `sleep`, left behind by SIGKILL
        except ProcessLookupError:
            pass


def test_ci_runs_the_linter_and_the_type_checker_configured_in_pyproject():
    """.ci/run ends with ``ruff check .`` and ``mypy``, both configured in pyproject.toml."""
    tomllib = pytest.importorskip("tomllib")  # Python 3.11+

    lines = [line.strip() for line in SCRIPT.splitlines()]
    assert lines.index("ruff check .") > lines.index(TEST_COMMAND) and lines.index("mypy") > lines.index(TEST_COMMAND)
    tools = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]
    assert tools["ruff"]["lint"]["select"] and tools["mypy"]["packages"] == ["fjdsc"]
