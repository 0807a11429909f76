"""The paper's Figures 2-5 remade from fjdsc's runs, and the signals the paper leaves out.

Each function returns a ``document.Figure`` holding PNG bytes (no file is
written here). Every axis carries its unit; the first ``ZOOM_S`` seconds,
where the start-up transient lives, and the steady window the claims are
about get panels of their own, each scaled to its data. Legends sit above the
panels or beside them, notes in panel titles: nothing is drawn over the data.
"""

from __future__ import annotations

import io
from collections.abc import Sequence

from fjdsc._extras import require

matplotlib = require("plots", "matplotlib", "fjdsc reproduce's figures")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from fjdsc.paper.criteria import PAPER_LEVEL, STEADY_WINDOW_S  # noqa: E402
from fjdsc.paper.runs import RunRecord  # noqa: E402
from fjdsc.report.document import Figure  # noqa: E402
from fjdsc.runs.plots import heading, steady_window  # noqa: E402

#: Length of the zoomed start-up window [s].
ZOOM_S = 0.2
_DPI = 100


def png_bytes(fig) -> bytes:
    """The figure as PNG bytes, without the software stamp (so identical runs give identical bytes)."""
    buf = io.BytesIO()
    if fig.get_layout_engine() is None:
        fig.tight_layout()
    fig.savefig(buf, format="png", dpi=_DPI, metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()


def _zoom(t: np.ndarray) -> np.ndarray:
    return t <= ZOOM_S + 1e-12


def panels(rows: int, cols: int, height: float = 2.5):
    """rows x cols axes on a constrained-layout figure (legends and titles kept off the panels)."""
    return plt.subplots(rows, cols, figsize=(5.2 * cols, height * rows + 1.0), squeeze=False, layout="constrained")


def _steady_title(run: RunRecord, j: int, which: str, errors: Sequence[np.ndarray]) -> str:
    """Title of a steady-window panel: its window and the largest |e| in it as % of A_j."""
    peak = max(float(np.max(np.abs(e))) for e in errors) / run.amplitude[j]
    return f"link {j + 1}, {which}: max |e| = {100 * peak:.2g} % of A"


def figure2(run: RunRecord) -> Figure:
    """Figure 2 (a-d): ideal and tracked trajectory of each link, then its error, its first ``ZOOM_S`` s and its
    steady window."""
    r, n = run.result, run.result.n
    fig, axes = panels(4, n)
    letters = "abcdefghijklmnop"
    z = _zoom(r.t)
    steady, which = steady_window(r.t, STEADY_WINDOW_S)
    for j in range(n):
        ax = axes[0, j]
        ax.plot(r.t, r.q_d[:, j], "k--", lw=1.3, label="ideal $q_{jd}$")
        ax.plot(r.t, r.q[:, j], "C0", lw=1.0, label="tracked $q_j$")
        ax.set(title=f"({letters[j]}) link {j + 1}: ideal and tracked", ylabel=f"$q_{j + 1}$ [rad]")
        label = f"$e_{j + 1}$ [rad]"
        axes[1, j].plot(r.t, r.error[:, j], "C3", lw=1.0)
        axes[1, j].set(title=f"({letters[n + j]}) link {j + 1}: error $e_{j + 1} = q_{j + 1} - q_{{{j + 1}d}}$",
                       ylabel=label)
        axes[2, j].plot(r.t[z], r.error[z, j], "C3", lw=1.0)
        axes[2, j].set(title=f"link {j + 1}: error, first {ZOOM_S:g} s", ylabel=label)
        axes[3, j].plot(r.t[steady], r.error[steady, j], "C3", lw=1.0)
        axes[3, j].set(title=_steady_title(run, j, which, [r.error[steady, j]]), ylabel=label)
        axes[3, j].set_gid("steady-window")
        for a in axes[:, j]:
            a.set_xlabel("time t [s]")
            a.grid(True, alpha=0.3)
    heading(fig, f"Figure 2 remade — run {run.name}: {run.label}", axes[0, 0])
    caption = (
        "Row 1: ideal q_d = sin(2πt) (dashed) and tracked q per link; row 2: tracking error e = q − q_d; row 3: its "
        f"first {ZOOM_S:g} s; row 4: the steady window ({which}), scaled to its data, where the paper reads its "
        f"'about {100 * PAPER_LEVEL:g} %' (the panel titles give max |e| there as a share of the amplitude A)."
    )
    return Figure("fig2", "Figure 2: trajectories and tracking errors", caption, png_bytes(fig))


def error_comparison(key: str, title: str, caption: str, runs: Sequence[tuple[RunRecord, str]]) -> Figure:
    """Errors of several runs overlaid per link: the whole run, the first ``ZOOM_S`` s and the steady window.

    Args:
        key: figure key (``fig3``).
        title: one-line title.
        caption: how to read it.
        runs: (run, legend label) pairs; the labels name the link generically (``$e_j$``, ``$e_{jj}$``),
            the paper's e1/e2 and e11/e22.
    """
    n = runs[0][0].result.n
    fig, axes = panels(3, n)
    styles = ("-", "--", ":", "-.")
    letters = "abcdefghijklmnop"
    which = steady_window(runs[0][0].result.t, STEADY_WINDOW_S)[1]
    for j in range(n):
        steady_errors = []
        for k, (run, label) in enumerate(runs):
            r = run.result
            kw = {"color": f"C{k}", "ls": styles[k % len(styles)], "lw": 1.1, "label": label}
            z, (steady, _) = _zoom(r.t), steady_window(r.t, STEADY_WINDOW_S)
            axes[0, j].plot(r.t, r.error[:, j], **kw)
            axes[1, j].plot(r.t[z], r.error[z, j], **kw)
            axes[2, j].plot(r.t[steady], r.error[steady, j], **kw)
            steady_errors.append(r.error[steady, j])
        label = f"$e_{j + 1}$ [rad]"
        axes[0, j].set(title=f"({letters[j]}) errors of link {j + 1}", ylabel=label)
        axes[1, j].set(title=f"link {j + 1}, first {ZOOM_S:g} s", ylabel=label)
        axes[2, j].set(title=_steady_title(runs[0][0], j, which, steady_errors), ylabel=label)
        axes[2, j].set_gid("steady-window")
        for ax in axes[:, j]:
            ax.set_xlabel("time t [s]")
            ax.grid(True, alpha=0.3)
    heading(fig, title, axes[0, 0])
    return Figure(
        key, title, caption + f" Rows: whole run; first {ZOOM_S:g} s; steady window ({which}).", png_bytes(fig)
    )


def torque_figure(run: RunRecord) -> Figure:
    """Motor torque u and spring torque K(q_m − q) per joint, whole run and first ``ZOOM_S`` s, peak marked."""
    r, n = run.result, run.result.n
    fig, axes = panels(2, n, height=3.0)
    peak = np.asarray(run.metrics.max_abs_torque)
    for j in range(n):
        i = int(np.argmax(np.abs(r.u[:, j])))
        for row, mask in ((0, np.ones_like(r.t, dtype=bool)), (1, _zoom(r.t))):
            ax = axes[row, j]
            ax.plot(r.t[mask], r.u[mask, j], "C2", lw=1.0, label="motor torque u")
            ax.plot(r.t[mask], r.spring_torque[mask, j], "C1", lw=1.0, label="spring torque K(q_m − q)")
            ax.set_yscale("symlog", linthresh=10.0)
            ax.set(xlabel="time t [s]", ylabel=f"joint {j + 1} torque [N·m] (symlog)")
            ax.grid(True, alpha=0.3)
        axes[0, j].set_title(f"joint {j + 1}: whole run")
        axes[1, j].set_title(
            f"joint {j + 1}, first {ZOOM_S:g} s: peak |u| = {peak[j]:.3g} N·m (▼: grid max at t = {r.t[i]:.3f} s)",
            fontsize=9,
        )
        axes[1, j].plot(r.t[i], r.u[i, j], "kv", label="grid max of |u|")
    heading(fig, f"Torques — run {run.name} (symmetric log scale, linear within ±10 N·m)", axes[1, 0])
    early = r.t <= 0.1 + 1e-12
    flips = [int(np.sum(np.diff(np.sign(r.u[early, j])) != 0)) for j in range(n)]
    rate = 1.0 / float(np.median(np.diff(r.t))) if len(r.t) > 1 else float("nan")
    caption = (
        "Motor torque u (eq. 28) and spring torque K(q_m − q) per joint; the peak |u| is taken over the output "
        f"grid and every integrator step. On the {rate:.4g} Hz output grid u changes sign "
        f"{' / '.join(str(f) for f in flips)} times in the first 0.1 s: an oscillation the grid samples but "
        "does not resolve. The paper does not show torques."
    )
    return Figure(f"torque_{run.name}", f"Motor and spring torque ({run.name})", caption, png_bytes(fig))


def torque_start_all(records: Sequence[RunRecord]) -> Figure:
    """|u_j(t)| over the first ``ZOOM_S`` s of every run, log scale, one panel per joint."""
    n = records[0].result.n
    fig, axes = panels(1, n, height=3.2)
    for j in range(n):
        ax = axes[0, j]
        for k, run in enumerate(records):
            z = _zoom(run.result.t)
            ax.semilogy(run.result.t[z], np.abs(run.result.u[z, j]) + 1e-12, color=f"C{k}", lw=1.0, label=run.name)
        ax.set(title=f"joint {j + 1}", xlabel="time t [s]", ylabel=f"|u_{j + 1}| [N·m]")
        ax.grid(True, which="both", alpha=0.3)
    heading(fig, f"Motor torque in the first {ZOOM_S:g} s, every run", axes[0, 0], ncol=5)
    caption = "|u| on a log scale: the start-up torque of each run, where q̇_d(0) = 2π rad/s meets q̇(0) = 0."
    return Figure("torque_start", "Start-up motor torque, all runs", caption, png_bytes(fig))


#: The DSC's estimate blocks (``AdaptiveDSC.state_blocks``) and their titles.
_BLOCK_TITLES = (("theta_hat1", "θ1 (base inertial)"), ("theta_hat2", "θ2 = K⁻¹"),
                 ("theta_hat3", "θ3 = K"), ("theta_hat4", "θ4 = J"))


def _block_slices(run: RunRecord) -> list[tuple[str, slice]]:
    slices = run.result.estimate_slices
    return [(title, slices[name]) for name, title in _BLOCK_TITLES]


def theta_hat_figure(run: RunRecord) -> Figure:
    """θ̂(t) of one run as a percentage of its nominal value, per block (entries with nominal 0 left out)."""
    r = run.result
    nominal = run.setup.nominal.stacked()
    names = _entry_names(run)
    fig, axes = plt.subplots(2, 2, figsize=(13, 6.4), layout="constrained")
    left_out = []
    for ax, (title, sl) in zip(axes.ravel(), _block_slices(run)):
        for k in range(sl.start, sl.stop):
            if nominal[k] == 0.0:
                left_out.append(f"{names[k]} (final {r.theta_hat[-1, k]:.3g})")
                continue
            ax.plot(r.t, 100 * r.theta_hat[:, k] / nominal[k], lw=1.0, label=names[k])
        ax.axhline(100.0, color="k", ls="--", lw=1.0, label="nominal (100 %)")
        ax.set(title=title, xlabel="time t [s]", ylabel="θ̂ / θ nominal [%]")
        ax.grid(True, alpha=0.3)
        _legend_beside(ax)
    fig.suptitle(f"Estimates against nominal — run {run.name}")
    caption = "Each estimate θ̂ divided by its true value (100 % = the true value). " + (
        f"Entries whose true value is 0 are left out: {', '.join(left_out)}." if left_out else ""
    )
    return Figure(f"theta_hat_{run.name}", f"Estimates θ̂(t) against nominal ({run.name})", caption, png_bytes(fig))


def _entry_names(run: RunRecord) -> list[str]:
    n = run.setup.rigid.n
    names = [f"θ1,{k + 1}: {e}" for k, e in enumerate(run.setup.base.expressions())]
    for b, what in ((2, "1/K"), (3, "K"), (4, "J")):
        names += [f"θ{b},{j + 1}: {what}{j + 1}" for j in range(n)]
    return names


def theta_error_all(records: Sequence[RunRecord]) -> Figure:
    """‖θ_i − θ̂_i(t)‖ / ‖θ_i‖ per block for every run."""
    fig, axes = plt.subplots(2, 2, figsize=(10.4, 7.0), layout="constrained")
    for k, run in enumerate(records):
        nominal = run.setup.nominal.stacked()
        for ax, (title, sl) in zip(axes.ravel(), _block_slices(run)):
            scale = np.linalg.norm(nominal[sl]) or 1.0
            err = np.linalg.norm(nominal[sl] - run.result.theta_hat[:, sl], axis=1) / scale
            ax.plot(run.result.t, 100 * err, color=f"C{k}", lw=1.0, label=run.name)
            ax.set(title=title, xlabel="time t [s]", ylabel="‖θ − θ̂‖ / ‖θ‖ [%]")
    for ax in axes.ravel():
        ax.grid(True, alpha=0.3)
    heading(fig, "Relative estimation error per block, every run", axes[0, 0], ncol=5)
    caption = "100 % = as far from the truth as θ̂ = 0; 0 % = the true value."
    return Figure("theta_error", "Estimation error, all runs", caption, png_bytes(fig))


def lyapunov_figure(records: Sequence[RunRecord], main: RunRecord) -> Figure:
    """V1, V2, V3 and V of eqs. (34)-(37) for one run; V1 + V2 and V3 for every run; log scale."""
    fig, axes = plt.subplots(1, 3, figsize=(15, 5.0), layout="constrained")
    L = main.lyapunov
    ax = axes[0]
    for col, name in enumerate(("V1 (r1, z1, z2)", "V2 (s1, s2)", "V3 (θ̃)")):
        ax.semilogy(main.result.t, _positive(L[:, col]), lw=1.0, label=name)
    ax.semilogy(main.result.t, _positive(L.sum(axis=1)), "k--", lw=1.0, label="V = V1 + V2 + V3")
    ax.set(title=f"(a) components, run {main.name}", xlabel="time t [s]", ylabel="V [mixed units, log]")
    for run_k, run in enumerate(records):
        Lr = run.lyapunov
        axes[1].semilogy(run.result.t, _positive(Lr[:, 0] + Lr[:, 1]), color=f"C{run_k}", lw=1.0, label=run.name)
        axes[2].semilogy(run.result.t, _positive(Lr[:, 2]), color=f"C{run_k}", lw=1.0, label=run.name)
    axes[1].set(title="(b) V1 + V2, every run", xlabel="time t [s]", ylabel="V1 + V2 [log]")
    axes[2].set(title="(c) V3, every run", xlabel="time t [s]", ylabel="V3 [log]")
    for a in axes:
        a.grid(True, which="both", alpha=0.3)
    _legend_beside(axes[0])
    heading(fig, "Lyapunov function of eqs. (34)-(37) along the runs; (b), (c): every run", axes[1], ncol=5)
    caption = (
        "V1 = ½ r1ᵀD r1 + ½ z1ᵀz1 + ½ z2ᵀJ z2, V2 = ½ (s1ᵀs1 + s2ᵀs2), V3 = ½ Σ θ̃ᵢᵀ Γᵢ⁻¹ θ̃ᵢ (θ̃2 weighted by K), "
        "with the true D, K, J and θ. Zeros are not drawn on the log scale. V3 is undefined (not drawn) "
        "where a scheduled Γ ≤ 0: in varying_gains at t = 0 and for π ≤ t ≤ 2π."
    )
    return Figure("lyapunov", "Lyapunov function V(t) and its components", caption, png_bytes(fig))


def _legend_beside(ax) -> None:
    """The panel's legend to the right of it, outside the data."""
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)


def _positive(x: np.ndarray) -> np.ndarray:
    """Values > 0, NaN elsewhere (log axes)."""
    x = np.asarray(x, dtype=float)
    return np.where(x > 0, x, np.nan)
