"""Every bundled config and three shortened studies give the figures saved in ``tests/data/results_held.json``.

The file was written by ``python -m tests.results_held --save`` before the package was moved into
its packages per concept; the same command with ``--compare`` checks a change bit for bit on one
machine. Here the figures are held at the integrator's accuracy (``tests/accuracy.py``: 10 x the
run's rtol), so that the test passes on any machine. Left out: the solver's counters (the step
sequence moves with the CPU) and the figures of a run that diverged (a loop that blows up
amplifies round-off without bound); its status is still compared.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tests.accuracy import ACCURACY_FACTOR
from tests.results_held import STUDIES, differences, run_all

SAVED = Path(__file__).resolve().parent / "data" / "results_held.json"
#: the config each bundled study is built on (its rows carry that config's rtol)
STUDY_BASES = {"paper_monte_carlo": "paper/baseline.yaml", "computing_times": "paper/baseline.yaml",
               "sample_rate": "sampled/paper_arm_1khz.yaml"}
SOLVER_COUNTERS = frozenset({"solver", "solver.nfev", "solver.njev", "solver.nlu", "solver.steps"})
DIVERGED_FIGURES = "figures of a diverged run"


@pytest.fixture(scope="module")
def figures() -> tuple[dict, dict]:
    return json.loads(SAVED.read_text()), json.loads(json.dumps(run_all(), sort_keys=True))


def _diverged(entry: dict) -> bool:
    return entry.get("diverged") in (True, "true")


def _held(saved: dict, fresh: dict, rtol: float, where: str) -> list[str]:
    if _diverged(saved) or _diverged(fresh):
        keep = {"diverged", "status", "controller.type", "simulation.sample_rate", "index", "experiment"}
        saved, fresh = ({k: v for k, v in e.items() if k in keep} for e in (saved, fresh))
    return differences(saved, fresh, rtol, where, SOLVER_COUNTERS)


def test_every_config_gives_its_saved_figures(figures):
    """Each experiment file of configs/ reruns to its saved metrics at 10 x its rtol."""
    saved, fresh = figures
    configs = sorted(k for k in saved if not k.startswith("study:"))
    assert len(configs) >= 30 and set(configs) == {k for k in fresh if not k.startswith("study:")}
    found = []
    for key in configs:
        found += _held(saved[key], fresh[key], ACCURACY_FACTOR * saved[key]["rtol"], key)
    assert not found, "\n".join(found)


@pytest.mark.parametrize("study", sorted(STUDIES))
def test_every_study_gives_its_saved_rows(figures, study):
    """Each bundled study, shortened, reruns to its saved rows at 10 x its base config's rtol."""
    saved, fresh = (f[f"study:{study}"] for f in figures)
    assert saved and len(saved) == len(fresh)
    rtol = ACCURACY_FACTOR * figures[0][STUDY_BASES[study]]["rtol"]
    found = [d for i, (a, b) in enumerate(zip(saved, fresh)) for d in _held(a, b, rtol, f"{study}[{i}]")]
    assert not found, "\n".join(found)


def test_the_comparison_sees_a_change():
    """A figure off by more than the accuracy, a missing key and a changed status are each reported."""
    saved = {"rms_error": [0.01, 0.02], "status": "ok", "rtol": 1e-6}
    assert differences(saved, {**saved, "rms_error": [0.01, 0.0201]}, 1e-5)
    assert differences(saved, {k: v for k, v in saved.items() if k != "status"}, 1e-5)
    assert differences(saved, {**saved, "status": "diverged"}, 1e-5)
    assert not differences(saved, {**saved, "rms_error": [0.01, 0.02 * (1 + 1e-6)]}, 1e-5)
