"""docs/real_loop.md tells the truth: cheap rows of its tables recomputed from configs/real_loop/ agree."""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import pytest

from fjdsc._resources import configs_dir
from fjdsc.analysis.min_rate import RateStudy
from fjdsc.analysis.torque import torque_row
from fjdsc.config import load_experiment
from fjdsc.experiment.build import build
from tests.accuracy import accuracy, agrees

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "real_loop.md"
DATA = json.loads((ROOT / "benchmarks" / "results" / "real_loop.json").read_text())
CONFIGS = configs_dir() / "real_loop"
PAPER = CONFIGS / "paper_gains.yaml"


def _rows(name: str) -> list[list[str]]:
    block = DOC.read_text().split(f"<!-- table:{name} -->")[1].split("<!-- end -->")[0]
    rows = [[c.strip() for c in line.strip().strip("|").split("|")] for line in block.strip().splitlines()]
    return rows[2:]  # after the header and its rule


def _rel(config) -> float:
    """The relative accuracy [-] a printed figure of a run of ``config`` carries (saved in another process)."""
    return accuracy(load_experiment(config).options)


def test_torque_row_of_the_paper_arm_at_4khz():
    """The paper arm's row at 4 kHz without a ramp: peak |u| per joint as a fresh run gives it."""
    (row,) = [r for r in _rows("torques") if r[0] == "paper_arm_4khz.yaml" and r[1] == "0"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fresh = torque_row(CONFIGS / "paper_arm_4khz.yaml", 0.0)
    printed = [p.strip() for p in row[2].split(",")]
    rel = _rel(CONFIGS / "paper_arm_4khz.yaml")
    assert len(printed) == 2 and all(agrees(p, v, rel) for p, v in zip(printed, fresh.peak))
    assert row[5].startswith("yes" if fresh.within else "no")


def test_what_it_takes_row_of_a_half_second_ramp():
    """The paper's gains with a 0.5 s start ramp: the printed peak torques are a fresh run's."""
    (row,) = [r for r in _rows("what_it_takes") if r[0] == "0.5"]
    fresh = torque_row(PAPER, 0.5)
    assert all(agrees(p.strip(), v, _rel(PAPER)) for p, v in zip(row[1].split(","), fresh.peak))


def test_paper_gains_rate_boundary():
    """The paper's gains are unstable at the printed unstable rate and stable at the printed 'stable from' rate."""
    (row,) = [r for r in _rows("rates") if r[1] == "paper" and r[2] == "0"]
    (data,) = [r for r in DATA["rates"] if r["gains"] == "paper" and r["ramp"] == 0.0]
    assert agrees(row[4], data["failing"]) and agrees(row[5], data["safe_rate"])  # the table and its data
    study = RateStudy(build(load_experiment(PAPER)))
    assert not study.trial(data["failing"]).stable
    assert study.trial(data["safe_rate"]).stable


@pytest.mark.parametrize("marker", ["rates", "torques", "what_it_takes"])
def test_tables_are_the_data(marker):
    """Each table has one row per entry of the data it was rendered from."""
    key = {"rates": "rates", "torques": "torques", "what_it_takes": "what_it_takes"}[marker]
    assert len(_rows(marker)) == len(DATA[key]) > 0


def test_reference_engine_agrees_about_the_boundary():
    """Controller.step in Python (the scipy engine) gives the compiled engine's verdict at both printed rates.

    The paper's gains diverge in the first 0.08 s when they do, so 0.2 s runs decide.
    """
    import dataclasses

    from fjdsc.simulation import simulate

    (data,) = [r for r in DATA["rates"] if r["gains"] == "paper" and r["ramp"] == 0.0]
    s = build(load_experiment(PAPER))
    verdicts = {}
    for rate in (data["failing"], data["safe_rate"]):
        for engine in ("scipy", "cvodes"):
            options = dataclasses.replace(s.experiment.options, engine=engine, sample_rate=rate, duration=0.2)
            verdicts[rate, engine] = simulate(s.plant, s.controller, s.reference, s.x0, options).diverged
    assert verdicts[data["failing"], "scipy"] and verdicts[data["failing"], "cvodes"]
    assert not verdicts[data["safe_rate"], "scipy"] and not verdicts[data["safe_rate"], "cvodes"]


def test_effects_row_of_the_paper_arm_at_1khz_with_one_sample_of_delay():
    """The loop-effects row 'paper arm 1 kHz, delay 1 sample': steady error and peak |u| as a fresh run gives them."""
    import sys

    from fjdsc.analysis.typical_effects import typical_effects

    sys.path.insert(0, str(ROOT / "benchmarks"))
    from real_loop import effect_row

    (row,) = [r for r in _rows("effects") if r[0] == "paper_arm_1khz.yaml" and r[1] == "delay 1 sample"]
    config = CONFIGS / "paper_arm_1khz.yaml"
    fresh = effect_row(config, row[1], typical_effects(config)[row[1]])
    rel = _rel(config)
    assert not fresh["diverged"] and agrees(row[2], fresh["steady_error"], rel)
    printed = [p.strip() for p in row[3].split(",")]
    assert len(printed) == 2 and all(agrees(p, v, rel) for p, v in zip(printed, fresh["peak"]))


def test_effects_table_is_the_data():
    """The effects table has one row per run of the data, every config with its ideal row and its 'all' row."""
    assert len(_rows("effects")) == len(DATA["effects"]) > 0
    for config in {r["config"] for r in DATA["effects"]}:
        names = [r["effect"] for r in DATA["effects"] if r["config"] == config]
        assert names[0] == "ideal" and "all" in names
