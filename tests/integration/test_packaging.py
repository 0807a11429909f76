"""Packaging: the bundled URDFs and configs ship inside the wheel; the extras are what fjdsc._extras names."""

from __future__ import annotations

import re
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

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


def _pyproject() -> dict:
    tomllib = pytest.importorskip("tomllib")  # Python 3.11+
    return tomllib.loads((ROOT / "pyproject.toml").read_text())


def _names(requirements: list[str]) -> set[str]:
    """The distribution names of requirement strings, without extras or versions."""
    return {re.split(r"[\[<>=!~ ]", r, maxsplit=1)[0] for r in requirements}


def test_extras_are_the_ones_fjdsc_names():
    """pyproject's plots, study and viewer extras are fjdsc._extras.EXTRAS; all pulls the three; test pulls all."""
    from fjdsc._extras import EXTRAS

    project = _pyproject()["project"]
    extras = project["optional-dependencies"]
    for extra, dists in EXTRAS.items():
        assert {re.split(r"[<>=!~ ]", d, maxsplit=1)[0] for d in extras[extra]} == set(dists), extra
    assert extras["all"] == [f"fjdsc[{','.join(sorted(EXTRAS))}]"]
    assert "fjdsc[all]" in extras["test"] and {"ruff", "mypy", "pytest"} <= _names(extras["test"])
    optional = {d.split("[")[0] for dists in EXTRAS.values() for d in dists}
    assert not optional & _names(project["dependencies"]), "an optional dependency in the core"


def test_sdist_holds_the_docs_tool():
    """The source distribution includes tools/ (the docs generator) beside benchmarks/."""
    include = _pyproject()["tool"]["hatch"]["build"]["targets"]["sdist"]["include"]
    assert {"tools", "benchmarks", "docs"} <= set(include)
