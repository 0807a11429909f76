"""The report as a ``report.document.Document``: its inputs, and its sections in order (one module each in
``sections/``)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from fjdsc.paper.bursts import BurstEvidence
from fjdsc.paper.citation import PAPER_TITLE
from fjdsc.paper.claims import ClaimResult
from fjdsc.paper.comparison import Comparison
from fjdsc.paper.convergence import ConvergenceCheck
from fjdsc.paper.runs import RunRecord
from fjdsc.paper.sections.bursts import bursts_section
from fjdsc.paper.sections.claims import claims_section
from fjdsc.paper.sections.comparison import comparison_section
from fjdsc.paper.sections.paper_figures import paper_figures_section
from fjdsc.paper.sections.parameters import parameters_section
from fjdsc.paper.sections.reproducibility import reproducibility_section
from fjdsc.paper.sections.signals import signals_section
from fjdsc.paper.sections.summary import summary_section
from fjdsc.paper.sections.tracking import tracking_section
from fjdsc.report.document import Document, Section
from fjdsc.report.provenance import SourceState

#: Section keys, in order (tests check that each is present).
SECTION_KEYS = ("summary", "runs", "figures", "signals", "controllers", "claims", "bursts", "parameters",
                "reproducibility")
#: The report's cell classes (``report.render.css_class`` of a verdict; ``ok``, ``bad``), for ``render_html``.
STYLE = """td.holds, td.ok { background: #e3f5e1; } td.does-not-hold, td.bad { background: #fbe3e1; }
td.cannot-be-checked { background: #eeeeee; } td.better-than-the-paper-s { background: #dfeefb; }
td.verdict { white-space: nowrap; overflow-wrap: normal; }  /* a verdict is a few words: one line, never squeezed */
"""
#: The sections that draw figures, made from the runs alone (``figure_section``).
FIGURE_SECTIONS = ("figures", "signals", "bursts")


@dataclass
class ReportInputs:
    """Everything the report is made from.

    Attributes:
        records: the finished runs, in the paper's order.
        claims: the claims' verdicts.
        comparison: every controller on the baseline experiment, or None.
        command: the command line that made the report.
        versions: package versions.
        source: the git state of fjdsc.
        convergence: the tolerance check, or None.
        duration_override: the ``--duration`` given [s], or None.
        wall_time_s: wall time of the runs and checks [s].
        bursts: the long runs of the burst analysis, or None.
    """

    records: Sequence[RunRecord]
    claims: Sequence[ClaimResult]
    comparison: Comparison | None
    command: str
    versions: dict[str, str]
    source: SourceState
    convergence: ConvergenceCheck | None
    duration_override: float | None
    wall_time_s: float
    bursts: BurstEvidence | None = None


def build_document(inp: ReportInputs, drawn: dict[str, Section] | None = None) -> Document:
    """The whole report as a ``Document``; ``drawn`` gives sections of ``FIGURE_SECTIONS`` already made (by key)."""
    drawn = drawn or {}

    def figure(key: str) -> Section:
        return drawn[key] if key in drawn else figure_section(key, inp.records, inp.bursts)

    here = report_dir(inp.records)
    doc = Document(f"fjdsc reproduction of “{PAPER_TITLE}”, section 4")
    doc.sections = [
        summary_section(inp.records, inp.claims, inp.wall_time_s, inp.duration_override),
        tracking_section(inp.records),
        figure("figures"),
        figure("signals"),
        comparison_section(inp.comparison, here),
        claims_section(inp.claims),
        figure("bursts"),
        parameters_section(inp.records),
        reproducibility_section(inp.records, inp.command, inp.versions, inp.source, inp.convergence, here),
    ]
    return doc


def figure_section(key: str, records: Sequence[RunRecord], bursts: BurstEvidence | None = None) -> Section:
    """One section of ``FIGURE_SECTIONS`` (the paper's figures, the signals, the bursts), from the runs alone: it
    can be drawn in a worker process while the other runs go on."""
    if key == "figures":
        return paper_figures_section(records)
    if key == "signals":
        return signals_section(records)
    if key == "bursts":
        return bursts_section(bursts)
    raise ValueError(f"no figure section {key!r}; expected one of {', '.join(FIGURE_SECTIONS)}")


def report_dir(records: Sequence[RunRecord]) -> Path:
    """The folder the report is written to: the one holding the run folders (else the working folder)."""
    return next((r.run_dir.parent for r in records if r.run_dir is not None), Path.cwd())
