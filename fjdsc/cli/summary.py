"""The one line ``fjdsc run`` and ``fjdsc reproduce`` print per run: errors, peak torque and its share of the URDF's
effort limit, and the cost."""

from __future__ import annotations

from fjdsc.runs.metrics import Metrics


def _limit_text(ratio: float, joint: str, limit: float, unit: str) -> str:
    """The largest peak |u| / URDF effort limit, naming the joint, the limit and whether it is a placeholder
    (``PLACEHOLDER_LIMIT`` or more: the paper arm's URDF states 10000 N.m, no drive)."""
    from fjdsc.model.urdf_values import PLACEHOLDER_LIMIT

    placeholder = limit >= PLACEHOLDER_LIMIT
    source = "the URDF's placeholder, not a drive" if placeholder else "the URDF's"
    over = (" (OVER the URDF placeholder)" if placeholder else " (OVER the URDF limit)") if ratio > 1 else ""
    return f"peak |u| / effort limit {ratio:.2g} at most ({joint}: limit {limit:g} {unit}, {source}){over}"


def summary_line(name: str, metrics: Metrics, units, out) -> str:
    """One line: the errors, the peak torque (and its share of the URDF effort limit) and the cost.

    Args:
        name: the experiment.
        metrics: the run's metrics.
        units: (position, torque) unit per joint, e.g. ('rad', 'N.m') or ('m', 'N').
        out: the run folder.
    """
    def joined(values, unit_index: int) -> str:
        same = len({u[unit_index] for u in units}) == 1
        text = ", ".join(f"{v:.4g}" + ("" if same else f" {u[unit_index]}") for v, u in zip(values, units))
        return f"[{text}]" + (f" {units[0][unit_index]}" if same and units else "")

    parts = [f"max |e| = {joined(metrics.max_abs_error, 0)}",
             f"last-second max |e| = {joined(metrics.steady_max_abs_error, 0)}",
             f"peak |u| = {joined(metrics.max_abs_torque, 1)}"]
    ratios = [(r, j, lim) for r, j, lim in zip(metrics.max_abs_torque_to_limit, metrics.joint_names,
                                                 metrics.effort_limit) if r is not None and lim is not None]
    if ratios:
        parts.append(_limit_text(*max(ratios), units[0][1] if units else "N.m"))
    parts.append(f"wall {metrics.wall_time_s:.2f} s for {metrics.sim_time_s:.3g} s simulated")
    return f"{name}: " + ", ".join(parts) + f" -> {out}"

