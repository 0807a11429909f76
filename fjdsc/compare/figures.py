"""The figures of ``fjdsc compare``: per joint, the tracking error and the motor torque of every controller."""

from __future__ import annotations

from pathlib import Path

from fjdsc._extras import require

matplotlib = require("plots", "matplotlib", "fjdsc compare's figures")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from fjdsc.runs.plots import heading  # noqa: E402
from fjdsc.simulation.result import Result  # noqa: E402

#: Okabe and Ito's colour-blind-safe qualitative palette (black last), one colour per controller.
PALETTE = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442", "#000000")
#: Line styles cycled beside the colours, so that two lines differ in more than their hue.
LINESTYLES = ("-", "--", "-.", ":", (0, (5, 1)), (0, (3, 1, 1, 1, 1, 1)), (0, (1, 1)), (0, (8, 2, 2, 2)))
#: A controller whose max |e| exceeds this multiple of the median controller's is drawn off the error axis.
OFF_SCALE = 10.0


def style(i: int) -> dict:
    """Colour and line style of the i-th controller."""
    return {"color": PALETTE[i % len(PALETTE)], "linestyle": LINESTYLES[i % len(LINESTYLES)]}


def error_limit(peaks: dict[str, float], diverged: set[str]) -> tuple[float, set[str]]:
    """The error axis's half-range [rad] and the controllers it leaves off scale.

    The axis spans the controllers that did not diverge and whose max |e| is within ``OFF_SCALE`` times the
    median of those; the others (a diverged run, one controller's 3 rad beside 0.1 rad) are clipped, so that
    they do not flatten the rest to a line on zero. With no such controller, every one is on scale.

    Args:
        peaks: max |e_j| over the run per controller [rad] (NaN for an empty run).
        diverged: the controllers whose run diverged.
    """
    finite = {k: v for k, v in peaks.items() if np.isfinite(v)}
    calm = [v for k, v in finite.items() if k not in diverged]
    ceiling = OFF_SCALE * float(np.median(calm)) if calm else np.inf
    top = max((v for k, v in finite.items() if (k not in diverged or not calm) and v <= ceiling), default=0.0)
    return (1.1 * top if top > 0 else 1.0), {k for k, v in peaks.items() if not np.isnan(v) and v > top}


def joint_title(title: str, joint: str) -> str:
    """ "baseline: joint1", "ur5: joint shoulder_pan" (the word "joint" once)."""
    return f"{title}: {joint}" if "joint" in joint.lower() else f"{title}: joint {joint}"


def joint_figure(results: dict[str, Result], j: int, title: str):
    """The figure of joint j: e(t) on a robust linear axis (off-scale controllers clipped and said so in the
    legend), u(t) on a symmetric-log axis, one colour and line style per controller."""
    fig, (ax_e, ax_u) = plt.subplots(2, 1, figsize=(9.5, 7), sharex=True, layout="constrained")
    peaks = {k: float(np.nanmax(np.abs(r.error[:, j]))) if len(r.t) else float("nan") for k, r in results.items()}
    limit, off = error_limit(peaks, {k for k, r in results.items() if r.diverged})
    for i, (kind, r) in enumerate(results.items()):
        notes = (["diverged"] if r.diverged else []) + (
            [f"off scale, max |e| {peaks[kind]:.3g} rad"] if kind in off else []
        )
        label = kind + (f" ({', '.join(notes)})" if notes else "")
        ax_e.plot(r.t, np.clip(r.error[:, j], -limit, limit), lw=1.1, label=label, **style(i))
        ax_u.plot(r.t, r.u[:, j], lw=1.1, label=label, **style(i))
    ax_e.set_ylim(-limit, limit)
    scale = max((float(np.nanmax(np.abs(r.u[:, j]))) for r in results.values() if len(r.t)), default=1.0)
    # a power of ten as the linear range, so its tick labels get a decade of room and do not collide
    ax_u.set_yscale("symlog", linthresh=10.0 ** np.floor(np.log10(max(1e-3 * scale, 1e-6))))
    ax_e.set(ylabel="e = q − q_d [rad]" + (" (clipped)" if off else ""))
    ax_u.set(ylabel="u [N.m] (symlog)", xlabel="time t [s]")
    for ax in (ax_e, ax_u):
        ax.grid(True, alpha=0.3)
    heading(fig, joint_title(title, results[next(iter(results))].joint_names[j]), legend_from=ax_e, ncol=2)
    for text in (fig.legends[0].get_texts() if fig.legends else []):
        text.set_fontsize("small")  # long "off scale" entries stay inside the figure
    return fig


def write_figures(folder: Path, results: dict[str, Result], title: str) -> list[Path]:
    """``joint_<j>.png`` per joint (``joint_figure``). Returns the files written."""
    folder.mkdir(parents=True, exist_ok=True)
    first = next(iter(results.values()))
    written = []
    for j in range(len(first.joint_names)):
        fig = joint_figure(results, j, title)
        path = folder / f"joint_{j + 1}.png"
        fig.savefig(path, dpi=90)
        plt.close(fig)
        written.append(path)
    return written
