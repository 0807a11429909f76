"""The report's table of the paper's claims against the measurements."""

from __future__ import annotations

from collections.abc import Sequence

from fjdsc.paper import criteria as c
from fjdsc.paper.claims import ClaimResult
from fjdsc.report.document import Paragraph, Section, Table
from fjdsc.report.render import css_class


def claims_section(claims: Sequence[ClaimResult]) -> Section:
    """The section ``claims``: the thresholds in words, and one row per claim with its verdict.

    Args:
        claims: the claims' verdicts, in the order of ``claims.CLAIMS``.
    """
    s = Section("claims", "Claims of the paper against the measurements")
    s.add(
        Paragraph(
            "Each criterion was written before the numbers were looked at and is applied by code "
            "(`fjdsc/paper/criteria.py`, `checks.py`, `claims.py`). Thresholds: 'small', 'slight' and 'weak' = "
            f"{c.SMALL * 100:g} % of the amplitude A (the paper's own 5 % with ±{c.ABOUT_TOLERANCE * 100:g} % "
            f"tolerance on 'about'); beginning phase = 0 ≤ t ≤ {c.BEGINNING_PHASE_S:g} s (the first period of the "
            f"reference); steady = the last {c.STEADY_WINDOW_S:g} s; 'equal almost' = within "
            f"±{c.EQUAL_TIME_TOLERANCE * 100:g} % of the mean. Verdicts: holds / better than the paper's "
            "(fjdsc measures a smaller error than the paper reports: no failure to reproduce it) / does not hold / "
            "cannot be checked."
        )
    )
    rows, classes = [], []
    for i, cl in enumerate(claims, start=1):
        rows.append(
            (
                str(i),
                f"{cl.claim.where}: “{cl.claim.quote}” (`{cl.claim.key}`)",
                cl.claim.criterion,
                cl.outcome.measured,
                cl.verdict.value,
                cl.remarks,
            )
        )
        classes.append(("", "", "", "", f"verdict {css_class(cl.verdict.value)}", ""))
    s.add(
        Table(
            ("#", "paper's claim", "criterion", "measured (fjdsc)", "verdict", "notes / likely cause"),
            tuple(rows),
            "Claims of section 4 and the conclusions.",
            tuple(classes),
        )
    )
    return s
