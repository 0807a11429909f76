"""A table of numbers in a config: a list of rows of equal length (targets of a move, Fourier coefficients).

``Rows`` reads ``[[0.1, 0.2], [0.3, 0.4]]`` as a tuple of tuples of floats; every entry is checked by
``values.number`` (YAML 1.1's ``1e-3`` strings read as numbers), and an error names the row and the entry.
The number of columns is the arm's business: ``experiment.build`` (or the type's ``build``) checks it.
"""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import BeforeValidator
from pydantic_core import PydanticCustomError

from fjdsc.errors import quoted
from fjdsc.schema_types.values import MAX_ENTRIES, number


def rows(value: Any) -> tuple[tuple[float, ...], ...]:
    """A non-empty list of non-empty lists of finite numbers, all of one length."""
    if not isinstance(value, (list, tuple)) or not value or len(value) > MAX_ENTRIES:
        raise PydanticCustomError("fjdsc", "expected a non-empty list of rows (lists of numbers), got {got}",
                                  {"got": quoted(value)})
    table: list[tuple[float, ...]] = []
    for r, row in enumerate(value, start=1):
        if not isinstance(row, (list, tuple)) or not row or len(row) > MAX_ENTRIES:
            raise PydanticCustomError("fjdsc", "row {row}: expected a non-empty list of numbers, got {got}",
                                      {"row": r, "got": quoted(row)})
        entries: list[float] = []
        for i, item in enumerate(row, start=1):
            try:
                entries.append(number(item))
            except PydanticCustomError:
                raise PydanticCustomError("fjdsc", "row {row}, entry {index}: expected a finite number, got {got}",
                                          {"row": r, "index": i, "got": quoted(item)}) from None
        if table and len(entries) != len(table[0]):
            raise PydanticCustomError("fjdsc", "row {row} has {count} entries, row 1 has {first}",
                                      {"row": r, "count": len(entries), "first": len(table[0])})
        table.append(tuple(entries))
    return tuple(table)


#: A list of rows of numbers, all of one length.
Rows = Annotated[tuple[tuple[float, ...], ...], BeforeValidator(rows)]
