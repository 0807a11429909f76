"""One run of a study inside a worker process (a local process or a Dask worker): config in, table row out.

``execute`` never raises for a run's own failure: a config the schema refuses, an arm
that does not load, an exception in the simulation are its ``error`` row, with the
message; a run that leaves its bounds is its ``diverged`` row. Warnings of the run
(suggested-gain notes, a reference outside the joint limits) go into its ``warnings``
column instead of the terminal.
"""

from __future__ import annotations

import copy
import time
import traceback
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fjdsc.study.table import flatten, metric_values

#: Longest message kept in a row.
MAX_MESSAGE = 500


@dataclass(frozen=True)
class Task:
    """What a worker needs for one run (picklable, no file reads needed but the URDF).

    Attributes:
        index, seed, run_id, command: the planned run's (``plan.PlannedRun``).
        values: the varied keys and values.
        data: the resolved config.
        source: the base config file (for messages).
        origins: where varied keys came from (for messages).
        keep_dir: write the run folder here (``--keep-runs``), or None.
    """

    index: int
    seed: int
    run_id: str
    command: str
    values: dict[str, Any]
    data: dict
    source: str
    origins: dict[str, str]
    keep_dir: str | None = None


def ignore_interrupts() -> None:
    """A local worker process's initializer: Ctrl-C is the parent's to handle (it cancels what has not started
    and waits for the runs under way), so a worker never dies half-way through a run."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def dask_setup(worker) -> None:
    """A Dask worker's preload (``LocalCluster(preload=["fjdsc.study.worker"])``): Ctrl-C is the parent's too,
    so that a terminal's Ctrl-C reaches the study (it closes the cluster) and no worker prints a traceback."""
    ignore_interrupts()


def base_row(task: Task) -> dict[str, Any]:
    """The columns every row has, before the run's own: index, run id, seed, varied values, rerun command."""
    return {"index": task.index, "run_id": task.run_id, "seed": task.seed, **flatten(task.values),
            "command": task.command}


def error_row(task: Task, error: BaseException, cost_s: float = float("nan")) -> dict[str, Any]:
    """The row of a run that raised: status ``error`` and the exception's one-line message."""
    from fjdsc.errors import FjdscError

    text = " ".join(str(error).split()) or "(no message)"
    message = text if isinstance(error, FjdscError) else f"{type(error).__name__}: {text}"
    return {**base_row(task), "status": "error", "message": message[:MAX_MESSAGE], "warnings": "", "cost_s": cost_s}


def execute(task: Task) -> dict[str, Any]:
    """Run one planned run and return its table row (never raises for the run's own failure)."""
    from fjdsc.config import parse_experiment
    from fjdsc.experiment.build import build, run

    start = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            exp = parse_experiment(copy.deepcopy(task.data), source=Path(task.source), origins=task.origins)
            setup = build(exp)
            result, metrics = run(setup, diagnostics=task.keep_dir is not None)
            if task.keep_dir is not None:
                _keep(task.keep_dir, task, setup, result, metrics)
        except Exception as e:  # noqa: BLE001 - a run's failure is its row, the study goes on
            row = error_row(task, e, time.perf_counter() - start)
            if not hasattr(e, "key"):  # not a config error: where it happened helps the report
                row["message"] = (row["message"] + " at " + _where(e))[:MAX_MESSAGE]
            return row
    noted = sorted({" ".join(str(w.message).split()) for w in caught if not issubclass(w.category, RuntimeWarning)})
    return {**base_row(task), "status": "diverged" if result.diverged else "ok",
            "message": (result.message if result.diverged else "")[:MAX_MESSAGE],
            "warnings": "; ".join(noted)[:MAX_MESSAGE], **metric_values(metrics),
            "cost_s": time.perf_counter() - start}


def _keep(keep_dir: str, task: Task, setup, result, metrics) -> None:
    """The run's folder under ``keep_dir`` (``--keep-runs``), named after its index and id, without plots."""
    from fjdsc.runs.files import write_run

    write_run(Path(keep_dir) / f"{task.index:06d}-{task.run_id}", setup, result, metrics, plots=False)


def _where(error: BaseException) -> str:
    """``file.py:123`` of the innermost frame of an exception."""
    frames = traceback.extract_tb(error.__traceback__)
    return f"{Path(frames[-1].filename).name}:{frames[-1].lineno}" if frames else "?"
