"""A CSV file of a frame's waypoints for ``reference.type: cartesian`` (``reference.file``).

One header line, then one waypoint a row: ``t,x,y,z`` [s, m] in the base frame, optionally followed by
``roll,pitch,yaw`` [rad] or ``qx,qy,qz,qw`` (a quaternion). Times strictly increasing, from >= 0. Lines
starting with ``#`` and blank lines are skipped. An error names the file, the row (its line) and the column.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fjdsc.errors import ConfigError, quoted
from fjdsc.files.paths import shown

#: The columns a waypoint file may have, in order.
LAYOUTS = (("t", "x", "y", "z"), ("t", "x", "y", "z", "roll", "pitch", "yaw"),
           ("t", "x", "y", "z", "qx", "qy", "qz", "qw"))
#: Largest waypoint file read [bytes].
MAX_BYTES = 20_000_000


def read_waypoints(path: Path) -> tuple[np.ndarray, np.ndarray, tuple[tuple[float, ...], ...] | None]:
    """(times (m,) [s], positions (m, 3) [m], orientations (one tuple a row) or None when the file has none).

    Raises:
        ConfigError: not UTF-8 text, a header not one of ``LAYOUTS``, a row of the wrong length or with a cell
            that is not a finite number, fewer than 2 rows, times not strictly increasing from >= 0.
    """
    name = shown(path)
    try:
        if path.stat().st_size > MAX_BYTES:
            raise ConfigError(f"larger than {MAX_BYTES // 1_000_000} MB: not a waypoint file", source=name)
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise ConfigError(f"cannot read the waypoint file: {e}", source=name) from None
    lines = [(number, line.strip()) for number, line in enumerate(text.splitlines(), start=1)
             if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise ConfigError("empty: expected a header t,x,y,z[,roll,pitch,yaw | ,qx,qy,qz,qw]", source=name)
    header = tuple(cell.strip() for cell in lines[0][1].split(","))
    if header not in LAYOUTS:
        raise ConfigError(f"line {lines[0][0]}: expected the header {' or '.join(','.join(h) for h in LAYOUTS)}, "
                          f"got {quoted(lines[0][1])}", source=name)
    rows = []
    for number, line in lines[1:]:
        cells = line.split(",")
        if len(cells) != len(header):
            raise ConfigError(f"line {number}: {len(cells)} cells for the {len(header)} columns {','.join(header)}",
                              source=name)
        row = []
        for column, cell in zip(header, cells):
            try:
                value = float(cell)
            except ValueError:
                value = float("nan")
            if not np.isfinite(value):
                raise ConfigError(f"line {number}, column {column}: expected a finite number, got {quoted(cell)}",
                                  source=name)
            row.append(value)
        rows.append(row)
    if len(rows) < 2:
        raise ConfigError(f"expected at least 2 waypoint rows after the header, got {len(rows)}", source=name)
    table = np.array(rows)
    times = table[:, 0]
    for k in np.flatnonzero(np.diff(times) <= 0.0)[:1]:
        raise ConfigError(f"line {lines[k + 2][0]}, column t: {times[k + 1]:g} s does not come after "
                          f"{times[k]:g} s", source=name)
    if times[0] < 0.0:
        raise ConfigError(f"line {lines[1][0]}, column t: expected a time >= 0 [s], got {times[0]:g}", source=name)
    orientations = tuple(map(tuple, table[:, 4:])) if len(header) > 4 else None
    return times, table[:, 1:4], orientations
