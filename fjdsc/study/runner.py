"""Running a study: local worker processes or a Dask cluster, through one futures code path.

``open_executor`` gives a ``concurrent.futures.Executor``: a process pool (``spawn``,
one process per core by default), or a Dask ``Client``'s executor, on a cluster at
``tcp://HOST:PORT`` (probed first, every wait bounded) or on a ``LocalCluster`` started
here (``local:N``, bound to 127.0.0.1, its scratch space removed with it). ``run_study``
takes runs from the lazy plan as workers free up (a bounded number in flight, so a study
of 10^6 runs starts at once) and writes each row to ``rows.jsonl`` as its run finishes: the
same code for both, so a study gives the same table locally and on Dask. The tables are
rewritten every ``TABLE_EVERY`` seconds and at the end.

The output folder is made only once the executor is open, and is one study's at a time
(``lock``) and one plan's (``folder``): a folder holding a study is continued only with
``resume`` and under the same plan (its ``ok`` and ``diverged`` rows kept, ``error`` rows
run again); a folder holding anything else, or a link, is refused.
"""

from __future__ import annotations

import concurrent.futures as cf
import itertools
import multiprocessing
import os
import shutil
import sys
import time
from collections.abc import Iterator
from contextlib import ExitStack, contextmanager, suppress
from dataclasses import dataclass
from pathlib import Path

from fjdsc._extras import require
from fjdsc.errors import ConfigError
from fjdsc.study.folder import MARKER, STUDY_FILES, check_contents, prepare_folder
from fjdsc.study.lock import StudyLock
from fjdsc.study.plan import Plan, check_first_run, origins_of, plan_runs
from fjdsc.study.spec import StudySpec
from fjdsc.study.table import RowLog, write_tables
from fjdsc.study.worker import Task, error_row, execute, ignore_interrupts

#: Seconds between rewrites of table.parquet and table.csv while a study runs.
TABLE_EVERY = 5.0
__all__ = ["MARKER", "STUDY_FILES", "StudyOutcome", "open_executor", "parse_scheduler", "probe_scheduler",
           "run_study"]


@dataclass
class StudyOutcome:
    """What ``run_study`` did.

    Attributes:
        folder: the output folder.
        rows: every row of the table, sorted by index.
        ran: runs done by this call; skipped: finished runs found in the folder (``resume``).
        wall_s: wall time of this call's runs [s].
        executor: how the runs ran ("2 local processes", "Dask at tcp://...").
        summary: ``study.md``, when ``run_study`` wrote it.
    """

    folder: Path
    rows: list[dict]
    ran: int
    skipped: int
    wall_s: float
    executor: str
    summary: Path | None = None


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


#: Seconds to wait for a Dask scheduler to answer (connect, then its first message) before giving up.
CONNECT_TIMEOUT = 10.0
#: Largest first message a Dask scheduler sends (its handshake is under 100 bytes) [bytes].
MAX_HANDSHAKE = 1 << 16


def probe_scheduler(address: str, timeout: float = CONNECT_TIMEOUT) -> None:
    """Check that a Dask scheduler answers at ``tcp://HOST:PORT`` before Dask is given the address.

    Dask waits without end for a server that accepts and says nothing, and reads anything else's bytes as
    a message length (a request for exabytes). A plain socket with a timeout reads the scheduler's first
    message: an 8-byte length, then frames naming its ``pickle-protocol``. Other schemes (``tls://``,
    ``ucx://``) are left to Dask's own connect timeout.

    Raises:
        ConfigError: naming the address: nothing listens, no answer within ``timeout``, or not a Dask scheduler.
    """
    import socket
    import struct
    from urllib.parse import urlsplit

    scheme, _, rest = address.partition("://")
    if scheme != "tcp":
        return
    try:
        parts = urlsplit(f"tcp://{rest}")
        host, port = parts.hostname, parts.port
    except ValueError as e:
        raise ConfigError(f"expected tcp://HOST:PORT, got {address!r}: {e}", key="--scheduler") from None
    if not host or port is None:
        raise ConfigError(f"expected tcp://HOST:PORT, got {address!r}", key="--scheduler")

    def refuse(why: str) -> ConfigError:
        return ConfigError(f"cannot reach the Dask scheduler at {address}: {why}", key="--scheduler")

    def read(sock: socket.socket, size: int) -> bytes:
        data = b""
        while len(data) < size:
            chunk = sock.recv(size - len(data))
            if not chunk:
                raise refuse("it closed the connection without a Dask handshake (not a Dask scheduler?)")
            data += chunk
        return data

    try:
        with socket.create_connection((host, port), timeout=timeout) as sock:
            (length,) = struct.unpack("<Q", read(sock, 8))
            if not 0 < length <= MAX_HANDSHAKE:
                raise refuse(f"it sent {length} as a message length, not a Dask handshake (not a Dask scheduler)")
            if b"pickle-protocol" not in read(sock, length):
                raise refuse("its first message is not a Dask handshake (not a Dask scheduler)")
    except TimeoutError:
        raise refuse(f"no answer within {timeout:g} s") from None
    except OSError as e:
        raise refuse(e.strerror or str(e)) from None


@contextmanager
def _dask_local_cluster(count: int) -> Iterator:
    """A LocalCluster of ``count`` single-threaded worker processes on 127.0.0.1, leaving nothing behind.

    Its scratch space is a temporary folder removed with the cluster (not ``dask-scratch-space`` in TMPDIR);
    the scheduler's HTTP server (no dashboard) listens on 127.0.0.1 on a free port, not on 8787; the
    workers ignore Ctrl-C (the parent handles it) and the cluster's logs are kept off the terminal.
    """
    import logging
    import tempfile

    dask = require("study", "dask", "a Dask LocalCluster")
    LocalCluster = require("study", "distributed", "a Dask LocalCluster").LocalCluster

    with tempfile.TemporaryDirectory(prefix="fjdsc-dask-") as scratch, \
            dask.config.set({"temporary-directory": scratch, "distributed.admin.system-monitor.gil.enabled": False}):
        try:
            cluster = LocalCluster(n_workers=count, threads_per_worker=1, processes=True, host="127.0.0.1",
                                   dashboard_address=None, scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},
                                   worker_dashboard_address=None, local_directory=scratch,
                                   preload=["fjdsc.study.worker"], silence_logs=logging.CRITICAL)
        except Exception as e:  # noqa: BLE001 - whatever stopped Dask, in one line
            raise ConfigError(f"cannot start a Dask LocalCluster of {count} workers: {type(e).__name__}: {e}",
                              key="--scheduler") from e
        try:
            yield cluster
        finally:
            _close_quietly(cluster)


def _close_quietly(closable) -> None:
    """Close a Dask client or cluster, even when an interrupt arrives meanwhile (its logs silenced)."""
    import logging

    quiet = [logging.getLogger(name) for name in ("distributed", "tornado", "asyncio")]
    levels = [log.level for log in quiet]
    for log in quiet:
        log.setLevel(logging.CRITICAL + 1)
    try:
        for _ in range(3):  # a second Ctrl-C must not leave the workers running
            try:
                closable.close()
                return
            except KeyboardInterrupt:
                continue
            except Exception:  # noqa: BLE001 - a cluster already gone is closed
                return
    finally:
        for log, level in zip(quiet, levels):
            log.setLevel(level)


@contextmanager
def open_executor(workers: int | None = None, scheduler: str | None = None) -> Iterator[tuple[cf.Executor, str]]:
    """An executor for the runs and how to name it: local processes, or Dask (``scheduler``).

    Nothing is written: a study opens its executor before it makes its folder, so an unreachable
    scheduler leaves nothing behind.

    Args:
        workers: local processes (default: every core); ignored with ``scheduler``.
        scheduler: ``tcp://HOST:PORT`` of a running Dask scheduler, or ``local:N`` for a LocalCluster of N
            single-threaded worker processes.

    Raises:
        ConfigError: a bad scheduler, or one that cannot be reached (within ``CONNECT_TIMEOUT``).
    """
    if scheduler is None:
        processes = workers or os.cpu_count() or 1
        with cf.ProcessPoolExecutor(max_workers=processes, mp_context=multiprocessing.get_context("spawn"),
                                    initializer=ignore_interrupts) as pool:
            yield pool, f"{processes} local process{'es' if processes > 1 else ''}"
        return
    address, count = parse_scheduler(scheduler)
    Client = require("study", "distributed", "--scheduler").Client
    with ExitStack() as stack:
        if count is not None:
            cluster = stack.enter_context(_dask_local_cluster(count))
            client, name = Client(cluster), f"a Dask LocalCluster of {count} worker{'s' if count > 1 else ''}"
        else:
            probe_scheduler(address)
            try:
                client = Client(address, timeout=CONNECT_TIMEOUT)
            except Exception as e:  # noqa: BLE001 - whatever Dask raises, the user gets the address and why
                raise ConfigError(f"cannot reach the Dask scheduler at {address}: {type(e).__name__}: {e}",
                                  key="--scheduler") from e
            name = f"the Dask cluster at {address}"
        stack.callback(_close_quietly, client)
        yield client.get_executor(pure=False), name


def in_flight_limit(executor: cf.Executor) -> int:
    """How many runs to keep submitted at once: enough to keep every worker busy, never the whole plan."""
    client = getattr(executor, "_client", None)  # a Dask ClientExecutor: its cluster's threads, at least 64 runs
    if client is not None:
        with suppress(Exception):
            return max(64, 4 * sum(client.nthreads().values()))
        return 64
    return max(8, 4 * (getattr(executor, "_max_workers", None) or os.cpu_count() or 1))


@contextmanager
def made_parents(folder: Path) -> Iterator[None]:
    """Remove on the way out the parent folders made for ``folder`` that are still empty."""
    absolute = Path(os.path.abspath(folder))
    missing = [p for p in absolute.parents if not p.exists()]  # the deepest first
    try:
        yield
    finally:
        for p in missing:
            with suppress(OSError):
                p.rmdir()  # only when empty


@contextmanager
def made_for_nothing(folder: Path) -> Iterator[None]:
    """Remove on the way out the output folder made here when no run finished in it (it holds only its marker).
    Used inside the folder's lock, so that it never removes another study's folder."""
    new = not os.path.lexists(folder)
    try:
        yield
    finally:
        with suppress(OSError):
            if new and folder.is_dir() and not folder.is_symlink():
                names = {q.name for q in folder.iterdir()}
                if names <= {MARKER, "figures"} and not any((folder / "figures").glob("*")):
                    shutil.rmtree(folder)


def run_study(spec: StudySpec, folder: Path, workers: int | None = None, scheduler: str | None = None,
              resume: bool = False, keep_runs: bool = False, summary: bool = False) -> StudyOutcome:
    """Run every run of a study not finished yet in ``folder`` and write its table.

    The order: the plan and its first run checked, the folder checked (nothing written), the executor
    opened (a scheduler must answer), then the folder locked, marked and written.

    Args:
        summary: also write ``study.md`` and its figures, still holding the folder.

    Raises:
        ConfigError: a bad study (before any run), or a scheduler that cannot be reached.
        RunFolderError: see ``folder.prepare_folder`` and ``lock.StudyLock``.
    """
    folder = Path(folder)
    require("study", "pyarrow", "fjdsc study's tables")  # before any run, not after them
    if summary:
        require("plots", "matplotlib", "fjdsc study's summary figures")
    if scheduler is not None:
        parse_scheduler(scheduler)
    plan = plan_runs(spec)
    check_first_run(spec, plan)
    prepare_folder(folder, spec, plan.record(), resume, write=False)  # refused before a cluster starts
    with open_executor(workers, scheduler) as (executor, name), made_parents(folder):
        folder.parent.mkdir(parents=True, exist_ok=True)
        with StudyLock(folder), made_for_nothing(folder):
            outcome = _run_locked(spec, folder, plan, executor, name, resume, keep_runs)
            if summary:
                from fjdsc.study.summary import write_summary

                check_contents(folder)  # nothing planted among the figures while the runs ran
                outcome.summary = write_summary(spec, outcome.rows, folder, outcome.wall_s, outcome.executor,
                                                outcome.ran)
            return outcome


def _run_locked(spec: StudySpec, folder: Path, plan: Plan, executor: cf.Executor, name: str, resume: bool,
                keep_runs: bool) -> StudyOutcome:
    prepare_folder(folder, spec, plan.record(), resume)
    log = RowLog(folder / "rows.jsonl")
    kept = {r["index"]: r for r in log.read() if isinstance(r.get("index"), int) and 0 <= r["index"] < len(plan)
            and r.get("status") in ("ok", "diverged")}
    keep_dir = None
    if keep_runs:
        (folder / "runs").mkdir(exist_ok=True)
        keep_dir = str((folder / "runs").resolve())
    tasks = (Task(run.index, run.seed, run.run_id, run.command, run.values, run.data, str(spec.base),
                  origins_of(spec, run), keep_dir) for run in plan if run.index not in kept)
    rows = dict(kept)
    ran = 0
    start = time.perf_counter()
    limit = in_flight_limit(executor)
    in_flight: dict[cf.Future, Task] = {}

    def submit() -> None:
        for task in itertools.islice(tasks, limit - len(in_flight)):
            in_flight[executor.submit(execute, task)] = task

    with _progress(len(plan), len(kept)) as bar:
        last_table, table_cost = time.perf_counter(), 0.0
        try:
            submit()
            while in_flight:
                done, _ = cf.wait(in_flight, return_when=cf.FIRST_COMPLETED)
                for future in done:
                    task = in_flight.pop(future)
                    try:
                        row = future.result()
                    except Exception as e:  # noqa: BLE001 - a worker that died or could not unpickle: the run's row
                        row = error_row(task, e)
                    log.append(row)
                    rows[task.index] = row
                    ran += 1
                    bar.done(row["status"])
                submit()
                if time.perf_counter() - last_table > max(TABLE_EVERY, 10 * table_cost):  # at most 10 % of the time
                    began = time.perf_counter()
                    write_tables(list(rows.values()), folder)
                    last_table = time.perf_counter()
                    table_cost = last_table - began
        finally:
            for future in in_flight:
                future.cancel()
            if rows:
                write_tables(list(rows.values()), folder)
    wall = time.perf_counter() - start
    ordered = sorted(rows.values(), key=lambda r: r["index"])
    return StudyOutcome(folder, ordered, ran, len(kept), wall, name)


class _Bar:
    """Runs done / total, failures, rate and ETA: tqdm on stderr, only on a terminal."""

    def __init__(self, total: int, initial: int) -> None:
        self.failures = 0
        self._tqdm = None
        if sys.stderr.isatty():
            tqdm = require("study", "tqdm", "fjdsc study's progress bar").tqdm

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
