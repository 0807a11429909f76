"""A README block between two markers, rendered from saved data: rewrite it, or check that it is current."""

from __future__ import annotations

import sys
from pathlib import Path

README = Path(__file__).resolve().parent.parent / "README.md"


def with_block(readme: str, start: str, end: str, text: str) -> str:
    """README text with the block between the markers ``start`` and ``end`` replaced by ``text``."""
    head, found_start, rest = readme.partition(start)
    _, found_end, tail = rest.partition(end)
    if not found_start or not found_end:
        raise SystemExit(f"README.md has no {start} ... {end} block")
    return f"{head}{start}\n{text}\n{end}{tail}"


def write_or_check(start: str, end: str, text: str, check: bool, stale: str) -> int:
    """Rewrite the README block with ``text``, or with ``check`` return 1 (printing ``stale``) when it differs."""
    readme = README.read_text()
    wanted = with_block(readme, start, end, text)
    if check:
        if wanted != readme:
            print(stale, file=sys.stderr)
            return 1
        return 0
    README.write_text(wanted)
    return 0
