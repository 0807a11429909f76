"""report.html read in a browser: the claims table's verdict column and the figures' size, measured in chromium."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from fjdsc.paper.claims import CLAIMS, ClaimResult
from fjdsc.paper.content import _claims
from fjdsc.paper.criteria import Outcome, Verdict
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
    page.write_text(render_html(Document("claims", [_claims(SimpleNamespace(claims=results))])), encoding="utf-8")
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
    assert _claims(SimpleNamespace(claims=[])).blocks[-1].headers[VERDICT_COLUMN - 1] == "verdict"
    for c in cells:
        assert c["lines"] == 1, c
        assert c["width"] >= c["one_line"], c
    assert scroll <= width


#: Narrowest a figure's panel may be drawn on the page at the narrowest window [px].
MIN_PANEL_PX = 350


def _burst_evidence():
    """Four 20 s linearised runs (the paper's two and their projected twins), as the bursts section gets them."""
    from fjdsc.analysis.linearised import ModeTrack
    from fjdsc.paper.bursts import BurstEvidence, BurstRun

    t = np.arange(0, 20.0 + 1e-9, 0.01)
    names = ["q_1", "q_2", "dq_1", "dq_2"]
    part = np.tile([0.1, 0.5, 0.1, 0.3], (len(t), 1))
    starts = np.arange(0, 20.0, 0.1)
    runs = {}
    for name in ("baseline", "disturbance", "bounded/baseline", "bounded/disturbance"):
        track = ModeTrack(t, np.zeros((len(t), 4), complex), 60 * np.sin(2 * np.pi * t), np.full(len(t), 120.0),
                          part, names, (30.0, 300.0))
        ones = np.ones((len(t), 2))
        runs[name] = BurstRun(name, t, starts, np.full(len(starts), 80.0), [7.4], False, 20.0, "", ones, ones, track)
    return BurstEvidence(20.0, runs)


def test_burst_figures_give_every_panel_half_the_page(browser, tmp_path):
    """In report.html at 1000 px every burst figure is drawn at ≥ 60 % of its pixel size and each of its panels at
    least MIN_PANEL_PX wide (the panels' share of the figure from matplotlib, the figure's width from chromium)."""
    import matplotlib.pyplot as plt

    from fjdsc.paper.sections.bursts import burst_run_figure, bursts_section

    ev = _burst_evidence()
    shares = {}
    for r in ev.runs.values():
        fig = burst_run_figure(r)
        fig.canvas.draw()
        shares[r.name] = min(ax.get_position().width for ax in fig.axes)
        plt.close(fig)
    page_file = tmp_path / "bursts.html"
    page_file.write_text(render_html(Document("bursts", [bursts_section(ev)])), encoding="utf-8")
    page = browser.new_page(viewport={"width": min(WIDTHS), "height": 900})
    try:
        page.goto(page_file.resolve().as_uri())
        imgs = page.evaluate("""() => [...document.querySelectorAll('#bursts figure img')].map(i => ({
            alt: i.alt, width: i.getBoundingClientRect().width, natural: i.naturalWidth}))""")
    finally:
        page.close()
    assert len(imgs) == len(ev.runs)
    for img, (name, share) in zip(imgs, shares.items()):
        assert name in img["alt"]
        assert img["width"] >= 0.6 * img["natural"], img
        assert share * img["width"] >= MIN_PANEL_PX, (name, share, img)
