"""README.md's table of the verdicts of ``fjdsc reproduce`` on the paper's claims, from
``benchmarks/results/claims.json`` (saved by ``python benchmarks/reproduce_claims.py``)."""

from __future__ import annotations

from collections import Counter

#: The longest "measured" cell shown; the report has each whole.
MEASURED_CHARS = 180


def _cell(text: str, limit: int | None = None) -> str:
    text = " ".join(str(text).split())
    if limit is not None and len(text) > limit:
        text = text[:limit].rsplit(" ", 1)[0] + " …"
    return text.replace("|", "\\|")


def render(data: dict) -> str:
    """The Markdown of the claims' table: a sentence with the counts of each verdict, then a row per claim."""
    counts = Counter(c["verdict"] for c in data["claims"])
    summary = ", ".join(f"{verdict}: {n}" for verdict, n in counts.most_common())
    lines = [f"`fjdsc reproduce` ({data['date']}, {data['cores']} cores, load {data['load_before']:.2f} before and "
             f"{data['load_after']:.2f} after; saved by `python benchmarks/reproduce_claims.py`): "
             f"{len(data['claims'])} claims ({summary}). Measurements are cut short here; the report gives them, "
             "and each criterion, in full.", "",
             "| claim | where | verdict | measured |", "| --- | --- | --- | --- |"]
    lines += [f"| `{c['key']}` | {_cell(c['where'])} | {c['verdict']} | {_cell(c['measured'], MEASURED_CHARS)} |"
              for c in data["claims"]]
    return "\n".join(lines)
