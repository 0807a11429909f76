"""The bundled trajectories' tracking, for README.md, from ``benchmarks/results/trajectories.json`` (saved by
``python benchmarks/trajectory_runs.py``): per run the type, the worst joint's errors over the trajectory's
own amplitude, the peak torque over the effort limit and the run's wall time."""

from __future__ import annotations


def _pct(x: float | None) -> str:
    return "—" if x is None else f"{100 * x:.2g} %"


def _row(label: str, r: dict) -> str:
    if r["diverged"]:
        return f"| `{label}` | {r['type']} | diverged at t = {r['duration_s']:.3g} s | — | — | — | — |"
    torque = "—" if r["torque_to_limit"] is None else f"{r['torque_to_limit']:.2g}"
    return (f"| `{label}` | {r['type']} | {_pct(r['max_error_ratio'])} | {_pct(r['rms_error_ratio'])} "
            f"| {1e3 * r['max_abs_error']:.3g} / {1e3 * r['steady_max_abs_error']:.3g} | {torque} "
            f"| {r['wall_time_s']:.2g} s |")


def render(data: dict) -> str:
    m = data["machine"]
    head = [f"Run by `python benchmarks/trajectory_runs.py` ({m['date']}, {m['cores']} cores, load "
            f"{m['load_before']:.2f} before, {m['load_after']:.2f} after); each row is "
            "`fjdsc run configs/<config>.yaml`. "
            "Errors are the worst joint's, over that joint's own amplitude (half the range of its q_d); the "
            "wall time is the whole run with its diagnostics. A joint that moves little (the elbow of the pick "
            "and place, 0.025 rad) has a large relative error for a small absolute one; the absolute errors are "
            "over all joints.", "",
            "| config | reference | max error / amplitude | RMS error / amplitude | max \\|e\\| / last second [mrad] "
            "| peak \\|u\\| / effort limit | wall time |", "| --- | --- | --- | --- | --- | --- | --- |"]
    return "\n".join(head + [_row(k, r) for k, r in data["runs"].items()])
