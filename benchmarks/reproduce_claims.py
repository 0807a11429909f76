"""The verdicts of ``fjdsc reproduce`` on the paper's claims, for the README's table.

    python benchmarks/reproduce_claims.py   # run fjdsc reproduce and save its claims.json

The saved verdicts are ``benchmarks/results/claims.json``: the ``claims.json`` that ``fjdsc reproduce``
writes (each claim's key, place in the paper, quote, criterion, what was measured and the verdict), with
the date and the machine's load; ``python tools/docs.py --write`` renders them. ``tests/docs/test_readme.py``
holds the saved claims to the claims ``fjdsc reproduce`` judges now, so the README cannot state a verdict
the code does not give.
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
import time
from pathlib import Path

from saved_data import save

ROOT = Path(__file__).resolve().parent.parent


def run_reproduce() -> dict:
    """Run ``fjdsc reproduce`` into a temporary folder and keep its claims."""
    from fjdsc.paper.reproduce import reproduce

    data = {"date": time.strftime("%Y-%m-%d"), "cores": os.cpu_count(), "load_before": round(os.getloadavg()[0], 2)}
    with tempfile.TemporaryDirectory() as tmp:
        outcome = reproduce(Path(tmp) / "reproduce")
        data["claims"] = json.loads((outcome.out_dir / "claims.json").read_text())
    data["load_after"] = round(os.getloadavg()[0], 2)
    return data


def main() -> int:
    save(run_reproduce(), "claims.json", ensure_ascii=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
