"""The report's section on what the paper leaves out: torques, estimates θ̂(t) and the Lyapunov function V(t)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from fjdsc.paper import figures
from fjdsc.paper.criteria import BASELINE
from fjdsc.paper.parameters import estimate_progress
from fjdsc.paper.runs import RunRecord
from fjdsc.report.document import BulletList, Paragraph, Section

_BLOCKS = ((0, "θ1 (inertial)"), (1, "θ2 = K⁻¹"), (2, "θ3 = K"), (3, "θ4 = J"))


def signals_section(records: Sequence[RunRecord]) -> Section:
    """Observations, torque, estimate and Lyapunov figures, and V(t) in numbers.

    Args:
        records: the finished runs; the baseline (or the first run) gets the detailed figures.
    """
    s = Section("signals", "Signals the paper leaves out")
    main = next((r for r in records if r.name == BASELINE), records[0])
    s.add(
        Paragraph(
            "Motor torque u(t) with its peak, spring torque K(q_m − q), the estimates θ̂(t) against their "
            "true values, and the Lyapunov function V(t) of eqs. (34)-(37)."
        ),
        Paragraph("Observations, computed from the runs:"),
        BulletList(tuple(observations(records))),
    )
    s.add(figures.torque_figure(main), figures.torque_start_all(records))
    s.add(figures.theta_hat_figure(main), figures.theta_error_all(records), estimate_progress(records))
    s.add(figures.lyapunov_figure(records, main))
    s.add(Paragraph("V(t) in numbers (NaN where V3 is undefined):"), BulletList(tuple(lyapunov_lines(records))))
    return s


def block(record: RunRecord, b: int) -> slice:
    """Slice of block b (0: θ1, 1: θ2, 2: θ3, 3: θ4) in the stacked θ."""
    return record.result.estimate_slices[f"theta_hat{b + 1}"]


def observations(records: Sequence[RunRecord]) -> list[str]:
    """Facts across the runs that the paper does not mention: peak torque, deflection, estimate motion, V3."""
    peaks = [
        (float(np.max(r.metrics.max_abs_torque)), int(np.argmax(r.metrics.max_abs_torque)), r) for r in records
    ]
    u, j, worst = max(peaks, key=lambda x: x[0])
    steady_u = max(float(np.max(r.metrics.steady_max_abs_torque)) for r in records)
    defl = max(records, key=lambda r: float(np.max(r.metrics.max_abs_deflection)))
    per_run = "; ".join(f"{r.name} {p:.3g}" for p, _, r in peaks)
    out = [
        (
            f"Largest motor torque: {u:.3g} N·m (run {worst.name}, joint {j + 1}, at the start); the largest |u| over "
            f"the last second of any run is {steady_u:.3g} N·m. Peak |u| per run: {per_run} N·m."
        ),
        (
            f"Largest spring deflection |q_m − q|: {np.max(defl.metrics.max_abs_deflection):.3g} rad "
            f"(run {defl.name}), a spring torque of {np.max(np.abs(defl.result.spring_torque)):.3g} N·m."
        ),
    ]
    moved = []
    for b, name in _BLOCKS:
        far = 0.0
        for r in records:
            sl = block(r, b)
            scale = np.linalg.norm(r.setup.nominal.stacked()[sl]) or 1.0
            dist = np.linalg.norm(r.result.theta_hat[:, sl] - r.result.theta_hat[0, sl], axis=1)
            far = max(far, float(np.max(dist)) / scale)
        moved.append(f"{name} {100 * far:.3g} %")
    out.append(
        "Largest distance an estimate block moved from θ̂(0) during any run, relative to ‖θ_i‖: "
        + ", ".join(moved)
        + "."
    )
    shares = []
    for r in records:
        L = r.lyapunov
        with np.errstate(invalid="ignore", divide="ignore"):
            share = L[:, 2] / L.sum(axis=1)
        if np.any(np.isfinite(share)):
            shares.append(float(np.nanmin(share)))
    if shares:
        out.append(
            f"V3 (the estimation-error term) is at least {100 * min(shares):.6g} % of V at every sample "
            "where it is defined, in every run: V(t) mostly measures how far θ̂ is from θ, not the "
            "tracking error."
        )
    return out


def lyapunov_lines(records: Sequence[RunRecord]) -> list[str]:
    """Per run: V(0), max V / V(0), the course of V1 + V2, the share of V3, where V3 is undefined."""
    items = []
    for r in records:
        L = r.lyapunov
        V = L.sum(axis=1)
        track = L[:, 0] + L[:, 1]
        with np.errstate(invalid="ignore", divide="ignore"):
            share = np.nanmedian(L[:, 2] / V) if np.any(np.isfinite(V)) else np.nan
            v0 = V[0] if np.isfinite(V[0]) else np.nan
            ratio = np.nanmax(V) / v0 if np.any(np.isfinite(V)) else np.nan
        items.append(
            f"`{r.name}`: V(0) = {v0:.4g}, max V / V(0) = {ratio:.4g}, V1 + V2 from {track[0]:.3g} (t = 0) to a "
            f"maximum of {np.nanmax(track):.3g} and {track[-1]:.3g} at the end; median share of V3 in V: "
            f"{100 * share:.4g} %; V3 undefined at {int(np.sum(~np.isfinite(L[:, 2])))} of {len(V)} samples."
        )
    return items
