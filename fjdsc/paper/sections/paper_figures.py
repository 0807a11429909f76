"""The report's section of the paper's Figures 2-5, remade from the runs (``figures`` draws them)."""

from __future__ import annotations

from collections.abc import Sequence

from fjdsc.paper import criteria as c
from fjdsc.paper import figures
from fjdsc.paper.runs import RunRecord
from fjdsc.report.document import Paragraph, Section

#: Figure keys the paper's figures get.
PAPER_FIGURES = ("fig2", "fig3", "fig4", "fig5")


def paper_figures_section(records: Sequence[RunRecord]) -> Section:
    """The section ``figures``: each figure whose runs are there, and which could not be drawn.

    Args:
        records: the finished runs.
    """
    s = Section("figures", "The paper's figures, remade")
    runs = {r.name: r for r in records}
    missing = []
    if c.BASELINE in runs:
        s.add(figures.figure2(runs[c.BASELINE]))
    else:
        missing.append("Figure 2 (needs baseline)")
    initial = [runs[n] for n in c.INITIAL_RUNS if n in runs]
    if len(initial) == len(c.INITIAL_RUNS):
        labels = [
            (r, "$e_j$, θ̂(0) = " + f"{100 * (r.theta_hat0.fraction or 0):g} % of nominal")
            for r in initial
        ]
        s.add(
            figures.error_comparison(
                "fig3",
                "Figure 3: errors for different initial estimates θ̂(0)",
                "Tracking error per link for θ̂(0) at 0, 50 and 80 % of the true values.",
                labels,
            )
        )
    else:
        missing.append("Figure 3 (needs " + ", ".join(c.INITIAL_RUNS) + ")")
    for key, other, title, base_label, other_label, caption in (
        (
            "fig4",
            c.VARYING_GAINS,
            "Figure 4: errors with original and sin(t)-modulated Γ, η",
            "$e_j$: original Γ, η",
            "$e_{jj}$: Γ, η × sin(t)",
            "e1, e2 with the original adaptation gains; e11, e22 with Γ_i = 5e-5 sin(t), η_i = 5e-4 sin(t).",
        ),
        (
            "fig5",
            c.DISTURBANCE,
            "Figure 5: errors without and with joint disturbances",
            "$e_j$: no disturbance",
            "$e_{jj}$: with disturbance",
            "e1, e2 without; e11, e22 with the link-side disturbances 50 sin(2πt) and 35 sin(4πt) N·m.",
        ),
    ):
        if c.BASELINE in runs and other in runs:
            s.add(
                figures.error_comparison(
                    key, title, caption, [(runs[c.BASELINE], base_label), (runs[other], other_label)]
                )
            )
        else:
            missing.append(f"{title.split(':')[0]} (needs baseline and {other})")
    if missing:
        s.add(Paragraph("Not drawn, for lack of runs: " + "; ".join(missing) + "."))
    return s
