"""Figures show their data: no legend, inset or note over a curve, steady errors that fill their axis, units per joint.

Checked on the figures ``plots.plot_run`` writes for a run folder and on every
figure of the report, drawn from real runs of the paper's experiments. The
checks work in display coordinates: each plotted sample inside its axes must
lie outside every legend, inset and text box of the figure.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402

from fjdsc.paper import figures  # noqa: E402
from fjdsc.paper.reproduce import paper_configs, run_experiments  # noqa: E402
from fjdsc.runs import plots  # noqa: E402
from fjdsc.simulation.result import Result, SolverStats  # noqa: E402

#: Share of its y axis the steady error must span at least.
STEADY_FILL = 0.5
#: Seconds simulated for the report figures: long enough for a 1 s steady window after the first second.
RUN_S = 2.5


# -- the checks -------------------------------------------------------------------------
def _covers(fig, renderer) -> list[tuple[str, object]]:
    """Every box drawn over the panels: legends (of axes and figure), inset axes and texts inside axes."""
    out = [("figure legend", leg.get_window_extent(renderer)) for leg in fig.legends]
    for ax in fig.axes:
        if ax.get_legend() is not None:
            out.append((f"legend of {ax.get_title()!r}", ax.get_legend().get_window_extent(renderer)))
        out += [(f"inset of {ax.get_title()!r}", child.get_window_extent(renderer)) for child in ax.child_axes]
        out += [(f"text {t.get_text()!r}", t.get_window_extent(renderer)) for t in ax.texts if t.get_text()]
    return out


def _visible_points(ax) -> np.ndarray:
    """Display coordinates of every finite sample of every line of ax that lies inside ax."""
    pts = [line.get_xydata() for line in ax.get_lines() if line.get_visible()]
    if not pts:
        return np.zeros((0, 2))
    xy = np.vstack(pts)
    xy = ax.transData.transform(xy[np.all(np.isfinite(xy), axis=1)])
    box = ax.get_window_extent()
    inside = (xy[:, 0] >= box.x0) & (xy[:, 0] <= box.x1) & (xy[:, 1] >= box.y0) & (xy[:, 1] <= box.y1)
    return xy[inside]


def hidden_data(fig) -> list[str]:
    """What covers plotted data in fig: one line per (cover, axes) pair with a sample under the cover."""
    canvas = FigureCanvasAgg(fig)  # a closed figure has lost its canvas
    canvas.draw()
    renderer = canvas.get_renderer()
    problems = []
    covers = _covers(fig, renderer)
    for ax in fig.axes:
        if not ax.get_visible() or ax in {c for a in fig.axes for c in a.child_axes}:
            continue
        xy = _visible_points(ax)
        for name, box in covers:
            under = (xy[:, 0] > box.x0) & (xy[:, 0] < box.x1) & (xy[:, 1] > box.y0) & (xy[:, 1] < box.y1)
            if np.any(under):
                problems.append(f"{name} covers {int(np.sum(under))} samples of {ax.get_title()!r}")
    return problems


def steady_fill(fig) -> list[float]:
    """For each steady-window axes (gid ``steady-window``): the share of its y range its data span."""
    shares = []
    for ax in fig.axes:
        if ax.get_gid() != "steady-window":
            continue
        lo, hi = ax.get_xlim()
        ys = [line.get_ydata()[(line.get_xdata() >= lo) & (line.get_xdata() <= hi)] for line in ax.get_lines()]
        y = np.concatenate(ys)
        bottom, top = ax.get_ylim()
        shares.append(float((np.max(y) - np.min(y)) / (top - bottom)))
    return shares


@pytest.fixture
def drawn(monkeypatch):
    """Every matplotlib figure ``plots`` and ``report.figures`` save, kept after saving."""
    kept = []
    save, png = plots.save_figure, figures.png_bytes
    monkeypatch.setattr(plots, "save_figure", lambda fig, path: (kept.append(fig), save(fig, path))[1])
    monkeypatch.setattr(figures, "png_bytes", lambda fig: (kept.append(fig), png(fig))[1])
    return kept


def test_the_checks_can_fail():
    """A legend on a curve, an inset over it and a steady error at 10 % of its axis are all caught."""
    fig, ax = plt.subplots()
    t = np.linspace(0, 1, 200)
    ax.plot(t, np.zeros_like(t), label="flat")
    ax.legend(loc="center")
    ax.set_gid("steady-window")
    ax.set_ylim(-5, 5)
    assert hidden_data(fig) and steady_fill(fig)[0] < 0.01
    fig, ax = plt.subplots()
    ax.plot(t, t)
    ax.inset_axes([0.4, 0.4, 0.2, 0.2])
    assert any("inset" in p for p in hidden_data(fig))
    plt.close("all")


# -- plots.plot_run ----------------------------------------------------------------------
def synthetic_result(n: int = 2, duration: float = 5.0) -> Result:
    """A run with a start-up error pulse, a small steady sinusoidal error and an early torque burst."""
    t = np.linspace(0.0, duration, int(duration * 200) + 1)
    q_d = np.sin(2 * np.pi * t)[:, None] * np.ones(n)
    e = (-0.17 * np.exp(-(((t - 0.03) / 0.02) ** 2)) + 0.01 * np.sin(2 * np.pi * t + 0.3))[:, None] * np.ones(n)
    u = (60 * np.sin(2 * np.pi * t) + 1e4 * np.exp(-(((t - 0.03) / 0.005) ** 2)))[:, None] * np.ones(n)
    zeros = np.zeros((len(t), n))
    return Result(
        joint_names=tuple(f"j{k + 1}" for k in range(n)),
        t=t, q_d=q_d, dq_d=zeros, q=q_d + e, dq=zeros, q_m=q_d + e, dq_m=zeros, u=u,
        spring_torque=0.9 * u, tau_ext=zeros, controller_state=np.zeros((len(t), 1)), theta_hat=np.zeros((len(t), 1)),
        peak_abs_torque=np.max(np.abs(u), axis=0), stats=SolverStats("BDF"),
    )


@pytest.mark.parametrize("n", [2, 6])
def test_run_plots_hide_no_data_and_fill_the_steady_window(n, tmp_path, drawn):
    """tracking.png, error.png, torque.png: nothing over a curve; steady errors span ≥ 50 % of their axis."""
    paths = plots.plot_run(synthetic_result(n), tmp_path, title="synthetic")
    assert [p.name for p in paths] == ["tracking.png", "error.png", "torque.png"]
    assert all(p.read_bytes().startswith(b"\x89PNG") for p in paths)
    for fig in drawn:
        assert hidden_data(fig) == []
    shares = steady_fill(drawn[1])
    assert len(shares) == n and min(shares) >= STEADY_FILL, shares


def test_run_plots_label_each_joint_in_its_units(tmp_path, drawn):
    """A prismatic joint is labelled in m and N, a revolute one in rad and N·m, given as pairs or as kinds."""
    for units in ([("rad", "N.m"), ("m", "N")], ["revolute", "prismatic"]):
        drawn.clear()
        plots.plot_run(synthetic_result(2), tmp_path, title="mixed", units=units)
        tracking, error, torque = drawn
        assert [ax.get_ylabel() for ax in tracking.axes] == ["q1 [rad]", "q2 [m]"]
        assert [error.axes[k].get_ylabel() for k in (0, 2)] == ["e1 [rad]", "e2 [m]"]
        assert [ax.get_ylabel() for ax in torque.axes] == ["joint 1 [N·m]", "joint 2 [N]"]
        assert "N·m" in torque.axes[0].get_title(loc="right") and " N near" in torque.axes[1].get_title(loc="right")
    drawn.clear()
    plots.plot_run(synthetic_result(2), tmp_path, title="revolute")
    assert [ax.get_ylabel() for ax in drawn[0].axes] == ["q1 [rad]", "q2 [rad]"]


@pytest.mark.parametrize("units", [[("rad", "N.m")], ["revolute", "helical"]])
def test_bad_joint_units_are_refused(units, tmp_path):
    """A units list of the wrong length or with an unknown kind is refused, naming what was wrong."""
    with pytest.raises(ValueError, match="joint units"):
        plots.plot_run(synthetic_result(2), tmp_path, units=units)


# -- the report's figures, from real runs -----------------------------------------------
@pytest.fixture(scope="module")
def records(tmp_path_factory):
    """The paper's baseline and initial_50 runs, RUN_S seconds each."""
    configs = [c for c in paper_configs() if c.stem in ("baseline", "initial_50")]
    return run_experiments(configs, tmp_path_factory.mktemp("plots"), RUN_S)


def test_report_figures_hide_no_data_and_fill_the_steady_window(records, drawn):
    """Every report figure: no legend, inset or note over a curve; each steady-window panel ≥ 50 % filled."""
    base, other = records
    figures.figure2(base)
    figures.error_comparison("fig3", "t", "c", [(base, "$e_j$: baseline"), (other, "$e_j$: 50 %")])
    figures.torque_figure(base)
    figures.torque_start_all(records)
    figures.theta_hat_figure(base)
    figures.theta_error_all(records)
    figures.lyapunov_figure(records, base)
    assert len(drawn) == 7
    for fig in drawn:
        assert hidden_data(fig) == [], fig.texts or fig.legends
    for fig in drawn[:2]:
        shares = steady_fill(fig)
        assert len(shares) == base.result.n and min(shares) >= STEADY_FILL, shares
