"""PNG plots of a run: tracking and error per link (as the paper's Figure 2), and torques."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .result import Result  # noqa: E402


def joint_axes(n: int, title: str, ylabel: str):
    """A figure with one axis per joint, stacked in columns of at most four."""
    cols = 1 if n <= 4 else 2
    rows = int(np.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(7 * cols, 2.2 * rows + 0.8), sharex=True, squeeze=False)
    fig.suptitle(title)
    flat = axes.ravel()
    for ax in flat[n:]:
        ax.set_visible(False)
    for j in range(n):
        flat[j].set_ylabel(ylabel.format(j=j + 1))
        flat[j].grid(True, alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("time t [s]")
    return fig, flat[:n]


def plot_run(result: Result, out_dir: Path, title: str = "") -> list[Path]:
    """Write ``tracking.png``, ``error.png`` and ``torque.png`` into out_dir; return their paths."""
    n, t = result.n, result.t
    paths = []

    fig, axes = joint_axes(n, f"{title}: ideal and tracked link trajectories", "q{j} [rad]")
    for j, ax in enumerate(axes):
        ax.plot(t, result.q_d[:, j], "k--", lw=1.2, label="ideal $q_d$")
        ax.plot(t, result.q[:, j], "C0", lw=1.0, label="tracked $q$")
    axes[0].legend(loc="upper right")
    paths.append(_save(fig, out_dir / "tracking.png"))

    fig, axes = joint_axes(n, f"{title}: tracking error e = q − q_d", "e{j} [rad]")
    for j, ax in enumerate(axes):
        ax.plot(t, result.error[:, j], "C3", lw=1.0)
    paths.append(_save(fig, out_dir / "error.png"))

    fig, axes = joint_axes(n, f"{title}: motor torque u and spring torque K(q_m − q)", "joint {j} [N·m]")
    later = t >= t[0] + 0.2 * (t[-1] - t[0])  # the scale of the run after its start-up transient
    for j, ax in enumerate(axes):
        ax.plot(t, result.u[:, j], "C2", lw=1.0, label="motor u")
        ax.plot(t, result.spring_torque[:, j], "C1", lw=1.0, label="spring K(q_m − q)")
        scale = 1.3 * max(np.max(np.abs(result.u[later, j])), np.max(np.abs(result.spring_torque[later, j])), 1e-9)
        peak = int(np.argmax(np.abs(result.u[:, j])))
        if np.abs(result.u[peak, j]) > scale:
            ax.set_ylim(-scale, scale)
            ax.text(0.99, 0.04, f"peak |u| = {result.peak_abs_torque[j]:.4g} N·m near t = {t[peak]:.3g} s (off scale)",
                    transform=ax.transAxes, ha="right", fontsize=8)
    axes[0].legend(loc="best")
    paths.append(_save(fig, out_dir / "torque.png"))
    return paths


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
