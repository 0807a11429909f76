"""Running a study: local worker processes or a Dask cluster, through one futures code path.

``open_executor`` gives a ``concurrent.futures.Executor``: a process pool (``spawn``,
one process per core by default), or a Dask ``Client``'s executor, on a cluster at
``tcp://HOST:PORT`` or on a ``LocalCluster`` started here (``local:N``, bound to
127.0.0.1). ``run_study`` submits every pending run to it and takes the rows as the
futures complete (``concurrent.futures.as_completed``): the same code for both, so a
study gives the same table locally and on Dask. Each row goes to ``rows.jsonl`` at once;
the tables are rewritten every ``TABLE_EVERY`` seconds and at the end.

The output folder holds a marker (``.fjdsc-study``). A folder holding a study is
continued only with ``resume`` (rows whose run id is in the log and whose status is
``ok`` or ``diverged`` are kept, ``error`` rows run again), and a folder holding
anything else is refused.
"""

from __future__ import annotations

import concurrent.futures as cf
import fcntl
import json
import multiprocessing
import os
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager, suppress
from dataclasses import dataclass
from pathlib import Path

from ..errors import ConfigError, RunFolderError
from ..run_paths import check_folder, shown
from .plan import check_first_run, origins_of, plan_runs
from .spec import StudySpec
from .table import RowLog, write_tables
from .worker import Task, error_row, execute, ignore_interrupts

#: Seconds between rewrites of table.parquet and table.csv while a study runs.
TABLE_EVERY = 5.0
#: The marker of a study folder.
MARKER = ".fjdsc-study"
#: Files a study folder may hold besides its marker.
STUDY_FILES = ("rows.jsonl", "table.parquet", "table.csv", "study.md", "figures", "runs")


@dataclass
class StudyOutcome:
    """What ``run_study`` did.

    Attributes:
        folder: the output folder.
        rows: every row of the table, sorted by index.
        ran: runs done by this call; skipped: finished runs found in the folder (``resume``).
        wall_s: wall time of this call's runs [s].
        executor: how the runs ran ("2 local processes", "Dask at tcp://...").
    """

    folder: Path
    rows: list[dict]
    ran: int
    skipped: int
    wall_s: float
    executor: str


def parse_scheduler(text: str) -> tuple[str, int | None]:
    """``local:N`` as ("local", N); ``tcp://host:port`` (or another Dask address) as (address, None).

    Raises:
        ConfigError: ``local:`` without a positive count, or an address without ``://``.
    """
    if text.startswith("local:"):
        count = text.partition(":")[2]
        if not count.isdigit() or int(count) < 1:
            raise ConfigError(f"expected local:N with N >= 1 workers, got {text!r}", key="--scheduler")
        return "local", int(count)
    if "://" not in text:
        raise ConfigError(f"expected a Dask scheduler address such as tcp://127.0.0.1:8786, or local:N, got {text!r}",
                          key="--scheduler")
    return text, None


@contextmanager
def open_executor(workers: int | None = None, scheduler: str | None = None) -> Iterator[tuple[cf.Executor, str]]:
    """An executor for the runs and how to name it: local processes, or Dask (``scheduler``).

    Args:
        workers: local processes (default: every core); ignored with ``scheduler``.
        scheduler: ``tcp://HOST:PORT`` of a running Dask scheduler, or ``local:N`` for a LocalCluster of N
            single-threaded worker processes.

    Raises:
        ConfigError: a bad scheduler, or one that cannot be reached.
    """
    if scheduler is None:
        count = workers or os.cpu_count() or 1
        with cf.ProcessPoolExecutor(max_workers=count, mp_context=multiprocessing.get_context("spawn"),
                                    initializer=ignore_interrupts) as pool:
            yield pool, f"{count} local process{'es' if count > 1 else ''}"
        return
    address, count = parse_scheduler(scheduler)
    try:
        from distributed import Client, LocalCluster
    except ImportError as e:
        raise ConfigError("--scheduler needs dask.distributed: pip install 'dask[distributed]'") from e
    cluster = None
    try:
        if count is not None:
            cluster = LocalCluster(n_workers=count, threads_per_worker=1, processes=True, host="127.0.0.1",
                                   dashboard_address=None)
            client, name = Client(cluster), f"a Dask LocalCluster of {count} worker{'s' if count > 1 else ''}"
        else:
            client, name = Client(address, timeout=10), f"the Dask cluster at {address}"
    except (OSError, TimeoutError) as e:
        if cluster is not None:
            cluster.close()
        raise ConfigError(f"cannot reach the Dask scheduler at {address}: {e}", key="--scheduler") from e
    try:
        yield client.get_executor(pure=False), name
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


@contextmanager
def folder_lock(folder: Path) -> Iterator[None]:
    """Hold ``.<name>.lock`` beside the study folder while the study runs: a second study into it is refused.

    Raises:
        RunFolderError: another fjdsc study holds the lock.
    """
    folder.parent.mkdir(parents=True, exist_ok=True)
    path = folder.parent / f".{folder.name}.lock"
    fd = os.open(path, os.O_CREAT | os.O_RDWR, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise RunFolderError(f"output folder {shown(folder)} is being written by another fjdsc study; wait for it "
                                 "or choose another --out", path=str(folder)) from None
        yield
    finally:
        os.close(fd)
        with suppress(OSError):
            path.unlink()


def prepare_folder(folder: Path, spec: StudySpec, resume: bool) -> None:
    """Check the output folder and mark it as this study's (call it holding ``folder_lock``).

    Raises:
        RunFolderError: the folder holds another study, a study without ``resume``, or files fjdsc did not write.
    """
    check_folder(folder)
    marker = folder / MARKER
    if folder.is_dir() and any(folder.iterdir()):
        if not marker.is_file():
            raise RunFolderError(f"output folder {shown(folder)} holds files that are not a study's; "
                                 "choose another --out", path=str(folder))
        held = json.loads(marker.read_text(encoding="utf-8") or "{}").get("study")
        if held != spec.name:
            raise RunFolderError(f"output folder {shown(folder)} holds the study '{held}', not '{spec.name}'; "
                                 "choose another --out", path=str(folder))
        if not resume and (folder / "rows.jsonl").is_file():
            raise RunFolderError(f"output folder {shown(folder)} holds this study already; add --resume to finish "
                                 "it, or choose another --out", path=str(folder))
        foreign = sorted(p.name for p in folder.iterdir() if p.name not in (MARKER, *STUDY_FILES))
        if foreign:
            raise RunFolderError(f"output folder {shown(folder)} holds files a study did not write: "
                                 f"{', '.join(foreign[:5])}", path=str(folder))
    folder.mkdir(parents=True, exist_ok=True)
    marker.write_text(json.dumps({"study": spec.name, "source": str(spec.source)}) + "\n", encoding="utf-8")


def run_study(spec: StudySpec, folder: Path, workers: int | None = None, scheduler: str | None = None,
              resume: bool = False, keep_runs: bool = False) -> StudyOutcome:
    """Run every run of a study not finished yet in ``folder`` and write its table.

    Raises:
        ConfigError: a bad study (before any run), or a scheduler that cannot be reached.
        RunFolderError: see ``prepare_folder``.
    """
    folder = Path(folder)
    if scheduler is not None:
        parse_scheduler(scheduler)
    runs = plan_runs(spec)
    check_first_run(spec, runs)
    check_folder(folder)
    with folder_lock(folder):
        return _run_locked(spec, folder, runs, workers, scheduler, resume, keep_runs)


def _run_locked(spec: StudySpec, folder: Path, runs: list, workers: int | None, scheduler: str | None,
                resume: bool, keep_runs: bool) -> StudyOutcome:
    prepare_folder(folder, spec, resume)
    log = RowLog(folder / "rows.jsonl")
    planned = {run.run_id for run in runs}
    kept = {r["run_id"]: r for r in log.read() if r.get("run_id") in planned and r.get("status") in ("ok", "diverged")}
    keep_dir = str((folder / "runs").resolve()) if keep_runs else None
    tasks = [Task(run.index, run.seed, run.run_id, run.command, run.values, run.data, str(spec.base),
                  origins_of(spec, run), keep_dir) for run in runs if run.run_id not in kept]
    rows = dict(kept)
    start = time.perf_counter()
    with open_executor(workers, scheduler) as (executor, name), _progress(len(runs), len(kept)) as bar:
        futures = {executor.submit(execute, task): task for task in tasks}
        last_table = time.perf_counter()
        try:
            for future in cf.as_completed(futures):
                task = futures[future]
                try:
                    row = future.result()
                except Exception as e:  # noqa: BLE001 - a worker that died or could not unpickle: the run's row
                    row = error_row(task, e)
                log.append(row)
                rows[row["run_id"]] = row
                bar.done(row["status"])
                if time.perf_counter() - last_table > TABLE_EVERY:
                    write_tables(list(rows.values()), folder)
                    last_table = time.perf_counter()
        finally:
            for future in futures:
                future.cancel()
            if rows:
                write_tables(list(rows.values()), folder)
    wall = time.perf_counter() - start
    ordered = sorted(rows.values(), key=lambda r: r["index"])
    return StudyOutcome(folder, ordered, len(tasks), len(kept), wall, name)


class _Bar:
    """Runs done / total, failures, rate and ETA: tqdm on stderr, only on a terminal."""

    def __init__(self, total: int, initial: int) -> None:
        self.failures = 0
        self._tqdm = None
        if sys.stderr.isatty():
            from tqdm import tqdm

            self._tqdm = tqdm(total=total, initial=initial, unit="run", file=sys.stderr, dynamic_ncols=True)

    def done(self, status: str) -> None:
        if status != "ok":
            self.failures += 1
        if self._tqdm is not None:
            self._tqdm.set_postfix_str(f"{self.failures} not ok", refresh=False)
            self._tqdm.update(1)

    def close(self) -> None:
        if self._tqdm is not None:
            self._tqdm.close()


@contextmanager
def _progress(total: int, initial: int) -> Iterator[_Bar]:
    bar = _Bar(total, initial)
    try:
        yield bar
    finally:
        bar.close()
