"""The report's summary: the paper, how many of its claims hold, and each run in one line."""

from __future__ import annotations

from collections.abc import Sequence

from fjdsc.paper.citation import paper_citation
from fjdsc.paper.claims import ClaimResult
from fjdsc.paper.evidence import Verdict
from fjdsc.paper.runs import RunRecord, peak_time
from fjdsc.paper.text import per_link
from fjdsc.report.document import BulletList, Paragraph, Section


def summary_section(records: Sequence[RunRecord], claims: Sequence[ClaimResult], wall_time_s: float,
                    duration_override: float | None) -> Section:
    """The section ``summary``: the paper cited, the verdicts counted, one line per run.

    Args:
        records: the finished runs, in the paper's order.
        claims: the claims' verdicts.
        wall_time_s: wall time of the runs and checks [s].
        duration_override: the ``--duration`` given [s], or None.
    """
    s = Section("summary", "Summary")
    s.add(
        Paragraph(
            f"Paper: {paper_citation()} (authors as its Contributors section names them; the text fjdsc holds "
            "gives no journal, year or DOI). The same reference is in fjdsc's `CITATION.cff`."
        )
    )
    counts = {v: sum(1 for cl in claims if cl.verdict is v) for v in Verdict}
    s.add(
        Paragraph(
            f"fjdsc ran the {len(records)} experiments of `configs/paper/` "
            f"({', '.join(r.name for r in records)}) "
            f"with the paper's two-link flexible-joint arm and gains, in continuous time with a stiff integrator, in "
            f"{wall_time_s:.1f} s of wall time. Of {len(claims)} claims of section 4 and the conclusions, "
            f"**{counts[Verdict.HOLDS]} hold**, **{counts[Verdict.BETTER]} measure better than the paper's** "
            f"(a smaller error than it reports), **{counts[Verdict.DOES_NOT_HOLD]} do not hold** and "
            f"**{counts[Verdict.CANNOT_BE_CHECKED]} cannot be checked** by the criteria written out in the claims "
            "table. "
            "Every number below is measured; nothing was tuned to agree with the paper."
        )
    )
    if duration_override is not None:
        s.add(
            Paragraph(
                f"**Shortened runs**: `--duration {duration_override:g}` was given, so every run stops at "
                f"{duration_override:g} s. Claims that need longer runs are 'cannot be checked', and the "
                "numbers describe the shortened runs only."
            )
        )
    items = []
    for r in records:
        m = r.metrics
        t_peak = peak_time(r.result, r.result.error)
        status = "DIVERGED: " + r.result.message if r.result.diverged else f"{r.duration:g} s simulated"
        items.append(
            f"`{r.name}` ({r.label}; {status}): max |e| {per_link(m.max_abs_error, unit='rad')} "
            f"(at t = {', '.join(f'{x:.3f}' for x in t_peak)} s); last-second max |e| "
            f"{per_link(m.steady_max_abs_error, unit='rad')}; peak |u| {per_link(m.max_abs_torque, unit='N·m')}."
        )
    s.add(BulletList(tuple(items)))
    return s
