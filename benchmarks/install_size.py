"""What an installation of fjdsc takes on disk, measured in a fresh virtual environment.

    python benchmarks/install_size.py   # pip install . (then .[test]) into a new venv, measure and save

The saved figures are ``benchmarks/results/install_size.json``: the whole environment's size after
``pip install .`` and after ``pip install '.[test]'`` (the bytes of every file under the venv, as ``du -sb``
counts them), and each installed distribution's own files, largest first; ``python tools/docs.py --write``
renders them into the README and docs/install.md.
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

from saved_data import save

ROOT = Path(__file__).resolve().parent.parent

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


def main() -> int:
    save(measure(), "install_size.json", ensure_ascii=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
