"""The types a config names by ``type:`` (controllers, references, disturbances): each declared once, as the
``TYPE`` record of its module, and gathered here from a list of modules."""

from __future__ import annotations

from functools import cache
from importlib import import_module
from typing import Any


@cache
def declared_types(modules: tuple[str, ...], package: str) -> tuple[tuple[str, Any], ...]:
    """(name, record) of the ``TYPE`` of each of ``modules`` (relative to ``package`` when they start with a dot),
    in order; a function of its arguments alone, each module imported on first use.

    Raises:
        ValueError: two modules declare one type name.
    """
    records = [import_module(module, package).TYPE for module in modules]
    names = [r.name for r in records]
    if len(set(names)) != len(names):
        raise ValueError(f"types declared twice: {sorted({n for n in names if names.count(n) > 1})}")
    return tuple((r.name, r) for r in records)
