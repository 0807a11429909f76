"""Tables of samples over time from a CSV, NPZ or Parquet file: the reader of ``reference.type: file`` and
``disturbance.type: file``, reusable by any type that reads recorded signals.

A table is named columns of numbers, one of them ``t`` [s]; the format comes from the file's suffix:

- ``.csv``: a header line of column names, then one line of numbers per row, separated by commas;
  lines starting with ``#`` and blank lines are skipped (numpy's ``savetxt`` header is a comment).
- ``.npz`` (numpy ``savez``): either one 1-D array per column (``t``, ``joint1``, ...), or the arrays
  ``t`` (m,), ``q`` (m, n), optional ``dq`` and ``ddq`` (m, n), and ``joint_names`` (n,) strings: then the
  columns are ``<joint>``, ``<joint>.dq`` and ``<joint>.ddq`` for each name (the CSV naming).
- ``.parquet`` (pyarrow, the ``study`` extra): one numeric column per name.

Every check refuses in one line (``ConfigError`` whose source is the file) naming the column and the row
(rows count the table's data from 1; a CSV row also names its line): a broken file, a missing ``t``, a
name given twice, a non-number, a non-finite value, fewer than 2 rows, times that do not increase strictly.
"""

from __future__ import annotations

import csv
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fjdsc._extras import require
from fjdsc.errors import ConfigError, quoted
from fjdsc.reference.plugin import TrajectoryContext

#: The largest file (and the largest NPZ content, unpacked) read [bytes]: recordings are far smaller.
MAX_BYTES = 200_000_000
#: The suffixes read, by format.
FORMATS = {".csv": "CSV", ".npz": "NPZ", ".parquet": "Parquet"}
#: The arrays of an NPZ file in the (t, q) form.
NPZ_ARRAYS = ("t", "q", "dq", "ddq", "joint_names")


@dataclass(frozen=True)
class Table:
    """Named columns of numbers read from ``path``.

    Attributes:
        path: the file.
        columns: name -> (m,) values, in the file's order; ``t`` [s] among them.
        lines: for a CSV file, the file's line number of each row (m,), else None.
    """

    path: Path
    columns: dict[str, np.ndarray]
    lines: np.ndarray | None = None

    @property
    def t(self) -> np.ndarray:
        """The times of the rows [s]."""
        return self.columns["t"]

    def row(self, i: int) -> str:
        """Row ``i`` (from 0) as a message names it: ``row 7`` (``row 7 (line 9)`` in a CSV file)."""
        return f"row {i + 1}" + ("" if self.lines is None else f" (line {int(self.lines[i])})")

    def error(self, message: str) -> ConfigError:
        """A ``ConfigError`` about this file (its source)."""
        return ConfigError(message, source=str(self.path))

    def stack(self, names: list[str]) -> np.ndarray:
        """The columns ``names`` side by side, (m, len(names))."""
        return np.column_stack([self.columns[name] for name in names])


def read_table(path: Path) -> Table:
    """The table of the CSV, NPZ or Parquet file ``path``, checked (see the module).

    Raises:
        ConfigError: an unknown suffix, a file that cannot be read, or a table that fails a check; its source
            is the file, its message names the column and the row.
    """
    path = Path(path)
    kind = FORMATS.get(path.suffix.lower())
    if kind is None:
        raise ConfigError(f"unknown file type {quoted(path.suffix)}, expected one of {', '.join(FORMATS)}",
                          source=str(path))
    if path.stat().st_size > MAX_BYTES:
        raise ConfigError(f"a file of {path.stat().st_size} bytes, more than {MAX_BYTES} read", source=str(path))
    reader = {"CSV": _read_csv, "NPZ": _read_npz, "Parquet": _read_parquet}[kind]
    table = reader(path)
    _check(table)
    return table


def _read_csv(path: Path) -> Table:
    try:
        text = path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError:
        raise ConfigError("not a CSV file: not UTF-8 text", source=str(path)) from None
    lines = [(i, line) for i, line in enumerate(text.splitlines(), start=1)
             if line.strip() and not line.lstrip().startswith("#")]
    try:
        records = [(i, row) for (i, _), row in zip(lines, csv.reader(line for _, line in lines), strict=True)]
    except (csv.Error, ValueError) as e:
        raise ConfigError(f"not a readable CSV file ({e})", source=str(path)) from None
    if not records:
        raise ConfigError("no header line (the column names, t first)", source=str(path))
    names = [name.strip() for name in records[0][1]]
    _check_names(names, path)
    values = np.empty((len(records) - 1, len(names)))
    for r, (line, row) in enumerate(records[1:]):
        if len(row) != len(names):
            raise ConfigError(f"row {r + 1} (line {line}) has {len(row)} fields, the header has {len(names)}",
                              source=str(path))
        for c, field in enumerate(row):
            try:
                values[r, c] = float(field)
            except ValueError:
                raise ConfigError(f"column {quoted(names[c])}, row {r + 1} (line {line}): expected a number, "
                                  f"got {quoted(field.strip())}", source=str(path)) from None
    return Table(path, {name: values[:, c] for c, name in enumerate(names)},
                 np.array([line for line, _ in records[1:]], dtype=int))


def _read_npz(path: Path) -> Table:
    try:
        with zipfile.ZipFile(path) as archive:
            unpacked = sum(info.file_size for info in archive.infolist())
        if unpacked > MAX_BYTES:
            raise ConfigError(f"an NPZ file of {unpacked} bytes unpacked, more than {MAX_BYTES} read",
                              source=str(path))
        with np.load(path, allow_pickle=False) as npz:
            arrays = {name: npz[name] for name in npz.files}
    except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile) as e:
        raise ConfigError(f"not a readable NPZ file ({str(e)[:120]})", source=str(path)) from None
    if "q" in arrays:
        return Table(path, _joint_columns(arrays, path))
    for name, array in arrays.items():
        if array.ndim != 1:
            raise ConfigError(f"array {quoted(name)} has shape {array.shape}: expected one 1-D array per column, "
                              f"or the arrays {', '.join(NPZ_ARRAYS)}", source=str(path))
    _check_names(list(arrays), path)
    return Table(path, {name: _numbers(array, name, path) for name, array in arrays.items()})


def _joint_columns(arrays: dict[str, np.ndarray], path: Path) -> dict[str, np.ndarray]:
    """The columns of an NPZ file of ``t``, ``q`` (m, n), ``dq``, ``ddq`` and ``joint_names`` (n,)."""
    def fail(message: str) -> ConfigError:
        return ConfigError(message, source=str(path))

    unknown = sorted(set(arrays) - set(NPZ_ARRAYS))
    if unknown or "t" not in arrays or "joint_names" not in arrays:
        raise fail(f"arrays {', '.join(sorted(arrays))}: with 'q' expected t, q, joint_names and optional dq, ddq")
    given = arrays["joint_names"]
    if given.ndim != 1 or given.dtype.kind not in "US":
        raise fail(f"array 'joint_names' of shape {given.shape} and type {given.dtype}: expected (n,) strings")
    names = [str(name) for name in given]
    columns = {"t": _numbers(arrays["t"], "t", path)}
    for key, suffix in (("q", ""), ("dq", ".dq"), ("ddq", ".ddq")):
        if key not in arrays:
            continue
        block = arrays[key].reshape(-1, 1) if arrays[key].ndim == 1 else arrays[key]
        if block.shape != (len(columns["t"]), len(names)):
            raise fail(f"array {quoted(key)} has shape {arrays[key].shape}, expected (len(t), len(joint_names)) "
                       f"= ({len(columns['t'])}, {len(names)})")
        for j, name in enumerate(names):
            columns[name + suffix] = _numbers(block[:, j], f"{key}[:, {j}] ({name})", path)
    _check_names(list(columns), path)
    return columns


def _read_parquet(path: Path) -> Table:
    pa = require("study", "pyarrow", "a Parquet file of samples")
    pq = require("study", "pyarrow.parquet", "a Parquet file of samples")
    try:
        data = pq.read_table(path)
    except Exception as e:  # pyarrow raises its own ArrowInvalid / OSError kinds for a broken file
        raise ConfigError(f"not a readable Parquet file ({str(e)[:120]})", source=str(path)) from None
    names = [str(name) for name in data.column_names]
    _check_names(names, path)
    columns = {}
    for name, column in zip(names, data.columns):
        if not (pa.types.is_integer(column.type) or pa.types.is_floating(column.type)):
            raise ConfigError(f"column {quoted(name)} holds {column.type}, expected numbers", source=str(path))
        columns[name] = column.to_numpy(zero_copy_only=False).astype(float)  # nulls become NaN: refused below
    return Table(path, columns)


def _numbers(array: np.ndarray, name: str, path: Path) -> np.ndarray:
    if array.dtype.kind not in "biuf":
        raise ConfigError(f"array {quoted(name)} holds {array.dtype}, expected numbers", source=str(path))
    return np.asarray(array, dtype=float)


def _check_names(names: list[str], path: Path) -> None:
    """Column names: non-empty, printable, each once, ``t`` among them."""
    for i, name in enumerate(names, start=1):
        if not name or not name.isprintable() or len(name) > 256:
            raise ConfigError(f"column {i}: expected a column name, got {quoted(name)}", source=str(path))
    twice = sorted({name for name in names if names.count(name) > 1})
    if twice:
        raise ConfigError(f"columns named twice: {', '.join(twice)}", source=str(path))
    if "t" not in names:
        raise ConfigError(f"no column 't' (the time [s]); the columns are {_listed(names)}", source=str(path))


def _check(table: Table) -> None:
    """At least 2 rows, every value finite, t strictly increasing."""
    t = table.t
    if len(t) < 2:
        raise table.error(f"{len(t)} row{'' if len(t) == 1 else 's'}: expected at least 2 samples")
    for name, values in table.columns.items():
        bad = np.flatnonzero(~np.isfinite(values))
        if len(bad):
            raise table.error(f"column {quoted(name)}, {table.row(bad[0])}: expected a finite number, "
                              f"got {values[bad[0]]}")
    steps = np.flatnonzero(np.diff(t) <= 0.0)
    if len(steps):
        i = steps[0] + 1
        raise table.error(f"column 't', {table.row(i)}: times must increase strictly, got {t[i]:g} s after "
                          f"{t[i - 1]:g} s")


def _listed(names: list[str], most: int = 12) -> str:
    """``a, b, c`` (the first ``most`` names, then how many more)."""
    shown = ", ".join(quoted(name) for name in names[:most])
    return shown + (f" and {len(names) - most} more" if len(names) > most else "")


def unused_note(table: Table, used: set[str], joints: tuple[str, ...] | list[str]) -> str | None:
    """The warning that the columns of ``table`` outside ``used`` are ignored, or None if there are none."""
    ignored = [name for name in table.columns if name not in used]
    if not ignored:
        return None
    return f"{table.path.name}: ignores the columns {_listed(ignored)} (not joints of the arm: {', '.join(joints)})"


def named_by(error: ConfigError, ctx: TrajectoryContext, field: str) -> ConfigError:
    """``error`` about a file (its source) as an error of the config key ``field`` of ``ctx``'s section, the file
    named in front of its message."""
    return ctx.error(f"{error.source}: {error.message}" if error.source else error.message, field)


def joint_columns(table: Table, joints: tuple[str, ...] | list[str], suffix: str = "") -> list[str] | None:
    """The columns ``<joint><suffix>`` of every joint, in joint order; None if the table has none of them.

    Raises:
        ConfigError: some joints have such a column and others not, or (``suffix`` empty) a joint has none;
            naming the missing columns and the ones the file has.
    """
    wanted = [joint + suffix for joint in joints]
    missing = [name for name in wanted if name not in table.columns]
    if suffix and len(missing) == len(wanted):
        return None
    if missing:
        raise table.error(f"no column {_listed(missing)} for the arm's joints ({', '.join(joints)}); the columns are "
                          f"{_listed(list(table.columns))}")
    return wanted
