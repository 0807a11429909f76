"""``fjdsc.paper.sections.claims`` read in a browser: the claims table's verdict column, measured in chromium."""

from __future__ import annotations

from pathlib import Path

import pytest

from fjdsc.paper.builder import STYLE
from fjdsc.paper.claims import CLAIMS, ClaimResult
from fjdsc.paper.evidence import Outcome, Verdict
from fjdsc.paper.sections.claims import claims_section
from fjdsc.report.document import Document
from fjdsc.report.render import render_html

#: Window widths the report must read at [px].
WIDTHS = (1000, 1400)
#: Measured text as long as the real report's (a few hundred characters per cell).
LONG = ("run baseline: steady max |e|/A link 1: 1.18 %, link 2: 0.824 %; RMS e/A over the run: link 1: 1.7 %, "
        "link 2: 1.13 %; max over the whole run: link 1: 17.2 %, link 2: 12 % ") * 3

#: The claims table's verdict column (1-based), as its headers give it.
VERDICT_COLUMN = 5
#: For each verdict cell: its width, the width of its text on one line, and how many line boxes the text takes.
_VERDICT_CELLS = f"""() => [...document.querySelectorAll('#claims tr td:nth-child({VERDICT_COLUMN})')].map(td => {{
    const range = document.createRange(); range.selectNodeContents(td);
    const lines = new Set([...range.getClientRects()].map(r => Math.round(r.top)));
    const probe = document.createElement('span'); probe.style.whiteSpace = 'nowrap';
    probe.style.font = getComputedStyle(td).font; probe.textContent = td.textContent;
    document.body.appendChild(probe); const one = probe.getBoundingClientRect().width; probe.remove();
    return {{text: td.textContent, width: td.getBoundingClientRect().width, one_line: one, lines: lines.size}};
}})"""


def claims_page(tmp_path: Path) -> Path:
    """The claims section as report.html renders it: every claim, every verdict, measured text of report length."""
    verdicts = list(Verdict)
    results = [ClaimResult(cl, Outcome(verdicts[i % len(verdicts)], LONG)) for i, cl in enumerate(CLAIMS)]
    page = tmp_path / "claims.html"
    page.write_text(render_html(Document("claims", [claims_section(results)]), STYLE), encoding="utf-8")
    return page


@pytest.mark.parametrize("width", WIDTHS)
def test_verdict_column_holds_its_words_on_one_line(browser, tmp_path, width):
    """At 1000 and 1400 px every verdict ('cannot be checked', 'better than the paper's', ...) is one line in a
    column at least as wide as that line, and the page still needs no horizontal scrolling."""
    page = browser.new_page(viewport={"width": width, "height": 900})
    try:
        page.goto(claims_page(tmp_path).resolve().as_uri())
        cells = page.evaluate(_VERDICT_CELLS)
        scroll = page.evaluate("document.documentElement.scrollWidth")
    finally:
        page.close()
    assert {c["text"] for c in cells} == {v.value for v in Verdict}  # the column is the verdicts'
    assert claims_section([]).blocks[-1].headers[VERDICT_COLUMN - 1] == "verdict"
    for c in cells:
        assert c["lines"] == 1, c
        assert c["width"] >= c["one_line"], c
    assert scroll <= width
