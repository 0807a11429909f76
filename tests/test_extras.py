"""fjdsc._extras: the core runs without any extra, and a missing extra is named in one line."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from fjdsc._extras import EXTRAS, MissingExtra, require

ROOT = Path(__file__).resolve().parents[1]
#: The top-level modules the extras bring.
OPTIONAL_MODULES = ("matplotlib", "dask", "distributed", "pyarrow", "tqdm", "meshcat", "ruckig", "pink", "daqp")
#: The module a distribution of an extra installs, where the names differ.
MODULE_OF = {"pin-pink": "pink"}


def test_require_names_what_needs_the_module_and_the_extra(monkeypatch):
    """A module absent (None in sys.modules) raises MissingExtra with the pip command of its extra."""
    monkeypatch.setitem(sys.modules, "pyarrow", None)
    with pytest.raises(MissingExtra) as caught:
        require("study", "pyarrow", "fjdsc study's tables")
    assert str(caught.value) == "fjdsc study's tables needs pyarrow: pip install 'fjdsc[study]'"
    assert isinstance(caught.value, ImportError) and caught.value.extra == "study"


def test_require_returns_the_module_when_present():
    """An installed module is imported and returned."""
    import json

    assert require("plots", "json", "a test") is json


def test_require_refuses_an_unknown_extra():
    """An extra that pyproject.toml does not declare is a programming error, not a user's."""
    with pytest.raises(ValueError, match="no extra 'plot'"):
        require("plot", "json", "a test")


def test_the_command_line_says_a_missing_extra_in_one_line(monkeypatch, capsys, tmp_path):
    """`fjdsc run` without matplotlib prints one line naming the extra and exits 2, without a traceback."""
    from fjdsc.cli.main import main

    monkeypatch.setitem(sys.modules, "matplotlib", None)
    monkeypatch.delitem(sys.modules, "fjdsc.runs.plots", raising=False)  # imported afresh, without matplotlib
    assert main(["run", "paper/baseline", "--duration", "0.02", "--out", str(tmp_path / "run"), "-q"]) == 2
    err = capsys.readouterr().err
    assert err == ("fjdsc: error: the figures of a run (--no-plots skips them) needs matplotlib: "
                   "pip install 'fjdsc[plots]'\n")


def test_the_core_runs_without_any_extra(tmp_path):
    """With every optional module absent, `import fjdsc`, a run without plots and `Controller.step` work."""
    script = f"""
import sys
for name in {OPTIONAL_MODULES!r}:
    sys.modules[name] = None
import numpy as np
import fjdsc
from fjdsc.cli.main import main

assert main(["run", "paper/baseline", "--duration", "0.02", "--no-plots",
             "--out", {str(tmp_path / "run")!r}, "-q"]) == 0
assert main(["params", "two_link_fj"]) == 0
arm = fjdsc.load_robot(fjdsc.RobotSpec(name="two_link_fj", gravity=(0.0, -9.8, 0.0)))
base = fjdsc.compute_base_parameters(arm)
gains = fjdsc.build_gains(dict(Lambda1=60.0, Lambda2=60.0, Lambda3=150.0, Lambda4=5.0, tau1=1e-3, tau2=1e-3,
                               Gamma1=5e-5, Gamma2=5e-5, Gamma3=5e-5, Gamma4=5e-5,
                               eta1=5e-4, eta2=5e-4, eta3=5e-4, eta4=5e-4), n=arm.n, p=base.count)
controller = fjdsc.AdaptiveDSC(arm, base, gains, fjdsc.ThetaHat(np.zeros(base.count), *(np.zeros(2),) * 3))
reference = fjdsc.SinusoidReference(amplitude=np.ones(2), frequency=np.ones(2), phase=np.zeros(2),
                                    offset=np.zeros(2))
u = controller.step(0.0, *(np.zeros(2),) * 4, reference=reference.sample(0.0))
assert np.all(np.isfinite(u))
"""
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr[-3000:]


def test_every_extra_s_modules_are_the_optional_ones():
    """The extras' distributions bring exactly the optional modules this test blocks."""
    names = {MODULE_OF.get(d.split("[")[0], d.split("[")[0]) for dists in EXTRAS.values() for d in dists}
    assert names | {"distributed"} == set(OPTIONAL_MODULES)
