"""The Monte Carlo figures of ``study.md``: no empty panel, log axes over decades, readable ticks, diverged runs
marked."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pytest

from fjdsc.study.summary import HEADLINES, distributions_figure, scatter_figure


def _rows(n: int = 60, diverged: int = 5, seed: int = 3) -> list[dict]:
    """Study rows (two joints) whose peak torque spans 1.6e3-5.5e5 N.m, as the paper arm's Monte Carlo does."""
    rng = np.random.default_rng(seed)
    rows = []
    for i in range(n):
        torque = float(np.exp(rng.uniform(np.log(1.6e3), np.log(5.5e5))))
        row = {"index": i, "status": "diverged" if i < diverged else "ok", "stiffness": float(rng.uniform(50, 150)),
               "cost_s": float(rng.uniform(0.5, 0.9)), "wall_time_s": float(rng.uniform(0.05, 0.09)),
               "solver.steps": int(rng.integers(4000, 8000))}
        for j in range(2):
            row[f"max_abs_error[{j}]"] = float(rng.uniform(0.1, 0.2)) * (30.0 if i < diverged else 1.0)
            row[f"steady_max_abs_error[{j}]"] = float(rng.uniform(0.005, 0.02))
            row[f"rms_error[{j}]"] = float(rng.uniform(0.01, 0.03))
            row[f"max_abs_torque[{j}]"] = torque / (j + 1)
        rows.append(row)
    return rows


def _overlaps(fig) -> list[tuple[str, str]]:
    """Pairs of tick labels of one axis whose drawn boxes overlap."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    pairs = []
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            labels = axis.get_ticklabels() + axis.get_ticklabels(minor=True)
            boxes = [(t.get_text(), t.get_window_extent(renderer)) for t in labels if t.get_visible() and t.get_text()]
            for k, (a, box_a) in enumerate(boxes):
                pairs += [(a, b) for b, box_b in boxes[k + 1:] if box_a.overlaps(box_b)]
    return pairs


def test_distributions_have_no_empty_panel_a_log_axis_over_decades_and_readable_ticks():
    """One panel per headline figure, each with bars; peak |u| over 1.6e3-5.5e5 N.m on a log axis, figures within a
    decade on linear ones; no two tick labels of an axis overlap."""
    fig = distributions_figure(_rows())
    try:
        assert len(fig.axes) == len(HEADLINES)
        assert all(ax.patches for ax in fig.axes)  # no empty panel
        scales = {ax.get_title(): ax.get_xscale() for ax in fig.axes}
        assert scales["peak |u| [N.m]"] == "log" and scales["solver steps"] == "linear"
        assert _overlaps(fig) == []
    finally:
        plt.close(fig)


def test_scatter_marks_the_diverged_runs():
    """The scatter draws diverged runs apart from the finished ones and names both with their counts."""
    fig = scatter_figure(_rows(), ["stiffness"])
    try:
        ax = fig.axes[0]
        sizes = sorted(len(c.get_offsets()) for c in ax.collections)
        assert sizes == [5, 55]
        labels = [t.get_text() for t in ax.get_legend().get_texts()]
        assert labels == ["finished (55)", "diverged (5)"]
        assert ax.get_yscale() == "log"  # diverged runs' 30x errors beside the others'
        assert _overlaps(fig) == []
    finally:
        plt.close(fig)


@pytest.mark.parametrize("missing", ["cost_s", "solver.steps"])
def test_a_figure_without_values_gets_no_panel(missing):
    """A headline figure no row has is left out rather than drawn as an empty panel."""
    rows = _rows()
    for r in rows:
        r.pop(missing)
    fig = distributions_figure(rows)
    try:
        assert len(fig.axes) == len(HEADLINES) - 1 and all(ax.patches for ax in fig.axes)
    finally:
        plt.close(fig)
