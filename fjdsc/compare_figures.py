"""The figures of ``fjdsc compare``: per joint, the tracking error and the motor torque of every controller."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .plots import heading  # noqa: E402
from .result import Result  # noqa: E402


def write_figures(folder: Path, results: dict[str, Result], title: str) -> list[Path]:
    """``joint_<j>.png`` per joint: e(t) on one axis, u(t) on the other, one line per controller.

    The torque axis is symmetric-log, so that a diverging controller's torque does not flatten
    the others'. Returns the files written.
    """
    folder.mkdir(parents=True, exist_ok=True)
    first = next(iter(results.values()))
    written = []
    for j, joint in enumerate(first.joint_names):
        fig, (ax_e, ax_u) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True, layout="constrained")
        for kind, r in results.items():
            label = kind + (" (diverged)" if r.diverged else "")
            ax_e.plot(r.t, r.error[:, j], lw=1.0, label=label)
            ax_u.plot(r.t, r.u[:, j], lw=1.0, label=label)
        scale = max((float(np.nanmax(np.abs(r.u[:, j]))) for r in results.values() if len(r.t)), default=1.0)
        # a power of ten as the linear range, so its tick labels get a decade of room and do not collide
        ax_u.set_yscale("symlog", linthresh=10.0 ** np.floor(np.log10(max(1e-3 * scale, 1e-6))))
        ax_e.set(ylabel="e = q − q_d [rad]")
        ax_u.set(ylabel="u [N.m] (symlog)", xlabel="time t [s]")
        for ax in (ax_e, ax_u):
            ax.grid(True, alpha=0.3)
        heading(fig, f"{title}: joint {joint}", legend_from=ax_e, ncol=3)  # the legend above the panels
        path = folder / f"joint_{j + 1}.png"
        fig.savefig(path, dpi=90)
        plt.close(fig)
        written.append(path)
    return written
