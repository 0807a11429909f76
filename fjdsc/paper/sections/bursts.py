"""The report's section on the motor-torque bursts: a figure of the growing mode against time, and tables."""

from __future__ import annotations

from fjdsc._extras import require

matplotlib = require("plots", "matplotlib", "fjdsc reproduce's figures")
matplotlib.use("Agg")
import numpy as np  # noqa: E402

from fjdsc.paper.bursts import BURST_FACTOR, SETTLE_S, WINDOW_S, BurstEvidence, BurstRun  # noqa: E402
from fjdsc.paper.figures import panels, png_bytes  # noqa: E402
from fjdsc.report.document import Figure, Paragraph, Section, Table  # noqa: E402

#: Panels per row of a burst figure: two, so that each panel keeps half the page's width.
PANEL_COLUMNS = 2


def burst_run_figure(r: BurstRun):
    """One linearised run's figure, 2 x 2 panels: growth rate of the 30-300 Hz mode, peak |u| per window, Ĵ/J and
    K̂⁻¹/K⁻¹, bursts marked. A matplotlib figure (``burst_figures`` makes the report's PNGs)."""
    fig, axes = panels(2, PANEL_COLUMNS, height=2.8)
    ax = axes.ravel()
    tr = r.track
    if tr is None:
        raise ValueError(f"run {r.name}: not linearised, no growth rate to draw")
    ax[0].plot(tr.t, tr.growth, "C0", lw=0.6)
    ax[0].axhline(0.0, color="k", lw=0.8)
    ax[0].set(title=f"growth max Re λ, {tr.band[0]:g}-{tr.band[1]:g} Hz mode", ylabel="[1/s]")
    ax[1].semilogy(r.window_start + WINDOW_S / 2, np.maximum(r.window_peak, 1e-3), "C3", drawstyle="steps-mid")
    ax[1].set(title=f"peak |u| per {WINDOW_S:g} s window", ylabel="[N·m]")
    for j in range(r.J_ratio.shape[1]):
        ax[2].plot(r.t, r.J_ratio[:, j], lw=0.8, label=f"joint {j + 1}")
        ax[3].plot(r.t, r.Kinv_ratio[:, j], lw=0.8, label=f"joint {j + 1}")
    ax[2].axhline(1.0, color="k", lw=0.6, ls="--")
    ax[3].axhline(1.0, color="k", lw=0.6, ls="--")
    ax[2].set(title="Ĵ/J (θ̂4 over the true J)", ylabel="ratio")
    ax[3].set(title="K̂⁻¹/K⁻¹ (θ̂2 over the true K⁻¹)", ylabel="ratio")
    ax[2].legend(loc="best", fontsize="small")
    for a in ax:
        for t0 in r.onsets:
            a.axvline(t0, color="C1", lw=0.9, alpha=0.7)
        a.set_xlabel("time t [s]")
        a.grid(True, alpha=0.3)
    fig.suptitle(r.name)
    return fig


def burst_figures(ev: BurstEvidence) -> list[Figure]:
    """One figure per linearised run (``burst_run_figure``), keyed ``bursts_<name>``."""
    caption = (f"Vertical orange lines: burst windows (peak |u| above {BURST_FACTOR:g} × the median window peak "
               "after the first second). Growth: the largest real part of the closed loop's frozen-time eigenvalues "
               "in the band, linearised along the run (exact Jacobian of the loop graph).")
    return [
        Figure(
            f"bursts_{r.name.replace('/', '_')}",
            f"The growing spring-motor mode and the torque bursts: {r.name}",
            caption,
            png_bytes(burst_run_figure(r)),
        )
        for r in ev.runs.values()
        if r.track is not None and len(r.track.t) > 1
    ]


def _run_rows(ev: BurstEvidence) -> tuple[tuple[str, ...], ...]:
    rows = []
    for r in ev.runs.values():
        onsets = ", ".join(f"{t:.1f}" for t in r.onsets) or "none"
        state = f"diverged at {r.end:.4g} s" if r.diverged else f"reached {r.end:.4g} s"
        g, share = r.growth_after()
        late = r.t >= SETTLE_S if (r.t >= SETTLE_S).any() else np.ones(len(r.t), bool)
        rows.append(
            (
                r.name,
                state,
                onsets,
                f"{r.peak_after():.3g}",
                ", ".join(f"{v:.2f}" for v in np.nanmin(r.J_ratio[late], axis=0)),
                ", ".join(f"{v:.2f}" for v in np.nanmax(r.Kinv_ratio[late], axis=0)),
                "—" if not np.isfinite(g) else f"{g:.3g}",
                "—" if not np.isfinite(share) else f"{100 * share:.0f} %",
            )
        )
    return tuple(rows)


def bursts_section(ev: BurstEvidence | None) -> Section:
    """The section: what was run, the figure, the runs' table, and the reading of the paper's equations."""
    s = Section("bursts", "Torque bursts: the cause, and bounded adaptation")
    s.add(Paragraph(
        "The paper's adaptation laws (eq. 38) have a small leakage (η = 5e-4) and no projection. Run for "
        f"{ev.duration:g} s instead of 5 s, the loop is linearised every 10 ms along its run "
        "(`fjdsc/analysis/linearised.py`: exact Jacobian of plant and controller, eigenvalues, participation "
        "factors by state name), and the paper's runs are repeated with the projection of "
        "`configs/paper/bounded/`. Frozen-time eigenvalues of a time-varying loop are an indicator, not a "
        "proof of stability or instability." if ev is not None else
        "The long runs of the burst analysis were not made."))
    if ev is None:
        return s
    s.add(*burst_figures(ev))
    s.add(Table(
        ("run", "end", "burst windows from [s]", "peak |u| after 1 s [N·m]", "min Ĵ/J after 1 s, per joint",
         "max K̂⁻¹/K⁻¹ after 1 s, per joint", "max growth after 1 s [1/s]", "time with growth > 0"),
        _run_rows(ev),
        f"Runs of {ev.duration:g} s: the paper's loop (with and without the disturbance) and the projected runs.",
    ))
    return s
