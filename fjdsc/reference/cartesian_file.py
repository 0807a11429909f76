"""A file of a frame's waypoints for ``reference.type: cartesian`` (``reference.file``).

Read by ``fjdsc.reference.table_file.read_table`` (CSV, NPZ or Parquet: a header of column names, one waypoint
a row, ``#`` lines skipped): the columns ``t`` [s], ``x``, ``y``, ``z`` [m] in the base frame, optionally
``roll``, ``pitch``, ``yaw`` [rad] or ``qx``, ``qy``, ``qz``, ``qw`` (a quaternion). Times strictly increasing
from >= 0. An error names the file, the column and the row (and its line in a CSV file).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fjdsc.errors import quoted
from fjdsc.reference.table_file import read_table

#: The columns of a position, and of each way to give an orientation.
POSITION = ("x", "y", "z")
ORIENTATIONS = (("roll", "pitch", "yaw"), ("qx", "qy", "qz", "qw"))


def read_waypoints(path: Path) -> tuple[np.ndarray, np.ndarray, tuple[tuple[float, ...], ...] | None]:
    """(times (m,) [s], positions (m, 3) [m], orientations (one tuple a row) or None when the file has none).

    Raises:
        ConfigError: as ``read_table``; a missing x, y or z; an orientation given partly, twice, or beside
            columns that are none of these; a first time < 0.
    """
    table = read_table(path)
    names = list(table.columns)
    missing = [name for name in POSITION if name not in names]
    if missing:
        raise table.error(f"no column {', '.join(map(quoted, missing))}: expected t, x, y, z [s, m] and optionally "
                          f"roll, pitch, yaw [rad] or qx, qy, qz, qw; the columns are {', '.join(map(quoted, names))}")
    given = [columns for columns in ORIENTATIONS if any(c in names for c in columns)]
    if len(given) > 1 or (given and not all(c in names for c in given[0])):
        raise table.error("expected the orientation as all of roll, pitch, yaw or all of qx, qy, qz, qw, got the "
                          f"columns {', '.join(map(quoted, names))}")
    extra = [name for name in names if name not in {"t", *POSITION, *(given[0] if given else ())}]
    if extra:
        raise table.error(f"unknown column {', '.join(map(quoted, extra))}: expected t, x, y, z and optionally roll, "
                          "pitch, yaw or qx, qy, qz, qw")
    if table.t[0] < 0.0:
        raise table.error(f"column 't', {table.row(0)}: expected a time >= 0 [s], got {table.t[0]:g}")
    orientations = tuple(map(tuple, table.stack(list(given[0])).tolist())) if given else None
    return table.t, table.stack(list(POSITION)), orientations
