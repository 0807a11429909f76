"""The verdicts of `fjdsc reproduce` on the paper's claims, for the README.

    python benchmarks/claims_table.py --run    # run fjdsc reproduce, save its claims.json, rewrite the README block
    python benchmarks/claims_table.py          # rewrite the README block from the saved verdicts
    python benchmarks/claims_table.py --check  # exit 1 when the README block is not what the saved verdicts give

The saved verdicts are ``benchmarks/results/claims.json``: the ``claims.json`` that ``fjdsc reproduce``
writes (each claim's key, place in the paper, quote, criterion, what was measured and the verdict),
with the date and the machine's load. ``tests/docs/test_readme.py`` runs the check and holds the saved claims
to the claims ``fjdsc reproduce`` judges now, so the README cannot state a verdict the code does not give.
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

from readme_block import README, block_script

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results" / "claims.json"
START, END = "<!-- claims-table:start (benchmarks/claims_table.py) -->", "<!-- claims-table:end -->"


def run_reproduce() -> dict:
    """Run ``fjdsc reproduce`` into a temporary folder and keep its claims."""
    from fjdsc.paper.reproduce import reproduce

    data = {"date": time.strftime("%Y-%m-%d"), "cores": os.cpu_count(), "load_before": round(os.getloadavg()[0], 2)}
    with tempfile.TemporaryDirectory() as tmp:
        outcome = reproduce(Path(tmp) / "reproduce")
        data["claims"] = json.loads((outcome.out_dir / "claims.json").read_text())
    data["load_after"] = round(os.getloadavg()[0], 2)
    return data


#: The longest "measured" cell shown; the report has each whole.
MEASURED_CHARS = 180


def _cell(text: str, limit: int | None = None) -> str:
    text = " ".join(str(text).split())
    if limit is not None and len(text) > limit:
        text = text[:limit].rsplit(" ", 1)[0] + " …"
    return text.replace("|", "\\|")


def render(data: dict) -> str:
    counts = Counter(c["verdict"] for c in data["claims"])
    summary = ", ".join(f"{verdict}: {n}" for verdict, n in counts.most_common())
    lines = [f"`fjdsc reproduce` ({data['date']}, {data['cores']} cores, load {data['load_before']:.2f} before and "
             f"{data['load_after']:.2f} after; saved by `python benchmarks/claims_table.py --run`): "
             f"{len(data['claims'])} claims ({summary}). Measurements are cut short here; the report gives them, "
             "and each criterion, in full.", "",
             "| claim | where | verdict | measured |", "| --- | --- | --- | --- |"]
    lines += [f"| `{c['key']}` | {_cell(c['where'])} | {c['verdict']} | {_cell(c['measured'], MEASURED_CHARS)} |" for c in data["claims"]]
    return "\n".join(lines)


def main() -> int:
    return block_script(__doc__, "run fjdsc reproduce and save its verdicts first", RESULTS, run_reproduce,
                        lambda data: [(START, END, render(data), README)])


if __name__ == "__main__":
    sys.exit(main())
