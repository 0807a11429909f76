"""README.md's study results, from ``benchmarks/results/studies.json`` (the three bundled studies of
``configs/studies/``, run and summarised by ``python benchmarks/study_runs.py``)."""

from __future__ import annotations


def render(data: dict) -> str:
    """The Markdown of the study results."""
    m, mc, sr, ct = data["machine"], data["paper_monte_carlo"], data["sample_rate"], data["computing_times"]
    q = mc["max_error"]
    lines = [f"Run by `python benchmarks/study_runs.py` ({m['date']}, {m['cores']} cores, load "
             f"{m['load_before']:.2f} before and {m['load_after']:.2f} after):", "",
             f"- `fjdsc study studies/paper_monte_carlo`: {mc['runs']} runs in {mc['wall_s']:g} s on {mc['executor']}; "
             f"{mc['diverged']} diverged, {mc['error']} failed. Worst-joint max |e|: median {q['median']:.3g}, 95th "
             f"percentile {q['p95']:.3g}, max {q['max']:.3g} rad; last-second max |e|: median "
             f"{mc['steady_error']['median']:.3g}, max {mc['steady_error']['max']:.3g} rad; peak |u|: median "
             f"{mc['peak_torque']['median']:.3g}, max {mc['peak_torque']['max']:.3g} N.m, over the URDF's effort "
             f"limit in {100 * mc['over_limit']:.3g} % of the runs (the start-up transient).",
             f"- `fjdsc study studies/computing_times` ({ct['runs']} runs): integrator steps and median "
             "integration wall time per initial estimate: " + "; ".join(
                 f"{f} of nominal: {', '.join(format(n, '.0f') for n in v['steps'])} steps, "
                 f"{1e3 * v['wall_median_s']:.3g} ms"
                 for f, v in ct["fractions"].items()) + ".",
             f"- `fjdsc study studies/sample_rate` ({sr['runs']} runs, {sr['diverged']} diverged): worst-joint max "
             "|e| [rad] / peak |u| [N.m] per controller and control rate [Hz]:", ""]
    rates = sorted({rate for c in sr["cells"].values() for rate in c}, key=float)
    lines += ["| controller | " + " | ".join(rates) + " |", "| --- |" + " --- |" * len(rates)]
    lines += [f"| {kind} | " + " | ".join(cells.get(r, "—") for r in rates) + " |"
              for kind, cells in sr["cells"].items()]
    return "\n".join(lines)
