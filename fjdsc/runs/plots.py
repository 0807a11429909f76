"""PNG plots of a run: tracking and error per link (as the paper's Figure 2), and torques.

Legends sit outside the axes (one per figure, above the panels) and notes go in
panel titles, so nothing is drawn over the data. The error plot gives each
joint a second panel scaled to the steady window, where the steady error
fills the axis instead of a tenth of it beside the start-up transient.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from fjdsc._extras import require

matplotlib = require("plots", "matplotlib", "the figures of a run (--no-plots skips them)")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from fjdsc.simulation.result import Result  # noqa: E402

#: (position unit, effort unit) of each joint kind.
KIND_UNITS = {"revolute": ("rad", "N·m"), "continuous": ("rad", "N·m"), "prismatic": ("m", "N")}
REVOLUTE = KIND_UNITS["revolute"]
#: Length of the final window over which the steady error is shown [s] (as ``compute_metrics``).
STEADY_WINDOW_S = 1.0

JointUnits = Sequence[tuple[str, str] | str]


def joint_units(units: JointUnits | None, n: int) -> list[tuple[str, str]]:
    """(position, effort) units per joint, for display.

    Args:
        units: per joint a (position, effort) pair such as ``("m", "N")``, or a joint kind
            (``"revolute"``, ``"continuous"``, ``"prismatic"``); None for n revolute joints.
        n: number of joints.

    Raises:
        ValueError: a list of the wrong length, or an unknown kind.
    """
    if units is None:
        return [REVOLUTE] * n
    if len(units) != n:
        raise ValueError(f"joint units: {len(units)} entries for {n} joints")
    out = []
    for j, u in enumerate(units):
        if isinstance(u, str):
            if u not in KIND_UNITS:
                raise ValueError(f"joint units: joint {j + 1} has kind {u!r}; expected one of {sorted(KIND_UNITS)}")
            u = KIND_UNITS[u]
        position, effort = u
        out.append((position, effort.replace("N.m", "N·m")))
    return out


def heading(fig, title: str, legend_from=None, ncol: int = 4) -> None:
    """The figure's title, and one legend for all its panels right under it, above the panels.

    The legend carries the title (a figure legend placed "outside upper center" would sit on
    a suptitle); with constrained layout neither covers a panel.

    Args:
        fig: a figure with constrained layout.
        title: the figure's title.
        legend_from: the axes whose labelled lines make the legend, or None for a title only.
        ncol: most legend entries per row.
    """
    handles, labels = legend_from.get_legend_handles_labels() if legend_from is not None else ([], [])
    if not handles:
        fig.suptitle(title)
        return
    fig.legend(handles, labels, loc="outside upper center", ncol=min(len(handles), ncol), frameon=False,
               title=title, title_fontsize="large")


def steady_window(t: np.ndarray, window: float = STEADY_WINDOW_S) -> tuple[np.ndarray, str]:
    """Mask of the steady window and its name: the last ``window`` s, or the second half of a shorter run.

    Args:
        t: sample times [s].
        window: length of the window [s]; runs shorter than two windows get their second half.
    """
    span = float(t[-1] - t[0]) if len(t) else 0.0
    if span >= 2 * window:
        return t >= t[-1] - window, f"last {window:g} s"
    return t >= t[0] + span / 2, f"second half ({span / 2:.3g} s)"


def joint_axes(n: int, ylabels: Sequence[str], cols: int | None = None):
    """A figure with one axis per joint (stacked in columns of at most four), or one row of ``cols`` per joint.

    Args:
        n: joints.
        ylabels: y label of each joint.
        cols: panels per joint, side by side (one row per joint); None to stack the joints in columns.

    Returns:
        (figure, axes) with axes of shape (n,) or (n, cols).
    """
    per_joint = cols is not None
    cols = cols if cols is not None else (1 if n <= 4 else 2)
    rows = n if per_joint else int(np.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(7 * cols, 2.2 * rows + 1.2), squeeze=False, layout="constrained",
                             sharex="col" if per_joint else True)
    flat = axes.ravel()
    for ax in flat[n * (cols if per_joint else 1):]:
        ax.set_visible(False)
    for ax in flat:
        ax.grid(True, alpha=0.3)
    for j in range(n):
        (axes[j, 0] if per_joint else flat[j]).set_ylabel(ylabels[j])
    for ax in axes[-1]:
        ax.set_xlabel("time t [s]")
    return (fig, axes) if per_joint else (fig, flat[:n])


def plot_run(result: Result, out_dir: Path, title: str = "", units: JointUnits | None = None) -> list[Path]:
    """Write ``tracking.png``, ``error.png`` and ``torque.png`` into out_dir; return their paths.

    Args:
        result: the run.
        out_dir: folder to write to.
        title: prefix of each figure's title (the experiment's name).
        units: per joint a (position, effort) pair (``("rad", "N.m")``, ``("m", "N")``) or a joint
            kind (``"revolute"``, ``"prismatic"``); None for all revolute.
    """
    n, t = result.n, result.t
    pairs = joint_units(units, n)
    paths = []

    fig, axes = joint_axes(n, [f"q{j + 1} [{p}]" for j, (p, _) in enumerate(pairs)])
    for j, ax in enumerate(axes):
        ax.plot(t, result.q_d[:, j], "k--", lw=1.2, label="ideal $q_d$")
        ax.plot(t, result.q[:, j], "C0", lw=1.0, label="tracked $q$")
    heading(fig, f"{title}: ideal and tracked link trajectories", axes[0])
    paths.append(save_figure(fig, out_dir / "tracking.png"))

    steady, which = steady_window(t)
    fig, axes = joint_axes(n, [f"e{j + 1} [{p}]" for j, (p, _) in enumerate(pairs)], cols=2)
    heading(fig, f"{title}: tracking error e = q − q_d")
    for j in range(n):
        axes[j, 0].plot(t, result.error[:, j], "C3", lw=1.0)
        axes[j, 1].plot(t[steady], result.error[steady, j], "C3", lw=1.0)
        axes[j, 1].set_gid("steady-window")
        peak = np.max(np.abs(result.error[steady, j]))
        axes[j, 1].set_title(f"joint {j + 1}, {which}: max |e| = {peak:.3g} {pairs[j][0]}", fontsize=9)
    axes[0, 0].set_title("whole run", fontsize=9)
    paths.append(save_figure(fig, out_dir / "error.png"))

    word = "torque" if all(e == "N·m" for _, e in pairs) else "effort"
    fig, axes = joint_axes(n, [f"joint {j + 1} [{e}]" for j, (_, e) in enumerate(pairs)])
    later = t >= t[0] + 0.2 * (t[-1] - t[0])  # the scale of the run after its start-up transient
    for j, ax in enumerate(axes):
        ax.plot(t, result.u[:, j], "C2", lw=1.0, label="motor u")
        ax.plot(t, result.spring_torque[:, j], "C1", lw=1.0, label="spring K(q_m − q)")
        scale = 1.3 * max(np.max(np.abs(result.u[later, j])), np.max(np.abs(result.spring_torque[later, j])), 1e-9)
        peak = int(np.argmax(np.abs(result.u[:, j])))
        if np.abs(result.u[peak, j]) > scale:
            ax.set_ylim(-scale, scale)
            ax.set_title(f"peak |u| = {result.peak_abs_torque[j]:.4g} {pairs[j][1]} near t = {t[peak]:.3g} s "
                         "(off scale)", fontsize=8, loc="right")
    heading(fig, f"{title}: motor {word} u and spring {word} K(q_m − q)", axes[0])
    paths.append(save_figure(fig, out_dir / "torque.png"))
    return paths


def save_figure(fig, path: Path) -> Path:
    """Write a figure as PNG at 110 dpi and close it; returns the path."""
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
