"""A study's table: one row per run, as a JSON-lines log written as runs finish, then Parquet and CSV.

Columns, in order: ``index``, ``run_id`` (hash of the resolved config), ``seed``, the
varied values (a list value as ``key[0]``, ``key[1]``, ...), ``command`` (``fjdsc run``
that reruns the row alone), ``status`` (``ok``, ``diverged``, ``error``), ``message``,
``warnings``, every metric of the run (lists per joint as ``name[j]``, the solver's
figures as ``solver.steps`` ...) and the costs: ``cost_s`` (the whole run in its worker:
config, build, simulation, metrics) and the metrics ``wall_time_s``, ``cpu_time_s``
(the integration alone).

``rows.jsonl`` gets each row as its run finishes (flushed), so an interrupted study
loses no finished run; ``table.parquet`` and ``table.csv`` are rewritten from it, sorted
by index, every few seconds and at the end.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any

from fjdsc._extras import require

#: Columns that measure time and differ between two runs of the same study (not compared by tests).
COST_COLUMNS = ("cost_s", "wall_time_s", "cpu_time_s")
#: Columns first in every table.
LEADING = ("index", "run_id", "seed")
#: Metrics left out of the table: names, not figures.
SKIPPED_METRICS = ("joint_names", "experiment")


def metric_values(metrics: Any) -> dict[str, Any]:
    """A run's metrics as flat table columns (the one place the table reads metrics).

    Args:
        metrics: ``experiment.run``'s metrics: a dict, or an object with ``to_json()`` giving one.
    """
    if hasattr(metrics, "to_json"):
        metrics = metrics.to_json()
        metrics = json.loads(metrics) if isinstance(metrics, str) else metrics
    return flatten({k: v for k, v in metrics.items() if k not in SKIPPED_METRICS})


def flatten(values: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested dicts as ``a.b`` columns, lists as ``name[i]``; numbers as floats (bools kept), None kept."""
    out: dict[str, Any] = {}
    for key, value in values.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten(value, name + "."))
        elif isinstance(value, (list, tuple)):
            for i, item in enumerate(value):
                out.update(flatten({f"{name}[{i}]": item}))
        elif isinstance(value, bool) or value is None or isinstance(value, str):
            out[name] = value
        elif isinstance(value, (int, float)):
            out[name] = float(value)
        else:
            out[name] = str(value)
    return out


class RowLog:
    """``rows.jsonl``: rows appended as runs finish, read back to resume."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)

    def read(self) -> list[dict[str, Any]]:
        """The rows written so far (a last line cut short by an interruption is dropped).

        Raises:
            RunFolderError: the log is a symbolic link or not a regular file.
        """
        from fjdsc.study.folder import read_regular

        data = read_regular(self.path)
        if data is None:
            return []
        rows = []
        for line in data.decode("utf-8", errors="replace").splitlines():
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                continue
            if isinstance(row, dict):
                rows.append(row)
        return rows

    def append(self, row: dict[str, Any]) -> None:
        """Write one row and flush it to disk (never through a symbolic link)."""
        fd = os.open(self.path, os.O_WRONLY | os.O_APPEND | os.O_CREAT | os.O_NOFOLLOW | os.O_NONBLOCK, 0o644)
        with os.fdopen(fd, "a", encoding="utf-8") as f:
            f.write(json.dumps(_finite(row), allow_nan=False) + "\n")
            f.flush()
            os.fsync(f.fileno())


def _finite(row: dict[str, Any]) -> dict[str, Any]:
    """NaN and inf as None (JSON has neither)."""
    return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in row.items()}


def columns(rows: list[dict[str, Any]]) -> list[str]:
    """Every column of the rows: the leading ones, the others in order of first appearance, costs last."""
    seen: dict[str, None] = dict.fromkeys(LEADING)
    for row in rows:
        seen.update(dict.fromkeys(k for k in row if k not in COST_COLUMNS))
    seen.update(dict.fromkeys(COST_COLUMNS))
    return list(seen)


def write_tables(rows: list[dict[str, Any]], folder: Path) -> tuple[Path, Path]:
    """``table.parquet`` and ``table.csv`` of the rows, sorted by index, each replaced atomically."""
    pa = require("study", "pyarrow", "fjdsc study's tables")
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq

    ordered = sorted(rows, key=lambda r: r["index"])
    names = columns(ordered)
    arrays = {}
    for name in names:
        values = [row.get(name) for row in ordered]
        kinds = {type(v) for v in values if v is not None}
        if kinds <= {int, float} and kinds:
            typ = pa.int64() if name in ("index", "seed") else pa.float64()
            arrays[name] = pa.array(
                [None if v is None else (int(v) if typ == pa.int64() else float(v)) for v in values], typ
            )
        elif kinds == {bool}:
            arrays[name] = pa.array(values, pa.bool_())
        else:
            arrays[name] = pa.array([None if v is None else str(v) for v in values], pa.string())
    table = pa.table(arrays)
    parquet, csv = Path(folder) / "table.parquet", Path(folder) / "table.csv"
    for path, write in ((parquet, lambda f: pq.write_table(table, f)), (csv, lambda f: pacsv.write_csv(table, f))):
        fd, partial = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)  # O_EXCL: no link
        try:
            with os.fdopen(fd, "wb") as f:
                write(f)
            os.chmod(partial, 0o644)
            os.replace(partial, path)  # replaces a link rather than writing through it
        except BaseException:
            Path(partial).unlink(missing_ok=True)
            raise
    return parquet, csv


def read_table(path: Path) -> list[dict[str, Any]]:
    """A study's ``table.parquet`` as a list of rows."""
    pq = require("study", "pyarrow.parquet", "reading a study's table")

    return pq.read_table(str(path)).to_pylist()
