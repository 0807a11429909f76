"""What an installation of fjdsc takes on disk, measured in a fresh virtual environment.

    python benchmarks/install_size.py --run    # pip install . (then .[test]) into a new venv, measure, rewrite the docs
    python benchmarks/install_size.py          # rewrite the README and docs/install.md blocks from the saved figures
    python benchmarks/install_size.py --check  # exit 1 when either block is not what the saved figures give

The saved figures are ``benchmarks/results/install_size.json``: the whole environment's size after
``pip install .`` and after ``pip install '.[test]'`` (the bytes of every file under the venv, as ``du -sb``
counts them), and each installed distribution's own files, largest first. ``tests/docs/test_readme.py`` runs the
check, so the stated sizes cannot drift from the measurement.
"""

from __future__ import annotations

import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from readme_block import README, block_script

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results" / "install_size.json"
INSTALL_MD = ROOT / "docs" / "install.md"
README_MARKERS = ("<!-- install-size:start (benchmarks/install_size.py) -->", "<!-- install-size:end -->")
DOCS_MARKERS = ("<!-- install-table:start (benchmarks/install_size.py) -->", "<!-- install-table:end -->")
#: Distributions listed in docs/install.md's table; the rest are summed as "everything else".
SHOWN = 10

#: Run inside the venv: every distribution's name and the bytes of its installed files.
_SIZES = """
import importlib.metadata as md, json, os
out = {}
for d in md.distributions():
    total = 0
    for f in d.files or ():
        p = d.locate_file(f)
        try:
            total += os.lstat(p).st_size
        except OSError:
            pass
    out[d.metadata["Name"]] = total
print(json.dumps(out))
"""


def tree_bytes(path: Path) -> int:
    """Bytes of every regular file under ``path`` (symlinks not followed)."""
    total = 0
    for folder, _, files in os.walk(path):
        for name in files:
            try:
                total += os.lstat(os.path.join(folder, name)).st_size
            except OSError:
                pass
    return total


def measure() -> dict:
    """Install fjdsc into a fresh venv, then its test extra, and measure both."""
    with tempfile.TemporaryDirectory() as tmp:
        venv = Path(tmp) / "venv"
        subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
        python = str(venv / "bin" / "python")
        empty = tree_bytes(venv)
        pip = [python, "-m", "pip", "install", "-q", "--disable-pip-version-check"]
        subprocess.run(pip + [str(ROOT)], check=True)
        plain = tree_bytes(venv)
        subprocess.run(pip + [f"{ROOT}[test]"], check=True)
        with_test = tree_bytes(venv)
        sizes = json.loads(subprocess.run([python, "-c", _SIZES], check=True, capture_output=True, text=True).stdout)
    return {"date": time.strftime("%Y-%m-%d"), "platform": f"{platform.system()} {platform.machine()}",
            "python": platform.python_version(), "empty_venv_bytes": empty, "install_bytes": plain,
            "install_with_test_bytes": with_test,
            "distributions": dict(sorted(sizes.items(), key=lambda kv: -kv[1]))}


def _mb(n: int) -> str:
    return f"{n / 1e6:,.0f} MB"


def _gb(n: int) -> str:
    return f"{n / 1e9:.1f} GB"


def render_readme(data: dict) -> str:
    """The README's sentence on the installation's size."""
    return (f"An installation takes {_gb(data['install_bytes'])} ({_gb(data['install_with_test_bytes'])} with the "
            f"test extra; measured by `python benchmarks/install_size.py --run` in a fresh virtual environment, "
            f"{data['platform']}, Python {data['python']}, {data['date']}); its largest parts are "
            + ", ".join(list(data["distributions"])[:4]) + " ([docs/install.md](docs/install.md) lists them).")


def render_docs(data: dict) -> str:
    """docs/install.md's table: the largest distributions of an install with the test extra."""
    dists = list(data["distributions"].items())
    shown, rest = dists[:SHOWN], dists[SHOWN:]
    lines = [f"Measured by `python benchmarks/install_size.py --run` ({data['date']}, {data['platform']}, Python "
             f"{data['python']}): the files of a fresh virtual environment after `pip install .` take "
             f"{_mb(data['install_bytes'])}, and {_mb(data['install_with_test_bytes'])} after "
             f"`pip install '.[test]'`. Each distribution's own files, largest first:", "",
             "| distribution | size |", "|---|---|"]
    lines += [f"| {name} | {_mb(size)} |" for name, size in shown]
    lines.append(f"| {len(rest)} others | {_mb(sum(size for _, size in rest))} |")
    return "\n".join(lines)


def main() -> int:
    return block_script(__doc__, "install into a fresh venv and measure first", RESULTS, measure,
                        lambda data: [(*README_MARKERS, render_readme(data), README),
                                      (*DOCS_MARKERS, render_docs(data), INSTALL_MD)])


if __name__ == "__main__":
    sys.exit(main())
