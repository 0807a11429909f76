"""Where ``fjdsc reproduce``'s independent pieces of work run: worker processes, or this process one by one.

A reproduce is made of pieces that need nothing of each other: the paper runs, the tolerance check's
tight run, the long runs of the burst analysis, one run per compared controller, and the drawing of
the report's figure sections once their runs are in. ``executor(jobs)`` gives the place to submit them
to: with ``jobs`` > 1 (default: every core) the worker processes of ``fjdsc.study.runner.open_executor``
(the study's pool, ``spawn``, Ctrl-C left to this process), with ``jobs`` = 1 ``InProcess``, which runs
each piece when it is submitted, in order, in this process: the serial path, whose compiled loops and
caches are this process's.

The functions submitted are module-level and their arguments and results picklable (``RunRecord``s,
``Result``s, ``Section``s with their PNG bytes).
"""

from __future__ import annotations

import concurrent.futures as cf
import os
from collections.abc import Iterator
from contextlib import contextmanager

from fjdsc.errors import ReproduceError


class InProcess(cf.Executor):
    """An executor that runs each call as it is submitted, in this process (``--jobs 1``)."""

    def submit(self, fn, /, *args, **kwargs) -> cf.Future:
        """Run ``fn(*args, **kwargs)`` now; the future holds its result or its exception (an interrupt propagates)."""
        future: cf.Future = cf.Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except Exception as e:  # noqa: BLE001 - delivered by future.result(), as a worker process would
            future.set_exception(e)
        return future


def check_jobs(jobs: int | None) -> None:
    """Refuse a ``jobs`` that is not a positive whole number (None: every core).

    Raises:
        ReproduceError: naming the value and what was expected.
    """
    if jobs is not None and (isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1):
        raise ReproduceError(f"--jobs must be a positive whole number of processes, got {jobs!r}")


def job_count(jobs: int | None) -> int:
    """How many processes ``jobs`` means: itself, or every core when None."""
    return jobs if jobs is not None else (os.cpu_count() or 1)


@contextmanager
def executor(jobs: int | None = None) -> Iterator[tuple[cf.Executor, str]]:
    """Where to submit the pieces of work, and how to name it: ``InProcess`` for one job, else worker processes.

    Args:
        jobs: processes (default: every core); 1 runs everything in this process.
    """
    count = job_count(jobs)
    if count == 1:
        yield InProcess(), "this process"
        return
    from fjdsc.study.runner import open_executor

    with open_executor(count) as (pool, name):
        try:
            yield pool, name
        except BaseException:  # an error or an interrupt: the report is abandoned, so is every piece of it
            processes = list((getattr(pool, "_processes", None) or {}).values())  # shutdown forgets them
            pool.shutdown(wait=False, cancel_futures=True)
            for process in processes:
                process.terminate()  # a piece under way writes only into the folder being discarded
            raise

