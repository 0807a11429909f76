"""Packaging: the bundled URDFs and configs ship inside the wheel."""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_wheel_contains_bundled_files(tmp_path):
    """A built wheel holds the paper's URDF and every paper config under fjdsc/bundled/."""
    proc = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp_path), str(ROOT)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    (wheel,) = tmp_path.glob("fjdsc-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    assert "fjdsc/bundled/urdf/two_link_fj.urdf" in names
    for config in (ROOT / "configs").rglob("*.yaml"):
        assert f"fjdsc/bundled/configs/{config.relative_to(ROOT / 'configs').as_posix()}" in names
    assert "fjdsc/cli/main.py" in names
