"""``fjdsc.paper.sections.bursts`` read in a browser: every burst figure's panels keep half the page."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from fjdsc.analysis.linearised import ModeTrack
from fjdsc.paper.bursts import BurstEvidence, BurstRun
from fjdsc.paper.sections.bursts import burst_run_figure, bursts_section
from fjdsc.report.document import Document
from fjdsc.report.render import render_html

#: The narrowest window the report must read at [px].
NARROWEST_PX = 1000
#: Narrowest a figure's panel may be drawn on the page at the narrowest window [px].
MIN_PANEL_PX = 350


def _burst_evidence():
    """Four 20 s linearised runs (the paper's two and their projected twins), as the bursts section gets them."""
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
    ev = _burst_evidence()
    shares = {}
    for r in ev.runs.values():
        fig = burst_run_figure(r)
        fig.canvas.draw()
        shares[r.name] = min(ax.get_position().width for ax in fig.axes)
        plt.close(fig)
    page_file = tmp_path / "bursts.html"
    page_file.write_text(render_html(Document("bursts", [bursts_section(ev)])), encoding="utf-8")
    page = browser.new_page(viewport={"width": NARROWEST_PX, "height": 900})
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
