"""The report's section on the runs: tracking errors, effort and cost, per run and link."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from fjdsc.paper.runs import RunRecord, beginning_max, peak_time, rms
from fjdsc.paper.text import pair, pair_pct
from fjdsc.report.document import Paragraph, Section, Table


def tracking_section(records: Sequence[RunRecord]) -> Section:
    """The section ``runs``: tracking per run, effort and cost per run, and where the run folders are.

    Args:
        records: the finished runs, in the paper's order.
    """
    s = Section("runs", "Runs")
    rows = []
    for r in records:
        m = r.metrics
        rows.append(
            (
                r.name,
                r.label,
                f"{r.duration:g}",
                "yes" if r.result.diverged else "no",
                pair(m.max_abs_error),
                pair_pct(np.asarray(m.max_abs_error_ratio, dtype=float)),
                pair(beginning_max(r) * r.amplitude),
                pair(m.steady_max_abs_error),
                pair(rms(r.result.error)),
            )
        )
    s.add(
        Table(
            (
                "run",
                "changes from baseline",
                "T [s]",
                "diverged",
                "max |e| [rad]",
                "max |e| / A",
                "max |e|, 0–1 s [rad]",
                "max |e|, last 1 s [rad]",
                "RMS e [rad]",
            ),
            tuple(rows),
            "Tracking, per link (link 1 / link 2). A = reference amplitude (1 rad).",
        )
    )
    effort = []
    for r in records:
        m, st = r.metrics, r.metrics.solver
        effort.append(
            (
                r.name,
                pair(m.max_abs_torque, "{:.3g}"),
                pair(peak_time(r.result, r.result.u), "{:.3f}"),
                pair(m.steady_max_abs_torque, "{:.3g}"),
                pair(np.max(np.abs(r.result.spring_torque), axis=0), "{:.3g}"),
                pair(m.max_abs_deflection, "{:.3g}"),
                f"{m.wall_time_s:.2f}",
                "—" if r.cpu_time_s is None else f"{r.cpu_time_s:.2f}",
                f"{m.wall_time_s / max(r.duration, 1e-12):.2f}",
                f"{st.method}: {st.steps} steps, {st.nfev} RHS evaluations, {st.nlu} LU",
            )
        )
    s.add(
        Table(
            (
                "run",
                "peak |u| [N·m]",
                "t of grid peak |u| [s]",
                "max |u|, last 1 s [N·m]",
                "max |K(q_m − q)| [N·m]",
                "max |q_m − q| [rad]",
                "integrator wall [s]",
                "CPU, run + V(t) [s]",
                "wall / simulated",
                "integrator",
            ),
            tuple(effort),
            "Effort and cost, per joint (1 / 2). Peak |u| is over the output grid and every "
            "integrator step; wall time depends on the machine and its load.",
        )
    )
    s.add(
        Paragraph(
            "Each run's folder (`metrics.json`, `timeseries.csv`, `config.yaml`, plots) is beside this report: "
            + ", ".join(f"`{r.run_dir.name}/`" for r in records if r.run_dir is not None)
            + "."
        )
    )
    return s
