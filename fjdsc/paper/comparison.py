"""Every controller fjdsc has on the paper's baseline experiment (``fjdsc compare``): the evidence of the
paper's comparative claims.

The paper compares its DSC with the NN adaptive backstepping of its ref. [14] without showing it.
fjdsc runs every controller it has on the baseline experiment (same arm, reference, initial state;
``fjdsc.compare.run``). The NN method is fjdsc's ``rbf_nn_backstepping`` at its documented defaults:
written from the method of [14] and of Yoo, Park and Choi (IEEE TNN 2008), not [14]'s own design (in
Chinese, not reproduced), so a verdict speaks for that design.
"""

from __future__ import annotations

import concurrent.futures as cf
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fjdsc.compare.run import CompareRow, compare
from fjdsc.config import load_experiment
from fjdsc.controllers.plugin import controller_types
from fjdsc.paper.runs import RunRecord

#: The paper's method and the NN method it is compared with.
DSC = "adaptive_dsc"
NN = "rbf_nn_backstepping"


def model_based() -> tuple[str, ...]:
    """The controllers given the true model (D, C, G, K, J), role ``model_based`` in their records: shown for
    scale, not competitors under uncertainty."""
    return tuple(name for name, t in controller_types().items() if t.role == "model_based")


@dataclass(frozen=True)
class Comparison:
    """``fjdsc compare`` of one paper experiment.

    Attributes:
        experiment: the experiment compared (``baseline``).
        rows: one per controller, in the order run.
        amplitude: reference amplitude per joint [rad].
        duration: simulated time of each run [s].
        out_dir: the comparison's folder.
    """

    experiment: str
    rows: tuple[CompareRow, ...]
    amplitude: np.ndarray
    duration: float
    out_dir: Path | None = None

    def find(self, kind: str) -> CompareRow | None:
        """The row of controller ``kind``, or None when it was not compared."""
        return next((r for r in self.rows if r.controller == kind), None)


def compare_baseline(record: RunRecord, out_dir: Path, duration: float | None = None, shown_dir: Path | None = None,
                     executor: cf.Executor | None = None) -> Comparison:
    """Every controller on the experiment of ``record`` (the baseline), written to ``out_dir`` by ``fjdsc compare``.

    Args:
        record: the paper run whose config is compared.
        out_dir: the comparison's folder (created).
        duration: the shortened duration [s], or None for the config's.
        shown_dir: where the folder will be once the report's folder is swapped in (default ``out_dir``).
        executor: runs each controller (``compare``'s ``executor``), or None for one after the other here.
    """
    overrides = {"simulation": {"duration": duration}} if duration is not None else None
    exp = load_experiment(record.config_path, overrides)
    outcome = compare(exp, None, out_dir, executor=executor)
    return Comparison(record.name, tuple(outcome.rows), record.amplitude, exp.options.duration, shown_dir or out_dir)
