"""Where the benchmarks save what they measure: ``benchmarks/results/``, rendered into the docs by
``python tools/docs.py --write``."""

from __future__ import annotations

import json
from pathlib import Path

RESULTS = Path(__file__).resolve().parent / "results"


def save(data: dict, name: str, indent: int = 1, ensure_ascii: bool = True) -> Path:
    """Write ``data`` as ``benchmarks/results/<name>`` and say what renders it; the path written."""
    path = RESULTS / name
    path.write_text(json.dumps(data, indent=indent, ensure_ascii=ensure_ascii) + "\n")
    print(f"saved {path.relative_to(RESULTS.parent.parent)}; the docs' blocks: python tools/docs.py --write")
    return path
